"""Readings of the paper's open points, as named switches (design §1.1).

The paper leaves several choices open that decide whether its Table I holds: how a push
treats object–object contacts, how "near evenly distributed" objects are laid out, how wide
the straight path is judged, where the start and goal lie, whether a push has a distance
cap, what the minimal collision planner's footprint is. A :class:`Reading` names one choice
for each; it turns into the settings the planners, the physics and the room generator take.

>>> r = Reading("stop", contact="stop")
>>> r.physics().contact, r.search().corridor, r.changes()
('stop', 'path', {'contact': 'stop'})
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from .model import NamoError
from .push_search import READING_VALUES, SearchSettings
from .scenarios import DEFAULT_LAYOUT, DEFAULT_START_GOAL

if TYPE_CHECKING:
    from .model import Scenario
    from .physics import PhysicsSettings

#: Values of every switch, the package's original choice first (design §1.1).
SWITCHES: dict[str, tuple[str, ...]] = {
    "endpoints": READING_VALUES["endpoints"],
    "contact": ("chain", "stop"),
    "layout": ("grid", "scatter", "jittered"),
    "corridor": READING_VALUES["corridor"],
    "start_goal": READING_VALUES["start_goal"],
    "footprint": READING_VALUES["footprint"],
}


class ReadingError(NamoError):
    """A reading with an unknown switch or value.

    Takes the arguments of :class:`~namo_edu.model.NamoError`.
    """


@dataclass(frozen=True, slots=True)
class Reading:
    """One reading of the paper's open points: a value for every switch of design §1.1.

    Parameters
    ----------
    name
        A short name for tables and folders (``"original"``, ``"contact=stop"``).
    endpoints
        ``"fixed"`` or ``"sampled"`` (:attr:`SearchSettings.endpoints`).
    contact
        ``"chain"`` or ``"stop"`` (:attr:`PhysicsSettings.contact`).
    layout
        ``"grid"``, ``"scatter"`` or ``"jittered"`` (:func:`~namo_edu.scenarios.paper_room`).
    jitter
        The jittered grid's amplitude, 0 (aligned) … 1 (a square may go anywhere in its
        cell); only for ``layout="jittered"``.
    corridor
        ``"path"`` or ``"body"`` (:attr:`SearchSettings.corridor`).
    start_goal
        ``"free"`` or ``"room"`` (:attr:`SearchSettings.start_goal`, and the room's own
        start and goal).
    push_cap
        The distance cap of a push (cm), or None for none (:attr:`SearchSettings.push_distance`).
    footprint
        ``"swept"`` or ``"waypoints"`` (:attr:`SearchSettings.footprint`).

    Raises
    ------
    ReadingError
        For a value a switch does not have.
    """

    name: str = "original"
    endpoints: str = "fixed"
    contact: str = "chain"
    layout: str = "grid"
    jitter: float = 0.5
    corridor: str = "path"
    start_goal: str = "free"
    push_cap: float | None = 10.0
    footprint: str = "swept"

    def __post_init__(self) -> None:
        for key, allowed in SWITCHES.items():
            if getattr(self, key) not in allowed:
                raise ReadingError(f"reading {self.name!r}", key,
                                   f"must be one of {', '.join(allowed)}, got {getattr(self, key)!r}")
        if not (isinstance(self.jitter, int | float) and 0.0 <= self.jitter <= 1.0):
            raise ReadingError(f"reading {self.name!r}", "jitter", f"must be in [0, 1], got {self.jitter!r}")
        cap = self.push_cap
        if cap is not None and not (isinstance(cap, int | float) and cap > 0 and math.isfinite(cap)):
            raise ReadingError(f"reading {self.name!r}", "push_cap",
                               f"must be a positive distance (cm) or None, got {cap!r}")

    def search(self, base: SearchSettings | None = None) -> SearchSettings:
        """The search settings of this reading, the other fields from ``base``.

        Parameters
        ----------
        base
            The other settings; the paper's if None.

        Returns
        -------
        SearchSettings
        """
        return dataclasses.replace(
            base or SearchSettings(), endpoints=self.endpoints, corridor=self.corridor,
            start_goal=self.start_goal, footprint=self.footprint, push_distance=self.push_cap,
        )

    def physics(self) -> PhysicsSettings:
        """The simulation settings of this reading (its contact rule and push cap).

        Returns
        -------
        PhysicsSettings
        """
        from .physics import PhysicsSettings

        return PhysicsSettings(contact=self.contact, max_distance=self.push_cap)

    def room(self, clutter: float, seed: int) -> Scenario:
        """The paper room of this reading's layout, jitter and start/goal rule.

        Parameters
        ----------
        clutter
            Object area / room area.
        seed
            Seeds the room.

        Returns
        -------
        Scenario
        """
        from .scenarios import paper_room

        return paper_room(clutter, seed, layout=self.layout,  # type: ignore[arg-type]
                          jitter=self.jitter if self.layout == "jittered" else None,
                          start_goal=self.start_goal)  # type: ignore[arg-type]

    def as_dict(self) -> dict[str, Any]:
        """Every switch and its value, plain JSON data (recorded in plan files and rows).

        Returns
        -------
        dict
        """
        d = {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.name != "name"}
        if self.layout != "jittered":
            del d["jitter"]
        return d

    def changes(self) -> dict[str, Any]:
        """The switches whose value differs from the package's original reading.

        Returns
        -------
        dict
        """
        base = Reading().as_dict()
        return {k: v for k, v in self.as_dict().items() if base.get(k) != v}


def reading_text(switches: Mapping[str, Any]) -> str:
    """Switches of design §1.1 as one line, ``contact=stop, push_cap=none`` (``—`` for none).

    Parameters
    ----------
    switches
        Switch → value, e.g. :meth:`Reading.changes` or a row's ``reading``.

    Returns
    -------
    str

    Examples
    --------
    >>> reading_text({"contact": "stop", "push_cap": None}), reading_text({})
    ('contact=stop, push_cap=none', '—')
    """
    def value(v: Any) -> str:
        return "none" if v is None else f"{v:g}" if isinstance(v, float) else str(v)

    return ", ".join(f"{k}={value(v)}" for k, v in switches.items()) or "—"


#: The package's original choices, before the readings were measured: the base the declared
#: readings change one switch (or a few) at a time.
ORIGINAL = Reading("original")

#: The package's default reading (design §1.1): the one the declared distance to the
#: paper's Table I picks among the declared readings, all of which the text allows
#: (docs/readings.md): the squares scattered, every other switch as the original.
#: ``paper_room``, ``namo-edu table`` and the notebooks use it; ``namo-edu plan`` and
#: :func:`~namo_edu.planners.plan` keep the scenario's own query (:func:`for_plan_files`).
DEFAULT = Reading("layout=scatter", layout=DEFAULT_LAYOUT, start_goal=DEFAULT_START_GOAL)


def for_plan_files(reading: Reading) -> Reading:
    """``reading`` with the switches that change the plan file's query set back to the original.

    A plan file of ``namo-edu plan`` answers its scenario's query (design §4.2): a robot
    path from the scenario's start to its goal, a corridor of the scenario's path width,
    judged along the continuous motion. The ``endpoints``, ``corridor`` and ``footprint``
    readings change that query, so plans keep :data:`ORIGINAL`'s unless asked otherwise;
    the contact rule, the push cap and the start/goal rule are the reading's.

    Parameters
    ----------
    reading
        A reading.

    Returns
    -------
    Reading
    """
    return dataclasses.replace(reading, endpoints=ORIGINAL.endpoints, corridor=ORIGINAL.corridor,
                               footprint=ORIGINAL.footprint)


def one_at_a_time(base: Reading = ORIGINAL) -> list[Reading]:
    """``base``, then every switch flipped alone to each of its other values (design §1.1).

    Parameters
    ----------
    base
        The reading the others differ from.

    Returns
    -------
    list of Reading
        ``base`` under its own name, then ``switch=value`` (the jittered grid at amplitude 0.5).

    Examples
    --------
    >>> [r.name for r in one_at_a_time()][:4]
    ['original', 'endpoints=sampled', 'contact=stop', 'layout=scatter']
    """
    out = [base]
    for key, values in SWITCHES.items():
        for v in values:
            if v == getattr(base, key):
                continue
            if key == "layout" and v == "jittered":
                out.append(dataclasses.replace(base, name="layout=jittered(0.5)", layout=v, jitter=0.5))
                continue
            change: dict[str, Any] = {key: v}
            out.append(dataclasses.replace(base, name=f"{key}={v}", **change))
    # The push cap is a distance, not a word: no cap where the base has one, else 10 cm.
    cap = "none" if base.push_cap is not None else "10"
    out.append(dataclasses.replace(base, name=f"push_cap={cap}", push_cap=None if base.push_cap else 10.0))
    return out


def combinations(base: Reading = ORIGINAL) -> list[Reading]:
    """Readings that change several switches together, chosen from the one-at-a-time runs.

    In the grid rooms the straight-line planner's 1.5 cm path finds a free band between two
    rows whatever the other switches say. These combine the scattered room, whose bands are
    closed, with a corridor the robot must fit (``body``) and with pushes that stop at the
    first contact (``stop``).

    Parameters
    ----------
    base
        The reading the combinations change.

    Returns
    -------
    list of Reading
    """
    def both(name: str, **change: Any) -> Reading:
        return dataclasses.replace(base, name=name, **change)

    return [
        both("scatter+body", layout="scatter", corridor="body"),
        both("scatter+stop", layout="scatter", contact="stop"),
    ]


def declared(base: Reading = ORIGINAL) -> list[Reading]:
    """The readings ``namo-edu readings`` measures: :func:`one_at_a_time`, then :func:`combinations`.

    Parameters
    ----------
    base
        The base reading.

    Returns
    -------
    list of Reading
    """
    return one_at_a_time(base) + combinations(base)

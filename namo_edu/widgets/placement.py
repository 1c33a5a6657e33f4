"""The straight-path placement heuristic: grid ⊛ mask = overlap map (Sec. IV-A, Fig. 2)."""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import narration as nar
from ..model import Scenario, WorldState
from ..placement import OverlapMaps, overlap_maps
from ..trace import SearchTrace
from ..views import figure_png, scene_of
from ..views.placement import placement_figure
from ._base import Explorer


class PlacementExplorer(Explorer):
    """One step per candidate angle of the straight path: occupancy grid ⊛ path mask.

    The overlap map gives the overlap area of every placement at that angle (blank where
    the path would leave the room or miss the start and goal zones). With a trace, the
    placements the planner sampled (by rejection, accepted with probability
    ``1 − C/C_max``) are circled and the one its plan used is starred.

    Parameters
    ----------
    source
        A trace of the ``straight`` planner, or a scenario.
    state
        The world state (the scenario's initial state by default).
    resolution
        Grid cell size (cm).
    maps
        The overlap maps to show, if already computed (e.g. with a learner's convolution,
        :func:`namo_edu.exercises.runs`); computed from the scenario if None.

    Examples
    --------
    >>> from namo_edu.scenarios import fig3_scene
    >>> ex = PlacementExplorer(fig3_scene())
    >>> ex.slider.value = ex.angle_index(0.0)
    >>> ex.header.value.startswith("angle 0° ·")
    True
    """

    def __init__(self, source: SearchTrace | Scenario, *, state: WorldState | None = None,
                 resolution: float = 0.2, maps: OverlapMaps | None = None) -> None:
        if isinstance(source, SearchTrace):
            self.trace: SearchTrace | None = source
            self.scene = scene_of(source)
            samples = [e.data for e in source.events if e.kind == "placement" and "center" in e.data]
        else:
            self.trace, self.scene, samples = None, source, []
        self.state = state or self.scene.initial_state()
        self.maps = maps if maps is not None else overlap_maps(self.scene, self.state, resolution=resolution)
        if len(self.maps.angles) == 0:
            raise ValueError("scenario: the straight path fits at no angle in this room")
        self.samples: list[dict[str, Any]] = samples
        self.used: int | None = None
        planned = self.trace is not None and any(
            e.kind == "plan" and e.data.get("success") for e in self.trace.events)
        if self.trace is not None and planned:
            self.used = _used_sample(self.trace, samples)
        marks = []
        for s in samples:
            marks.append((self.angle_index(float(s["angle"])), "○", "sampled placement"))
        if self.used is not None:
            marks.append((self.angle_index(float(samples[self.used]["angle"])), "★", "used by the plan"))
        super().__init__(len(self.maps.angles), sorted(set(marks)))
        self.slider.description = "angle"
        self.goto(self.angle_index(0.0))
        self.refresh()

    def angle_index(self, angle: float) -> int:
        """The candidate angle nearest ``angle``.

        Parameters
        ----------
        angle
            Radians.

        Returns
        -------
        int
            Its step.
        """
        return int(np.argmin(np.abs(self.maps.angles - angle)))

    def best(self, k: int) -> tuple[float, float, float] | None:
        """(x, y, overlap cm²) of the least-overlap valid placement at angle ``k``.

        Parameters
        ----------
        k
            A step (an angle index).

        Returns
        -------
        tuple or None
            None when no placement is valid at that angle.
        """
        valid = self.maps.valid[k]
        if not valid.any():
            return None
        ov = np.where(valid, self.maps.overlap[k], np.inf)
        i, j = np.unravel_index(int(np.argmin(ov)), ov.shape)
        return float(self.maps.xs[j]), float(self.maps.ys[i]), float(ov[i, j])

    def free(self, k: int) -> int:
        """How many valid placements at angle ``k`` overlap nothing (on the grid).

        Parameters
        ----------
        k
            A step (an angle index).

        Returns
        -------
        int
        """
        return int((self.maps.valid[k] & (self.maps.overlap[k] <= 1e-9)).sum())

    def render(self, k: int, caption: bool = False) -> bytes:
        return figure_png(placement_figure(self.scene, self.maps, k, samples=self.samples, used=self.used,
                                           caption=self.caption(k) if caption else ""))

    def header_text(self, k: int) -> str:
        return f"angle {nar.deg(float(self.maps.angles[k]))} · step {k + 1}/{self.n_steps}"

    def narration_text(self, k: int) -> str:
        a = nar.deg(float(self.maps.angles[k]))
        n_valid = int(self.maps.valid[k].sum())
        b = self.best(k)
        if b is None:
            return f"At {a} the straight path cannot join the start and goal zones: no valid placement."
        free = self.free(k)
        c_max = float(self.maps.overlap[self.maps.valid].max()) if self.maps.valid.any() else 0.0
        s = (f"At {a}: {n_valid} valid placements, {free} of them overlap nothing. The least overlap "
             f"is {b[2]:.1f} cm² at ({b[0]:.1f}, {b[1]:.1f}). Rejection sampling accepts a placement "
             f"with probability 1 − C/C_max (C_max = {c_max:.1f} cm²).")
        here = [i for i, smp in enumerate(self.samples) if self.angle_index(float(smp["angle"])) == k]
        if here:
            s += f" The planner sampled {len(here)} placement(s) at this angle"
            s += ", one of them the plan's." if self.used in here else "."
        return s


def _used_sample(trace: SearchTrace, samples: list[dict[str, Any]]) -> int | None:
    """The sample whose search the plan came from: the last placement before the plan event."""
    last = None
    k = 0
    for ev in trace.events:
        if ev.kind == "placement" and "center" in ev.data:
            last = k
            k += 1
        if ev.kind == "plan":
            break
    return last

"""Iterative deepening: one small tree per IDBFS depth limit, side by side (Sec. IV-C)."""

from __future__ import annotations

from .. import pseudocode as pc
from ..trace import SearchTrace
from ..views import figure_png, scene_of
from ..views.idbfs import idbfs_figure, idbfs_rounds
from ._base import Explorer


class IDBFSExplorer(Explorer):
    """One step per IDBFS round (depth limit 0, 1, 2, …): the trees it grew, the repeated work.

    Each round starts again from scratch with a deeper limit, so its Level-1 pushes repeat
    the previous round's: the title of each panel counts the pushes per level and how many
    repeat an earlier round's push (same object, angle and start state).

    Beside it, the pseudocode of Algorithm 3 with the line each round ended on highlighted
    (its last event's line): ``if d = 0: next sample`` for depth 0, ``if it returned
    failure: next sample`` for a round whose last sub-goal failed, ``return the plan`` for
    the round that found it.

    Parameters
    ----------
    trace
        A trace of the ``straight`` or ``mincol`` planner.

    Examples
    --------
    >>> from namo_edu.scenarios import fig4_scene
    >>> from namo_edu.planners import plan
    >>> ex = IDBFSExplorer(plan(fig4_scene(), "straight", seed=0).trace)
    >>> ex.n_steps, [r["pushes"] for r in ex.rounds]
    (3, [0, 45, 51])
    """

    def __init__(self, trace: SearchTrace) -> None:
        self.trace = trace
        scene_of(trace)
        self.rounds = idbfs_rounds(trace)
        if not self.rounds:
            raise ValueError("trace: it has no IDBFS rounds (use the straight or mincol planner)")
        super().__init__(len(self.rounds), [(k, "▮", f"IDBFS depth {r['depth']}")
                                            for k, r in enumerate(self.rounds)])
        self.refresh()

    def pseudocode(self) -> tuple[pc.Listing, ...]:
        """Algorithm 3, the IDBFS push planner.

        Returns
        -------
        tuple of namo_edu.pseudocode.Listing
        """
        return (pc.IDBFS,)

    def last_event(self, k: int) -> int:
        """The index of the last trace event of round ``k`` (where the round ended).

        Parameters
        ----------
        k
            A round (0-based).

        Returns
        -------
        int
        """
        return (self.rounds[k + 1]["step"] if k + 1 < len(self.rounds) else len(self.trace.events)) - 1

    def pseudocode_lines(self, k: int) -> tuple[int | None, ...]:
        """The line of Algorithm 3 that round ``k`` ended on: the line of its last event.

        Parameters
        ----------
        k
            A round (0-based).

        Returns
        -------
        tuple
            (line,).
        """
        return (pc.line_of(self.trace.events[self.last_event(k)], pc.IDBFS.key),)

    def render(self, k: int, caption: bool = False) -> bytes:
        return figure_png(idbfs_figure(self.trace, k, caption=self.caption(k) if caption else ""))

    def header_text(self, k: int) -> str:
        return f"IDBFS depth {self.rounds[k]['depth']} · round {k + 1}/{self.n_steps}"

    def narration_text(self, k: int) -> str:
        r = self.rounds[k]
        if r["depth"] == 0:
            return ("IDBFS depth 0: only footprints that no object overlaps count; no push is tried."
                    if not r["pushes"] else f"IDBFS depth 0: {r['pushes']} pushes.")
        levels = ", ".join(f"{c} at Level {lv}" for lv, c in sorted(r["levels"].items())) or "none"
        s = f"IDBFS depth {r['depth']}: {r['pushes']} pushes simulated ({levels})."
        if r["repeated"]:
            s += (f" {r['repeated']} of them repeat pushes an earlier round already tried: the price "
                  "of iterative deepening, paid so that plans with fewer levels are found first.")
        last = k == self.n_steps - 1
        ok = any(e.kind == "plan" and e.data.get("success") for e in self.trace.events)
        if last:
            s += " This round found the plan." if ok else " No round found a plan."
        return s

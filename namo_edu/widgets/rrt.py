"""Watch the shrinking RRT-Connect: the ladder of scales and the hand-off (Sec. IV-A)."""

from __future__ import annotations

from .. import pseudocode as pc
from ..events import TraceEvent
from ..model import Pose
from ..planners import subgoals_along
from ..trace import SearchTrace
from ..views import figure_png, scene_of
from ..views.rrt import HANDOFF_STEP, rrt_figure, shrink_step
from ._base import Explorer


class RRTExplorer(Explorer):
    """Step through every RRT-Connect attempt of a trace, rung by rung of the shrink ladder.

    One step per attempt (scale 1.0, 0.9, 0.81, …: the body's area × 0.9 per shrink step),
    showing the start tree and the goal tree (styled apart) and where they met; after each
    attempt that found a path, a hand-off step: the full-size body swept along the path,
    with the objects it overlaps numbered in order along the path — the push planner's
    sub-goals. Beside it, the pseudocode of the shrinking loop: an attempt that found a path
    highlights ``return it``, one that failed the shrink step, a hand-off the last line.

    Parameters
    ----------
    trace
        A trace of the ``mincol`` or ``rrt`` planner (``trace.rrt`` holds the attempts).

    Examples
    --------
    >>> from namo_edu.scenarios import fig3_scene
    >>> from namo_edu.planners import plan
    >>> ex = RRTExplorer(plan(fig3_scene(), "mincol", seed=0, samples=1, max_level=1).trace)
    >>> ex.header.value.startswith("IDBFS depth 0 · sample 0 · shrink step 0 · scale 1.00")
    True
    """

    def __init__(self, trace: SearchTrace) -> None:
        self.trace = trace
        self.scene = scene_of(trace)
        if not trace.rrt:
            raise ValueError("trace: it holds no RRT-Connect attempts (use the mincol or rrt planner)")
        self.steps_: list[tuple[int, bool]] = []
        for i, att in enumerate(trace.rrt):
            self.steps_.append((i, False))
            if att["success"] and att.get("path"):
                self.steps_.append((i, True))
        self._subgoals: dict[int, list[str]] = {}
        self._shrink_events = {int(e.data["attempt"]): e for e in trace.events
                               if e.kind == "shrink" and "attempt" in e.data}
        self._rung = {i: shrink_step(float(att["area"])) for i, att in enumerate(trace.rrt)}
        marks = [(k, "▽", f"shrink step {self._rung[i]}") for k, (i, h) in enumerate(self.steps_)
                 if not h and self._rung[i] > 0]
        marks += [(k, "★", "hand-off to the push planner") for k, (_, h) in enumerate(self.steps_) if h]
        super().__init__(len(self.steps_), sorted(marks))
        self.refresh()

    def attempt(self, k: int | None = None) -> dict[str, object]:
        """The RRT attempt shown at step ``k`` (the current one by default).

        Parameters
        ----------
        k
            A step, or None for the current one.

        Returns
        -------
        dict
            An entry of ``trace.rrt``.
        """
        return self.trace.rrt[self.steps_[self.cursor if k is None else k][0]]

    def subgoals(self, k: int | None = None) -> list[str]:
        """The objects the full-size body swept along step ``k``'s path overlaps, in order.

        Parameters
        ----------
        k
            A step, or None for the current one.

        Returns
        -------
        list of str
            The push planner's sub-goals (empty when the attempt found no path).
        """
        i = self.steps_[self.cursor if k is None else k][0]
        if i not in self._subgoals:
            path = [Pose(*p) for p in self.trace.rrt[i].get("path") or []]
            self._subgoals[i] = (subgoals_along(self.scene, self.trace.states[0], path, *HANDOFF_STEP)
                                 if path else [])
        return self._subgoals[i]

    def pseudocode(self) -> tuple[pc.Listing, ...]:
        """The shrinking RRT-Connect of Sec. IV-A.

        Returns
        -------
        tuple of namo_edu.pseudocode.Listing
        """
        return (pc.SHRINKING_RRT,)

    def pseudocode_lines(self, k: int) -> tuple[int | None, ...]:
        """The line of step ``k``: its attempt's ``shrink`` event's, or the hand-off's.

        Parameters
        ----------
        k
            A step.

        Returns
        -------
        tuple
            (line,).
        """
        i, handoff = self.steps_[k]
        if handoff:
            return (pc.HANDOFF_LINE,)
        event = self._shrink_events.get(i) or TraceEvent("shrink", {"success": self.trace.rrt[i]["success"]})
        return (pc.line_of(event, pc.SHRINKING_RRT.key),)

    def render(self, k: int, caption: bool = False) -> bytes:
        i, handoff = self.steps_[k]
        names = self.subgoals(k) if handoff else None
        return figure_png(rrt_figure(self.trace, i, handoff=handoff, subgoals=names,
                                     caption=self.caption(k) if caption else "", legend=caption))

    def legend_html(self) -> str:
        """The legend of the two trees, the path, the hand-off and the ladder.

        Returns
        -------
        str
        """
        from ..viz import COLOURS, OKABE_ITO

        return (
            "<small><b>world:</b> "
            f'<span style="color:{OKABE_ITO["bluish_green"]}">━ start tree (thick)</span> · '
            f'<span style="color:{OKABE_ITO["reddish_purple"]}">─ goal tree (thin)</span> · '
            f'<span style="color:{OKABE_ITO["orange"]}">★</span> where the trees met · ━ path · '
            f'<span style="color:{COLOURS["footprint"]}">▨</span> full-size body swept (hand-off) · '
            "numbers: the sub-goals in order · <b>ladder:</b> bar = body area, "
            f'<span style="color:{OKABE_ITO["bluish_green"]}">■ ✓ found a path</span>, '
            f'<span style="color:{OKABE_ITO["vermillion"]}">▨ ✗ failed</span></small>')

    def header_text(self, k: int) -> str:
        i, handoff = self.steps_[k]
        att = self.trace.rrt[i]
        kind = "hand-off" if handoff else f"shrink step {self._rung[i]} · scale {float(att['scale']):.2f}"
        return f"IDBFS depth {att['depth']} · sample {att['sample']} · {kind} · step {k + 1}/{self.n_steps}"

    def narration_text(self, k: int) -> str:
        i, handoff = self.steps_[k]
        att = self.trace.rrt[i]
        area = 100 * float(att["area"])
        if handoff:
            names = self.subgoals(k)
            if not names:
                return "The full-size body swept along this path overlaps no object: no push is needed."
            listed = ", ".join(f"{j}. {n}" for j, n in enumerate(names, 1))
            return (f"Hand-off: the full-size body swept along the path is the footprint. It overlaps "
                    f"{listed}: these are the push planner's sub-goals, in order along the path.")
        trees = (f"start tree {len(att['start_tree']['q'])} nodes, "
                 f"goal tree {len(att['goal_tree']['q'])} nodes")
        if att["success"]:
            return (f"RRT-Connect with the body at scale {float(att['scale']):.2f} ({area:.0f} % of its "
                    f"area) found a path: the two trees met ({trees}).")
        return (f"RRT-Connect with the body at scale {float(att['scale']):.2f} ({area:.0f} % of its "
                f"area) failed: {att['reason']} ({trees}). Shrink step: the area × 0.9, try again.")

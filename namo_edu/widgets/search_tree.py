"""Step through a push search: Level 1 and Level 2 trees beside the world (Sec. IV-B, IV-C)."""

from __future__ import annotations

import html
import math
from collections.abc import Callable
from typing import Any

import ipywidgets as W

from .. import narration as nar
from .. import pseudocode as pc
from ..model import Push, PushOutcome, WorldState
from ..se2 import wrap
from ..trace import SearchTrace, TraceNode
from ..views import figure_png, scene_of
from ..views.search import search_figure, tree_nodes
from ._base import LABEL_STYLE, Explorer, control_layout, wrapping_row

SimulateFn = Callable[[WorldState, Push, Any], PushOutcome]

#: Event kinds left out by ``events="search"``: footprint samples that were never searched.
_SAMPLING = ("placement", "pruned")


def _searched(trace: SearchTrace, k: int) -> bool:
    """Is event ``k`` part of a search (not the sampling of a footprint nobody searched)?"""
    ev = trace.events[k]
    if ev.kind not in _SAMPLING or "node" in ev.data:
        return True
    if ev.kind == "pruned":
        return False
    if not ev.data.get("objects"):
        return True  # a free footprint: the plan
    for later in trace.events[k + 1:]:
        if later.kind == "subgoal":
            return True
        if later.kind in ("placement", "depth", "plan"):
            return False
    return False


def _outcome_words(status: str, blocking: str | None) -> str:
    """``"blocked by o14"``, ``"cleared (touched o12 on the way)"``, ``"infeasible"``, …"""
    who = nar.blocker_words(blocking)
    if status == "blocked":
        return f"blocked by {who}"
    if blocking:
        return f"{status} (touched {who} on the way)"
    return status


class SearchTreeExplorer(Explorer):
    """Replay a push-search trace step by step; never re-runs the search.

    The world (footprint shaded, the push as arrow + trail + ghost, the blocking object
    outlined) sits beside the search tree (one row per tree depth, Level 1 and Level 2
    labelled, the IDBFS depth limit as a grey band, outcomes as marker + colour + legend
    text, the current node ringed). Under them: the queue strip, the narration, and a
    timeline with markers (IDBFS depth raised ▮, blocking object found ⊣, level raised ▲,
    sub-goal solved ✓, plan found ★).

    Beside them, the pseudocode of Algorithm 3 (IDBFS) and of the push search it calls
    (Algorithms 1–2), the line each step executes highlighted (▶; ▷ in Algorithm 3: the
    call it runs in), see :mod:`namo_edu.pseudocode`.

    Besides the stepper (see :class:`~namo_edu.widgets.Explorer`):

    * **show a node** — :meth:`select` (the "show node" drop-down): the world at any tree
      node's state, with its push;
    * **predict, then reveal** — :meth:`question` / :meth:`answer`: "which object will block
      the next push?", checked against the trace;
    * **try your own push** — :meth:`try_push` simulates a push of the learner's choice from
      the state shown (this one needs pymunk; everything else replays the trace).

    Parameters
    ----------
    trace
        A trace from :func:`namo_edu.planners.plan` (planners ``straight`` or ``mincol``),
        or loaded with :meth:`namo_edu.trace.SearchTrace.load`.
    events
        ``"all"`` (every event) or ``"search"`` (leave out footprint samples that were
        never searched and their pruning: the search itself, step by step).
    simulate_fn
        What :meth:`try_push` simulates with: ``simulate_fn(state, push, region)``; by
        default a :class:`namo_edu.physics.World` of the trace's scene, made on first use.

    Examples
    --------
    >>> from namo_edu.scenarios import fig4_scene
    >>> from namo_edu.planners import plan
    >>> ex = SearchTreeExplorer(plan(fig4_scene(), "straight", seed=0).trace)
    >>> ex.header.value
    'IDBFS depth 0 · step 1/198'
    >>> ex.step_btn.click(); ex.cursor
    1
    """

    def __init__(self, trace: SearchTrace, *, events: str = "all",
                 simulate_fn: SimulateFn | None = None) -> None:
        self.trace = trace
        self.scene = scene_of(trace)
        if events not in ("all", "search"):
            raise ValueError(f"events: must be 'all' or 'search', not {events!r}")
        self.steps_ = [k for k, e in enumerate(trace.events)
                       if events == "all" or _searched(trace, k)]
        if not self.steps_:
            raise ValueError("trace: it has no events to step through")
        self._index = {ev: i for i, ev in enumerate(self.steps_)}
        self._infos: dict[int, nar.StepInfo] = {}
        self.selected: int | None = None
        self._simulate_fn = simulate_fn
        marks = [(self._index[m.step], m.symbol, m.label) for m in nar.timeline(trace)
                 if m.step in self._index]
        # Widgets beyond the stepper: node picker, quiz, try-your-own push.
        self.node_picker = W.Dropdown(options=[("(the step's node)", -1)], value=-1,
                                      description="show node", layout=control_layout("420px"),
                                      style=LABEL_STYLE)
        self.question_text = W.HTML()
        self.question_text.add_class("namo-question")
        movable = [o.name for o in self.scene.obstacles if o.movable]
        self.guess = W.Dropdown(options=[*movable, "wall"], description="your guess",
                                layout=control_layout("220px"), style=LABEL_STYLE)
        self.check_btn = W.Button(description="Check", tooltip="check your guess against the trace",
                                  layout=control_layout())
        self.feedback = W.HTML()
        self.feedback.add_class("namo-feedback")
        self.try_object = W.Dropdown(options=movable, description="object",
                                     layout=control_layout("200px"), style=LABEL_STYLE)
        self.try_angle = W.IntSlider(min=0, max=345, step=15, value=0, description="angle (°)",
                                     style=LABEL_STYLE)
        self.try_btn = W.Button(description="Try push", tooltip="simulate this push from the state shown",
                                layout=control_layout())
        self.try_image = W.Image(format="png")
        self.try_text = W.HTML()
        self.try_text.add_class("namo-try")
        super().__init__(len(self.steps_), marks)
        self.node_picker.observe(self._on_pick, names="value")
        self.check_btn.on_click(lambda _: self.answer(str(self.guess.value)))
        self.try_btn.on_click(lambda _: self.try_push(str(self.try_object.value),
                                                      math.radians(int(self.try_angle.value))))
        self.refresh()

    # ------------------------------------------------------------------ layout

    def legend_html(self) -> str:
        """The tree's legend: each outcome's marker, colour, icon and words.

        Returns
        -------
        str
        """
        from ..views.search import OUTCOME_STYLE

        glyph = {"o": "●", "*": "★", "^": "▲", "X": "✖", "x": "×", "s": "■", "D": "◆"}
        items = [f'<span style="color:{colour}">{glyph[marker]}</span> {html.escape(nar.OUTCOMES[key][1])} '
                 f"{html.escape(nar.OUTCOMES[key][0])}" for key, (marker, colour) in OUTCOME_STYLE.items()]
        return ("<small><b>tree:</b> " + " · ".join(items) + " · ◯ ring: the current node · grey band: "
                "beyond the IDBFS depth</small>")

    def player_note(self) -> str:
        return ("In a notebook this explorer also shows any tree node's state (show node), asks "
                "which object will block the next push (Predict, then reveal) and simulates a push "
                "of your own (Try your own push).")

    def _layout(self) -> list[W.Widget]:
        quiz = W.VBox([self.question_text, wrapping_row([self.guess, self.check_btn]), self.feedback])
        own = W.VBox([wrapping_row([self.try_object, self.try_angle, self.try_btn]), self.try_text,
                      self.try_image])
        extras = W.Accordion(children=[quiz, own])
        extras.set_title(0, "Predict, then reveal")
        extras.set_title(1, "Try your own push")
        base = super()._layout()[:-1]  # the controls go in a row with the node picker
        return [*base, wrapping_row([self.controls, self.node_picker]), extras]

    # ------------------------------------------------------------------ the step

    def pseudocode(self) -> tuple[pc.Listing, ...]:
        """Algorithm 3 (IDBFS), then the push search it calls (Algorithms 1–2).

        Returns
        -------
        tuple of namo_edu.pseudocode.Listing
        """
        return (pc.IDBFS, pc.PUSH_SEARCH)

    def pseudocode_lines(self, k: int) -> tuple[int | None, ...]:
        """The lines the step's event executes (:data:`namo_edu.pseudocode.EVENT_LINES`).

        Parameters
        ----------
        k
            An explorer step.

        Returns
        -------
        tuple
            (line of Algorithm 3, line of the push search or None).
        """
        return pc.lines_in(self.pseudocode(), self.trace.events[self.event_index(k)])

    def event_index(self, k: int | None = None) -> int:
        """The trace event shown at explorer step ``k`` (the current step by default).

        Parameters
        ----------
        k
            An explorer step, or None for the current one.

        Returns
        -------
        int
        """
        return self.steps_[self.cursor if k is None else k]

    def step_of(self, event: int) -> int:
        """The explorer step (0-based) that shows trace event ``event``: the inverse of :meth:`event_index`.

        Parameters
        ----------
        event
            An index into ``trace.events``.

        Returns
        -------
        int
            The step; with ``events="search"`` it differs from the event index.

        Raises
        ------
        ValueError
            If this explorer leaves that event out (a footprint sample nobody searched).

        Examples
        --------
        >>> from namo_edu.scenarios import fig4_scene
        >>> from namo_edu.planners import plan
        >>> ex = SearchTreeExplorer(plan(fig4_scene(), "straight", seed=0).trace, events="search")
        >>> ex.step_of(196), ex.event_index(ex.step_of(196))
        (134, 196)
        """
        if event not in self._index:
            raise ValueError(f"event: {event} is not one of this explorer's steps")
        return self._index[event]

    def info(self, k: int | None = None) -> nar.StepInfo:
        """Everything said about step ``k``: header, narration, node, queue, blocking.

        Parameters
        ----------
        k
            An explorer step, or None for the current one.

        Returns
        -------
        namo_edu.narration.StepInfo
        """
        ev = self.event_index(k)
        if ev not in self._infos:  # header, narration and queue all read it: compute once
            self._infos[ev] = nar.step_info(self.trace, ev)
        return self._infos[ev]

    @property
    def node(self) -> TraceNode | None:
        """The node shown: the selected one, or the one the current step concerns."""
        if self.selected is not None:
            return self.trace.nodes[self.selected]
        return nar.current_node(self.trace, self.event_index())

    def view_key(self, k: int) -> tuple[Any, ...]:
        return (k, self.selected)

    def render(self, k: int, caption: bool = False) -> bytes:
        fig = search_figure(self.trace, self.event_index(k), node=self.selected, caption=caption)
        if caption:  # the explorer's own numbering, not the trace's
            for text in fig.texts:
                if text.get_text() == self.info(k).header:
                    text.set_text(self.header_text(k))
        return figure_png(fig)

    def header_text(self, k: int) -> str:
        head = self.info(k).header
        return head.rsplit(" · step ", 1)[0] + f" · step {k + 1}/{self.n_steps}"

    def narration_text(self, k: int) -> str:
        info = self.info(k)
        return info.narration + (f" Means-end chain: {info.chain}." if info.chain else "")

    def queue_html(self, k: int) -> str:
        items = self.info(k).queue
        if not items:
            return "<b>queue:</b> empty"
        chips = "".join(f'<span class="namo-chip{" namo-front" if i == 0 else ""}">'
                        f"{html.escape(q.label())}</span>" for i, q in enumerate(items))
        return f"<b>queue</b> (front first): {chips}"

    def refresh(self) -> None:
        super().refresh()
        self._update_picker()
        self._update_question()

    def goto(self, k: int) -> None:
        picked = self.selected is not None
        self.selected = None  # stepping leaves a node picked on the tree
        before = self.cursor
        super().goto(k)
        if picked and self.cursor == before:  # the slider did not move: redraw ourselves
            self.refresh()

    # ------------------------------------------------------------------ node picking

    def _tree_nodes(self, whole: bool = False) -> list[TraceNode]:
        """The nodes of the tree shown, as far as the search has grown it (or all of it)."""
        return tree_nodes(self.trace, self.event_index(), whole=whole)

    def _update_picker(self) -> None:
        opts = [("(the step's node)", -1)] + [(nar.node_label(n), n.id) for n in self._tree_nodes()]
        value = self.selected if self.selected is not None else -1
        self._picking = True
        try:
            self.node_picker.options = opts
            self.node_picker.value = value if any(v == value for _, v in opts) else -1
        finally:
            self._picking = False

    def _on_pick(self, change: dict[str, Any]) -> None:
        if getattr(self, "_picking", False):
            return
        v = int(change["new"])
        self.select(None if v < 0 else v)

    def select(self, node: int | None) -> None:
        """Show tree node ``node``'s world state and push (None: back to the step's node).

        Parameters
        ----------
        node
            A node id of the tree shown.
        """
        if node is not None and not 0 <= node < len(self.trace.nodes):
            raise ValueError(f"node: n{node} is not in this trace")
        self.selected = node
        k = self.cursor
        self.image.value = self.png(k)
        if node is not None:
            n = self.trace.nodes[node]
            what = ("the state its sub-goal starts from" if n.status == "root" else
                    f"its push ({nar.OUTCOMES[nar.outcome_of(n)][0]})")
            self.narration.value = html.escape(
                f"Showing {nar.node_label(n)}: {what}. Step on to return to the search.", quote=False)
        else:
            self.narration.value = html.escape(self.narration_text(k), quote=False)
        self._update_picker()

    # ------------------------------------------------------------------ predict, then reveal

    def next_blocked_push(self) -> int | None:
        """The explorer step of the next push after the cursor that gets blocked, if any."""
        for k in range(self.cursor + 1, self.n_steps):
            ev = self.trace.events[self.event_index(k)]
            if ev.kind == "push" and self.trace.nodes[int(ev.data["node"])].status == "blocked":
                return k
        return None

    def question(self) -> str | None:
        """"Which object will block this push?" for the next blocked push, or None."""
        k = self.next_blocked_push()
        if k is None:
            return None
        n = self.trace.nodes[int(self.trace.events[self.event_index(k)].data["node"])]
        return (f"Next blocked push: n{n.id} pushes {n.object} at {nar.deg(n.angle)} (Level {n.level}). "
                "Which object will block it?")

    def _update_question(self) -> None:
        q = self.question()
        none_left = "No blocked push is left in this trace."
        self.question_text.value = html.escape(q, quote=False) if q else none_left
        self.check_btn.disabled = q is None

    def answer(self, guess: str) -> bool:
        """Check a guess for :meth:`question` against the trace, then reveal that step.

        Parameters
        ----------
        guess
            An object name, or ``"wall"`` (a wall or a fixed object).

        Returns
        -------
        bool
            Whether the guess was right. The explorer then jumps to the push.
        """
        k = self.next_blocked_push()
        if k is None:
            self.feedback.value = "There is no blocked push left to predict."
            return False
        n = self.trace.nodes[int(self.trace.events[self.event_index(k)].data["node"])]
        right = guess == n.blocking
        who = nar.blocker_words(n.blocking)
        verdict = "Right" if right else f"Not quite: you said {guess}"
        self.goto(k)
        self.feedback.value = html.escape(f"{verdict}. {n.object} at {nar.deg(n.angle)} was "
                                          f"blocked by {who} (step {k + 1}).", quote=False)
        return right

    # ------------------------------------------------------------------ try your own push

    def try_push(self, obj: str, angle: float) -> PushOutcome | None:
        """Simulate a push of the learner's choice, beside the planner's (needs pymunk).

        It starts where the planner's pushes of this step start: at a push, from the state
        before that push; at an expansion, from the state its task starts from (at Level 2,
        the state before Level 1). It runs with the region the planner's pushes of that
        task must leave (the footprint, or at Level 2 the region the blocked object would
        sweep), so termination rule 2 applies as in the search; an object not on that
        region is pushed until rule 1 or the distance cap.

        Parameters
        ----------
        obj
            A movable object's name.
        angle
            Push direction (rad).

        Returns
        -------
        PushOutcome or None
            None when no simulator is available (pymunk missing): the reason is shown.
        """
        import shapely

        from ..views import _figure, region_geometry
        from ..views.search import step_state
        from ..viz import draw_push, draw_world

        ev = self.event_index()
        start, node, pushing = step_state(self.trace, ev, self.selected)
        # A push of the planner's from this start: the push shown, or the task's first one.
        task: TraceNode | None = None
        if node is not None:
            task = node if pushing else next(iter(self.trace.children(node.id)), None)
        state = self.trace.states[start]
        region = None
        why = "there is no region to clear at this step"
        if task is not None:
            region = region_geometry(self.trace, task.region)
            why = f"{obj} is not on the region to clear"
            body = shapely.Polygon(self.scene.obstacle(obj).placed(state.poses[self.scene.index(obj)]))
            if region.is_empty or not region.intersects(body):
                region = None
        try:
            out = self._simulator()(state, Push(obj, angle), region)
        except ImportError as exc:
            self.try_text.value = html.escape(
                f"Trying a push needs pymunk, which is not importable ({exc}).", quote=False)
            return None
        fig = _figure(5.0, 3.0)
        ax = fig.add_subplot()
        if out.status == "infeasible":
            draw_world(self.scene, state, ax=ax, highlight=(obj,))
        else:
            draw_push(self.scene, state, out, ax=ax)
        ax.set_aspect("equal")
        self.try_image.value = figure_png(fig)
        text = f"Your push {obj} at {nar.deg(angle)}: {_outcome_words(out.status, out.blocking)}, "
        text += f"{out.distance:.1f} cm" + ("." if region is not None else
                                           f" ({why}, so the push ran until rule 1 or the distance cap).")
        tree = self._tree_nodes(whole=True)
        same = [n for n in tree if n.before == start and n.object == obj and n.angle is not None
                and abs(wrap(n.angle - angle)) < 1e-6]
        if same:
            p = same[0]
            text += (f" The planner tried the same push as n{p.id}: "
                     f"{_outcome_words(p.status, p.blocking)}.")
        good = [n for n in tree if n.before == start and n.result in ("solved", "subgoal")]
        if good:
            text += " From this state the planner's push(es) that worked: " + ", ".join(
                f"{n.object} at {nar.deg(n.angle)} (n{n.id})" for n in good[:3]) + "."
        self.try_text.value = html.escape(text, quote=False)
        return out

    def _simulator(self) -> SimulateFn:
        if self._simulate_fn is None:
            from ..physics import World

            self._simulate_fn = World(self.scene).simulate_push
        return self._simulate_fn

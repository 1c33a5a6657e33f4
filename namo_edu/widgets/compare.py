"""Planners side by side: one room, their results in one table, their traces stepped together."""

from __future__ import annotations

import html
from collections.abc import Callable, Sequence
from typing import Any

import ipywidgets as W

from ..comparison import effort_markdown
from ..placement import OverlapMaps
from ..planners import PlanResult
from ..scenarios import fig3_scene
from ..tables import SUMMARY_HEADER, summarize
from ._base import Explorer, control_layout, static_player_requested, wrapping_row
from ._player import PLAYER_BUDGET
from .placement import PlacementExplorer
from .rrt import RRTExplorer
from .search_tree import SearchTreeExplorer


def explorer_for(result: PlanResult) -> Explorer | None:
    """The explorer that replays a planner's trace, or None when it has nothing to step.

    Push planners (``straight``, ``mincol``) open a :class:`SearchTreeExplorer`; the
    baseline (``rrt``) an :class:`RRTExplorer` of its attempt.

    Parameters
    ----------
    result
        A planner's result.

    Returns
    -------
    Explorer or None
        None when the trace holds no step (e.g. the baseline's start pose is in collision).
    """
    try:
        if result.planner == "rrt":
            return RRTExplorer(result.trace)
        return SearchTreeExplorer(result.trace)
    except ValueError:  # the trace has no events / no RRT attempts
        return None


def _table_html(results: Sequence[PlanResult]) -> str:
    def row(cells: Sequence[str], tag: str) -> str:
        return "<tr>" + "".join(f"<{tag}>{html.escape(c)}</{tag}>" for c in cells) + "</tr>"

    body = "".join(row(summarize(r).cells(), "td") for r in results)
    return f"<table class='namo-compare'>{row(SUMMARY_HEADER, 'th')}{body}</table>"


class SideBySide:
    """Explorers stepped together: shared first, back, step, last buttons and a slider.

    Each explorer goes to the shared step number, stopping at its own last step, and keeps
    its own controls too. :class:`Compare` shows planners this way; an exercise shows the
    learner's run beside the reference's (:func:`exercise_explorer`).

    Parameters
    ----------
    explorers
        The explorers, in order; None for a run with nothing to step (its note says why).
    labels
        A heading per explorer.
    notes
        What to show in place of a missing explorer (one per explorer; ignored for others).

    Attributes
    ----------
    explorers : list of Explorer or None
    slider : ipywidgets.IntSlider
        The shared step (0-based).
    first_btn, back_btn, step_btn, last_btn : ipywidgets.Button
    widget : ipywidgets.VBox
        Everything, for display.
    """

    def __init__(self, explorers: Sequence[Explorer | None], labels: Sequence[str],
                 notes: Sequence[str] | None = None) -> None:
        self.explorers = list(explorers)
        self.labels = list(labels)
        notes = list(notes) if notes is not None else ["nothing to step"] * len(self.explorers)
        n = max((e.n_steps for e in self.explorers if e is not None), default=1)
        self.slider = W.IntSlider(min=0, max=n - 1, value=0, description="all at step", readout=True,
                                  continuous_update=False, layout=W.Layout(width="60%"))
        self.slider.observe(lambda _: self._sync(), names="value")
        buttons = []
        for label, move in (("|◀ first", lambda: 0), ("◀ Back", lambda: self.slider.value - 1),
                            ("Step ▶", lambda: self.slider.value + 1), ("last ▶|", lambda: n - 1)):
            b = W.Button(description=label, tooltip=f"{label.strip('|◀▶ ')}: every explorer",
                         layout=control_layout())
            b.on_click(lambda _, m=move: self.goto(m()))
            buttons.append(b)
        self.first_btn, self.back_btn, self.step_btn, self.last_btn = buttons
        panels = [W.VBox([W.HTML(f"<b>{html.escape(label)}</b>"),
                          e.widget if e is not None else W.HTML(html.escape(note))],
                         layout=W.Layout(flex="1 1 480px", min_width="0"))
                  for label, e, note in zip(self.labels, self.explorers, notes, strict=True)]
        row = W.HBox(panels, layout=W.Layout(flex_flow="row wrap", align_items="flex-start"))
        self.widget = W.VBox([self.slider, wrapping_row(buttons), row])
        self._notes = notes

    def goto(self, k: int) -> None:
        """Move every explorer to step ``k`` (clamped to each one's steps).

        Parameters
        ----------
        k
            A step (0-based).
        """
        self.slider.value = max(0, min(int(self.slider.max), int(k)))

    def _sync(self) -> None:
        for e in self.explorers:
            if e is not None:
                e.goto(min(int(self.slider.value), e.n_steps - 1))

    def players_html(self) -> str:
        """Each explorer's offline player under its heading, for a page without a kernel.

        Returns
        -------
        str
            HTML; each player steps on its own (a static page cannot link them).
        """
        share = PLAYER_BUDGET // max(1, len(self.explorers))
        return "\n".join(
            f"<h4>{html.escape(label)}</h4>"
            + (e.player_html(max_bytes=share) if e is not None else f"<p>{html.escape(note)}</p>")
            for label, e, note in zip(self.labels, self.explorers, self._notes, strict=True))

    def text(self) -> str:
        """The plain-text stand-in of the display: each explorer's header at its step."""
        return "\n".join(f"{label}: " + (e.header_text(e.cursor) if e is not None else note)
                         for label, e, note in zip(self.labels, self.explorers, self._notes, strict=True))

    def _repr_mimebundle_(self, **kwargs: Any) -> Any:
        """The live widget; with ``NAMO_EDU_STATIC_PLAYER=1`` also the offline players."""
        bundle = self.widget._repr_mimebundle_(**kwargs)
        data = bundle[0] if isinstance(bundle, tuple) else bundle
        if isinstance(data, dict):
            data = {**data, "text/plain": self.text()}
            if static_player_requested():
                data["text/html"] = self.players_html()
            return (data, bundle[1]) if isinstance(bundle, tuple) else data
        return bundle


class Compare(SideBySide):
    """The planners' results on one room: a table, then their explorers stepped together.

    The shared controls (``|◀ first``, ``◀ Back``, ``Step ▶``, ``last ▶|`` and a slider) move
    every explorer to the same step number, each stopping at its own last step; each
    explorer keeps its own controls too.

    Parameters
    ----------
    results
        The planners' results on the same room (e.g. ``[plan(scene, p, seed) for p in
        PLANNERS]``).

    Attributes
    ----------
    table : ipywidgets.HTML
        Success, pushes, pushes simulated, time, footprint area and the objects on it.
    effort : str
        The push planners' search effort beside the exhaustive ``(ng)^n`` (Markdown, see
        :func:`namo_edu.comparison.effort_markdown`).

    Raises
    ------
    ValueError
        With no results, or results of different rooms.
    """

    def __init__(self, results: Sequence[PlanResult]) -> None:
        if not results:
            raise ValueError("results: give at least one planner's result")
        names = {r.scenario.name for r in results}
        if len(names) > 1:
            raise ValueError(f"results: they plan different rooms ({', '.join(sorted(names))})")
        self.results = list(results)
        super().__init__([explorer_for(r) for r in self.results], [r.planner for r in self.results],
                         [f"nothing to step: {r.reason}" for r in self.results])
        self.table = W.HTML(_table_html(self.results))
        self.effort = effort_markdown(self.results)
        self.widget = W.VBox([self.table, *self.widget.children])

    def text(self) -> str:
        """One line per planner: success or reason, pushes, pushes simulated (plain text)."""
        return "\n".join(f"{s.planner}: {'plan' if s.success else 'no plan (' + s.reason + ')'}, "
                         f"{s.pushes} pushes, {s.simulated} pushes simulated"
                         for s in map(summarize, self.results))

    def players_html(self) -> str:
        """The table and each explorer's offline player, for a page without a kernel.

        Returns
        -------
        str
        """
        return f"{self.table.value}\n{super().players_html()}"


def exercise_explorer(name: str, fn: Callable[..., Any]) -> SideBySide:
    """A learner's rule at work beside the reference: the two runs, stepped together.

    The run is the exercise's demonstration (:func:`namo_edu.exercises.runs`): the same
    room planned (or, for the overlap map, the same maps computed) once with the learner's
    function in place of the package's, once with the package's.

    Parameters
    ----------
    name
        An exercise (:func:`namo_edu.exercises.names`).
    fn
        The learner's function.

    Returns
    -------
    SideBySide
        "yours" and "reference"; where the learner's function raised, its panel says what.
    """
    from ..exercises import runs

    try:
        mine, ref = runs(name, fn)
    except NotImplementedError:
        return _reference_only(name, "not implemented yet")
    except Exception as exc:  # the learner's code: say what it raised, never a traceback
        return _reference_only(name, f"your function raised {type(exc).__name__}: {exc}")
    return SideBySide([_explore(name, mine), _explore(name, ref)], ["yours", "reference"],
                      [_nothing(mine), _nothing(ref)])


def _explore(name: str, run: Any) -> Explorer | None:
    if isinstance(run, OverlapMaps):
        return PlacementExplorer(fig3_scene(), maps=run)
    if name == "shrink_ladder":
        try:
            return RRTExplorer(run.trace)
        except ValueError:
            return None
    return explorer_for(run)


def _nothing(run: Any) -> str:
    return f"nothing to step: {run.reason}" if isinstance(run, PlanResult) else "nothing to step"


def _reference_only(name: str, note: str) -> SideBySide:
    from ..exercises import reference, runs  # lazily: exercises imports the physics (pymunk)

    ref = runs(name, reference(name))[1]
    return SideBySide([None, _explore(name, ref)], ["yours", "reference"], [note, _nothing(ref)])

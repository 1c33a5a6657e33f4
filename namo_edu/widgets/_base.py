"""The stepper every explorer shares: controls, cursor, cached views, exports.

An explorer is a list of steps and a pure function ``step → (PNG, header, narration)``
(teaching.md: "every view is a pure function of (trace, cursor)"). The buttons, the
slider and Play only move the cursor; stepping back shows exactly what was shown before,
because the view of a step is computed once and cached.
"""

from __future__ import annotations

import base64
import html
import io
import os
from collections import OrderedDict
from pathlib import Path
from typing import Any

import ipywidgets as W

from .. import pseudocode as pc
from ..files import atomic_path
from ._player import PLAYER_BUDGET, player_fragment, player_page

#: Set to ``1`` in a kernel's environment to make explorers also display their offline
#: player (``text/html``): for notebooks executed into static pages (the docs site).
STATIC_PLAYER_ENV = "NAMO_EDU_STATIC_PLAYER"


def static_player_requested() -> bool:
    """Is :data:`STATIC_PLAYER_ENV` set to ``1``? (An explicit switch; nothing is sniffed.)

    Returns
    -------
    bool
    """
    return os.environ.get(STATIC_PLAYER_ENV) == "1"

#: Play speeds offered (steps per second).
SPEEDS = {"0.5×": 2000, "1×": 1000, "2×": 500, "4×": 250, "8×": 125}

_CSS = """
<style>
.namo-header { font-weight: 600; font-size: 14px; }
.namo-narration { font-size: 14px; line-height: 1.4; min-height: 2.8em; }
.namo-queue span.namo-chip { display: inline-block; border: 1px solid #555; border-radius: 4px;
  padding: 0 4px; margin: 1px 2px; font-family: monospace; font-size: 12px; }
.namo-queue span.namo-chip.namo-front { border-width: 2px; }
.namo-timeline { position: relative; height: 22px; border-bottom: 1px solid #999; }
.namo-timeline span { position: absolute; top: 0; font-size: 13px; transform: translateX(-50%); }
.namo-timeline span.namo-cursor { top: -2px; color: #000; font-weight: 700; }
""" + pc.CSS + """</style>
"""


def control_layout(width: str = "auto") -> W.Layout:
    """The layout of a control in the explorer's rows: its own width, never squeezed.

    A flex row shrinks its items when it runs out of room, and a button then cuts its label
    short ("|◀ …"): controls keep their width (``flex: 0 0 auto``) and the rows wrap instead.

    Parameters
    ----------
    width
        A CSS width; ``auto`` (the default): as wide as the label.

    Returns
    -------
    ipywidgets.Layout
    """
    return W.Layout(width=width, flex="0 0 auto")


def wrapping_row(children: list[W.Widget]) -> W.HBox:
    """A row of controls that wraps onto a second line rather than squeezing them.

    Parameters
    ----------
    children
        The widgets of the row.

    Returns
    -------
    ipywidgets.HBox
    """
    return W.HBox(children, layout=W.Layout(flex_flow="row wrap", align_items="center"))


#: Dropdowns and sliders: the description as wide as its words (ipywidgets cuts it at 80 px).
LABEL_STYLE = {"description_width": "initial"}


class Explorer:
    """A step-through view: first, back, step, last, Play/Pause, speed, a slider; starts paused.

    Subclasses set the steps and implement :meth:`render` (the picture, pure in the step)
    and :meth:`header_text` / :meth:`narration_text`.

    Parameters
    ----------
    n_steps
        How many steps there are (at least 1).
    markers
        Timeline markers: (step, symbol, label).

    Attributes
    ----------
    first_btn, back_btn, step_btn, last_btn : ipywidgets.Button
        ``"|◀ first"`` (⏮), ``"◀ Back"``, ``"Step ▶"``, ``"last ▶|"`` (⏭): plain glyphs that
        every browser font has, each button as wide as its label (the row wraps before a
        label is cut), with a tooltip.
    play : ipywidgets.Play
        Plays the steps in the browser (linked to the slider there).
    speed : ipywidgets.Dropdown
        Play speed.
    slider : ipywidgets.IntSlider
        The cursor (0-based); the arrow keys move it when it has the focus.
    header, narration, queue, timeline : ipywidgets.HTML
        The texts of the current step (CSS classes ``namo-header``, ``namo-narration``, …).
    code : ipywidgets.HTML
        The pseudocode of :meth:`pseudocode`, the line executed at this step highlighted
        (class ``namo-code``, see :func:`namo_edu.pseudocode.listing_html`); beside the
        picture and its texts, or under them on a narrow page. Empty for an explorer
        without pseudocode.
    image : ipywidgets.Image
        The picture of the current step (class ``namo-view``).
    widget : ipywidgets.VBox
        Everything, for display.

    Notes
    -----
    A page without a kernel cannot step the widget: :meth:`player_html` is the same view as
    an offline player holding every step, and a notebook executed with
    ``NAMO_EDU_STATIC_PLAYER=1`` displays it beside the widget (see ``_repr_mimebundle_``).
    """

    cache_size = 128

    def __init__(self, n_steps: int, markers: list[tuple[int, str, str]] | None = None) -> None:
        if n_steps < 1:
            raise ValueError("an explorer needs at least one step")
        self.n_steps = n_steps
        self._cache: OrderedDict[tuple[Any, ...], bytes] = OrderedDict()
        self.first_btn = W.Button(description="|◀ first", tooltip="first step", layout=control_layout())
        self.back_btn = W.Button(description="◀ Back", tooltip="one step back", layout=control_layout())
        self.step_btn = W.Button(description="Step ▶", tooltip="one step forward", layout=control_layout())
        self.last_btn = W.Button(description="last ▶|", tooltip="last step", layout=control_layout())
        self.play = W.Play(min=0, max=n_steps - 1, value=0, interval=SPEEDS["1×"], description="Play",
                           tooltip="play the steps", layout=control_layout())
        self.speed = W.Dropdown(options=list(SPEEDS), value="1×", description="speed",
                                layout=control_layout("140px"), style=LABEL_STYLE)
        # No readout: the slider counts from 0, the header ("step 3/198") from 1.
        self.slider = W.IntSlider(min=0, max=n_steps - 1, value=0, description="step", readout=False,
                                  continuous_update=False, layout=W.Layout(width="60%"))
        W.jslink((self.play, "value"), (self.slider, "value"))
        self.header = W.HTML()
        self.header.add_class("namo-header")
        self.narration = W.HTML()
        self.narration.add_class("namo-narration")
        self.queue = W.HTML()
        self.queue.add_class("namo-queue")
        self.timeline = W.HTML()
        self.timeline.add_class("namo-timeline")
        # Natural size (no blurry upscaling), shrunk only to fit a narrow page.
        self.image = W.Image(format="png", layout=W.Layout(width="auto", max_width="100%"))
        self.image.add_class("namo-view")
        self.code = W.HTML(layout=W.Layout(flex="1 1 360px", min_width="300px", max_width="560px"))
        self.code.add_class("namo-code-panel")
        self.markers = markers or []
        self.first_btn.on_click(lambda _: self.first())
        self.back_btn.on_click(lambda _: self.back())
        self.step_btn.on_click(lambda _: self.step())
        self.last_btn.on_click(lambda _: self.last())
        self.speed.observe(self._on_speed, names="value")
        self.slider.observe(lambda _: self.refresh(), names="value")
        self.controls = wrapping_row([self.first_btn, self.back_btn, self.step_btn, self.last_btn,
                                      self.play, self.speed])
        self.widget = W.VBox(self._layout())

    # ------------------------------------------------------------------ the cursor

    @property
    def cursor(self) -> int:
        """The current step (0-based)."""
        return int(self.slider.value)

    def goto(self, k: int) -> None:
        """Jump to step ``k`` (clamped to the steps there are); the slider does the same.

        Parameters
        ----------
        k
            A step (0-based).
        """
        self.slider.value = max(0, min(self.n_steps - 1, int(k)))

    def step(self) -> None:
        """One step forward (the "Step ▶" button)."""
        self.goto(self.cursor + 1)

    def back(self) -> None:
        """One step back (the "◀ Back" button)."""
        self.goto(self.cursor - 1)

    def first(self) -> None:
        """To the first step (⏮)."""
        self.goto(0)

    def last(self) -> None:
        """To the last step (⏭)."""
        self.goto(self.n_steps - 1)

    def _on_speed(self, change: dict[str, Any]) -> None:
        self.play.interval = SPEEDS[str(change["new"])]

    # ------------------------------------------------------------------ subclass API

    def _layout(self) -> list[W.Widget]:
        view: list[W.Widget] = [self.image]
        legend = self.legend_html()
        if legend:
            box = W.HTML(legend)
            box.add_class("namo-legend")
            view.append(box)
        view += [self.queue, self.narration]
        if self.pseudocode():  # the pseudocode beside the picture and its texts; under them when narrow
            from PIL import Image

            width = Image.open(io.BytesIO(self.png(self.cursor))).width  # texts wrap at the picture
            left = W.VBox(view, layout=W.Layout(flex="0 1 auto", max_width=f"min(100%, {width}px)"))
            body: list[W.Widget] = [W.HBox([left, self.code], layout=W.Layout(
                flex_flow="row wrap", align_items="flex-start", grid_gap="4px 16px"))]
        else:
            body = view
        return [W.HTML(_CSS), self.header, *body, self.timeline, self.slider, self.controls]

    def legend_html(self) -> str:
        """The legend under the picture (HTML, the same at every step); empty for none.

        Returns
        -------
        str
        """
        return ""

    def player_note(self) -> str:
        """A sentence under the offline player: what the live widget offers beyond it.

        Returns
        -------
        str
            Empty when the player shows everything the widget does.
        """
        return ""

    def pseudocode(self) -> tuple[pc.Listing, ...]:
        """The pseudocode of the algorithm replayed, shown beside the picture (none by default).

        Outermost first: a listing, then the one it calls (Algorithm 3, then the push search
        of Algorithms 1–2). An explorer that returns listings here and their lines from
        :meth:`pseudocode_lines` gets the line executed highlighted at every step, in the
        widget (:attr:`code`) and in the offline player.

        Returns
        -------
        tuple of namo_edu.pseudocode.Listing
        """
        return ()

    def pseudocode_lines(self, k: int) -> tuple[int | None, ...]:
        """The line of each listing of :meth:`pseudocode` at step ``k`` (1-based, or None).

        The innermost listing with a line holds the line executed; the lines of the
        listings before it are the calls it runs in.

        Parameters
        ----------
        k
            A step (0-based).

        Returns
        -------
        tuple
            One entry per listing.
        """
        return (None,) * len(self.pseudocode())

    def pseudocode_line(self, k: int) -> tuple[str, int] | None:
        """The line executed at step ``k``: (listing key, line number), or None.

        Parameters
        ----------
        k
            A step (0-based).

        Returns
        -------
        tuple or None
            E.g. ``("push_search", 9)``: line 9 of :data:`namo_edu.pseudocode.PUSH_SEARCH`.
        """
        lines = self.pseudocode_lines(k)
        i = pc.executed(lines)
        if i is None:
            return None
        line = lines[i]
        assert line is not None
        return self.pseudocode()[i].key, line

    def pseudocode_html(self, k: int) -> str:
        """The pseudocode panel of step ``k`` (empty without pseudocode).

        Parameters
        ----------
        k
            A step (0-based).

        Returns
        -------
        str
            HTML, see :func:`namo_edu.pseudocode.listing_html`.
        """
        listings = self.pseudocode()
        return pc.listing_html(listings, self.pseudocode_lines(k)) if listings else ""

    def render(self, k: int, caption: bool = False) -> bytes:
        """The PNG of step ``k`` (pure in ``k``); with ``caption``, the texts drawn in (exports).

        Parameters
        ----------
        k
            A step (0-based).
        caption
            Draw the header and the narration into the picture.

        Returns
        -------
        bytes
        """
        raise NotImplementedError

    def caption(self, k: int) -> str:
        """Header and narration of step ``k`` in one line, for pictures that carry their text.

        Parameters
        ----------
        k
            A step (0-based).

        Returns
        -------
        str
        """
        return f"{self.header_text(k)}: {self.narration_text(k)}"

    def header_text(self, k: int) -> str:
        """The header of step ``k`` ("… · step 3/198", counted from 1).

        Parameters
        ----------
        k
            A step (0-based).

        Returns
        -------
        str
        """
        return f"step {k + 1}/{self.n_steps}"

    def narration_text(self, k: int) -> str:
        """The narration (alt text) of step ``k``.

        Parameters
        ----------
        k
            A step (0-based).

        Returns
        -------
        str
        """
        raise NotImplementedError

    def queue_html(self, k: int) -> str:
        """Extra HTML under the picture (the queue strip of the search explorer).

        Parameters
        ----------
        k
            A step (0-based).

        Returns
        -------
        str
        """
        return ""

    def view_key(self, k: int) -> tuple[Any, ...]:
        """What the picture of step ``k`` depends on (the cache key).

        Parameters
        ----------
        k
            A step (0-based).

        Returns
        -------
        tuple
        """
        return (k,)

    # ------------------------------------------------------------------ drawing

    def png(self, k: int) -> bytes:
        """The picture of step ``k``, computed once and cached: stepping back shows the same bytes.

        Parameters
        ----------
        k
            A step (0-based).

        Returns
        -------
        bytes
            A PNG.
        """
        key = self.view_key(k)
        png = self._cache.get(key)
        if png is None:
            png = self.render(k)
            self._cache[key] = png
            while len(self._cache) > self.cache_size:
                self._cache.popitem(last=False)
        else:
            self._cache.move_to_end(key)
        return png

    def refresh(self) -> None:
        """Show the current step: picture, header, narration, queue, pseudocode, timeline."""
        k = self.cursor
        self.image.value = self.png(k)
        self.header.value = html.escape(self.header_text(k), quote=False)
        self.narration.value = html.escape(self.narration_text(k), quote=False)
        self.queue.value = self.queue_html(k)
        self.code.value = self.pseudocode_html(k)
        self.timeline.value = self._timeline_html(k)

    def _timeline_html(self, k: int) -> str:
        n = max(1, self.n_steps - 1)
        spans = [f'<span title="{html.escape(label)} (step {s + 1})" style="left:{100 * s / n:.2f}%">'
                 f"{html.escape(sym)}</span>" for s, sym, label in self.markers]
        spans.append(f'<span class="namo-cursor" title="you are here" style="left:{100 * k / n:.2f}%">'
                     "│</span>")
        return "".join(spans)

    @property
    def narrations(self) -> list[str]:
        """The narration of every step: the alt text of an export."""
        return [self.narration_text(k) for k in range(self.n_steps)]

    def _repr_mimebundle_(self, **kwargs: Any) -> Any:
        """The live widget, plus the current step as PNG and text for pages without a kernel.

        With ``NAMO_EDU_STATIC_PLAYER=1`` in the kernel's environment (the documentation
        build sets it, see ``docs/conf.py``) the bundle also holds the offline player of
        every step (:meth:`player_html`) as ``text/html``, for a static page to show in place
        of the widget; JupyterLab and Voilà still show the live widget.
        """
        bundle = self.widget._repr_mimebundle_(**kwargs)
        data = bundle[0] if isinstance(bundle, tuple) else bundle
        if isinstance(data, dict):
            data = dict(data)
            data["image/png"] = base64.b64encode(self.png(self.cursor)).decode("ascii")
            data["text/plain"] = f"{self.header_text(self.cursor)}: {self.narration_text(self.cursor)}"
            if static_player_requested():
                data["text/html"] = self.player_html()
            return (data, bundle[1]) if isinstance(bundle, tuple) else data
        return bundle

    # ------------------------------------------------------------------ exports

    def _steps(self, steps: range | list[int] | None) -> list[int]:
        out = list(range(self.n_steps)) if steps is None else [int(s) for s in steps]
        bad = [s for s in out if not 0 <= s < self.n_steps]
        if bad:
            raise ValueError(f"steps: {bad[0]} is outside 0 … {self.n_steps - 1}")
        return out

    def save_pngs(self, folder: str | os.PathLike[str], steps: range | list[int] | None = None) -> list[Path]:
        """Write one PNG per step (header and narration drawn in) and ``steps.txt`` (alt texts).

        Parameters
        ----------
        folder
            Created if missing.
        steps
            Which steps (all by default).

        Returns
        -------
        list of Path
            The PNG files, ``step_0001.png`` … (1-based, as the header counts).
        """
        ks = self._steps(steps)
        out = Path(folder)
        out.mkdir(parents=True, exist_ok=True)
        paths = []
        lines = []
        for k in ks:
            p = out / f"step_{k + 1:04d}.png"
            with atomic_path(p) as tmp:
                tmp.write_bytes(self.render(k, caption=True))
            paths.append(p)
            lines.append(f"{p.name}\t{self.header_text(k)}\t{self.narration_text(k)}")
        with atomic_path(out / "steps.txt") as tmp:
            tmp.write_text("\n".join(lines) + "\n", encoding="utf-8")
        return paths

    def save_gif(self, path: str | os.PathLike[str], steps: range | list[int] | None = None,
                 seconds_per_step: float = 1.0) -> Path:
        """Write the steps as an animated GIF (Pillow, no ffmpeg).

        Parameters
        ----------
        path
            The ``.gif`` file (written atomically).
        steps
            Which steps (all by default).
        seconds_per_step
            Frame duration.

        Returns
        -------
        Path
        """
        from PIL import Image

        frames = [Image.open(io.BytesIO(self.render(k, caption=True))).convert("RGB")
                  for k in self._steps(steps)]
        size = frames[0].size
        frames = [f if f.size == size else f.resize(size) for f in frames]
        with atomic_path(path) as tmp:
            frames[0].save(tmp, format="GIF", save_all=True, append_images=frames[1:],
                           duration=int(1000 * seconds_per_step), loop=0)
        return Path(path)

    def player_html(self, steps: range | list[int] | None = None,
                    max_bytes: int | None = PLAYER_BUDGET) -> str:
        """The steps as an offline player to put in any HTML page (no kernel, no network).

        The same header, picture, legend, queue, narration and timeline markers as the
        widget, with ``|◀ first``, ``◀ Back``, ``Step ▶``, ``last ▶|``, Play, a speed, the
        slider and the keys (← →, Home, End, space); the markers are buttons that jump to
        their step. Pictures are stored losslessly and only where they change (see
        ``namo_edu/widgets/_player.py``); it starts at the step the explorer shows.

        Parameters
        ----------
        steps
            Which steps (all by default).
        max_bytes
            The budget of the fragment; over it, only the steps around the timeline markers
            are kept and a note under the player says which. None: no budget.

        Returns
        -------
        str
            A ``<div class="namo-player">`` with its data and script.
        """
        return player_fragment(self, self._steps(steps), max_bytes=max_bytes)

    def to_html(self, path: str | os.PathLike[str] | None = None,
                steps: range | list[int] | None = None, title: str = "namo_edu explorer",
                max_bytes: int | None = None) -> str:
        """A static, offline HTML page holding the player of :meth:`player_html`.

        Parameters
        ----------
        path
            If given, the page is also written there (atomically).
        steps
            Which steps (all by default).
        title
            The page title.
        max_bytes
            A budget for the player (see :meth:`player_html`); None (the default): every
            step asked for.

        Returns
        -------
        str
            The page.
        """
        page = player_page(self.player_html(steps, max_bytes=max_bytes), title)
        if path is not None:
            with atomic_path(path) as tmp:
                tmp.write_text(page, encoding="utf-8")
        return page

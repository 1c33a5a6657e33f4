"""The offline HTML player of an explorer: every step's picture and texts in one page fragment.

A page without a kernel (the documentation site, an exported ``player.html``, a page put on
a learning platform) cannot ask Python for the next picture, so the player carries them
all. To keep that light, the pictures are stored as a film, losslessly:

* a step whose picture is the previous step's reuses it (no new picture);
* a step whose picture differs stores only what changed: the rectangles around the changed
  pixels, with the unchanged pixels inside them transparent (a *patch*);
* a *key picture* (the whole picture) starts the film, and again every :data:`KEY_EVERY`
  pictures or when the patches would be larger than half the picture, so that jumping to
  any step draws at most ``KEY_EVERY`` pictures;
* pictures are lossless WebP (PNG where Pillow has no WebP encoder), base64 in the page.

The browser draws the key picture and the patches after it onto a ``<canvas>``, pixel for
pixel the PNG the widget shows (``tests/test_player.py`` decodes the film and compares).

When the film is still heavier than the budget (``max_bytes``), the player keeps only the
steps around the timeline markers, and says which, in a note under it.
"""

from __future__ import annotations

import base64
import hashlib
import html
import io
import json
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import pseudocode as pc

if TYPE_CHECKING:
    from ._base import Explorer

#: A key picture at least every this many pictures: a jump draws at most this many.
KEY_EVERY = 24
#: Changes fewer than this many empty columns apart are stored in one rectangle.
PATCH_GAP = 8
#: Patches larger than this share of the picture's area: store a key picture instead.
KEY_AREA = 0.5
#: The budget of one embedded player (bytes of HTML) on a documentation page.
PLAYER_BUDGET = 1_500_000


@dataclass(frozen=True)
class Film:
    """The pictures of the steps, as key pictures and patches.

    Attributes
    ----------
    width, height
        Picture size (px) of the first step.
    frames
        One entry per distinct picture: ``{"key": bool, "p": [[x, y, data_uri], ...]}``; a
        key picture has one patch at (0, 0).
    step_frame
        For each step, the index of its picture in ``frames``.
    """

    width: int
    height: int
    frames: list[dict[str, Any]]
    step_frame: list[int]

    def bytes(self) -> int:
        """The size of the pictures' data URIs (characters)."""
        return sum(len(p[2]) for f in self.frames for p in f["p"])


def _webp() -> bool:
    from PIL import features

    return bool(features.check("webp"))


def _data_uri(pixels: np.ndarray, webp: bool) -> str:
    """Lossless WebP (or PNG) of an RGB or RGBA array, as a data URI."""
    from PIL import Image

    img = Image.fromarray(np.ascontiguousarray(pixels))
    buf = io.BytesIO()
    if webp:
        # method 4: within a few % of the smallest (6) at a twentieth of the time
        img.save(buf, format="WEBP", lossless=True, quality=100, method=4, exact=True)
        mime = "image/webp"
    else:
        img.save(buf, format="PNG", optimize=True)
        mime = "image/png"
    return f"data:{mime};base64,{base64.b64encode(buf.getvalue()).decode('ascii')}"


def changed_boxes(changed: np.ndarray, gap: int = PATCH_GAP) -> list[tuple[int, int, int, int]]:
    """Rectangles (x0, y0, x1, y1), end-exclusive, that cover every True pixel of ``changed``.

    Columns holding a change are grouped into runs (empty gaps narrower than ``gap`` columns
    joined); each run gets the rows its changes span. A step usually changes the world view and the
    tree apart, so two small rectangles, not one that spans the picture.

    Parameters
    ----------
    changed
        A boolean array (rows, columns).
    gap
        Rectangles are at least this many empty columns apart.

    Returns
    -------
    list of tuple

    Examples
    --------
    >>> m = np.zeros((4, 30), bool); m[1, 2] = m[2, 4] = m[3, 25] = True
    >>> changed_boxes(m)
    [(2, 1, 5, 3), (25, 3, 26, 4)]
    """
    cols = np.flatnonzero(changed.any(axis=0))
    if cols.size == 0:
        return []
    breaks = np.flatnonzero(np.diff(cols) > gap)
    starts = np.concatenate(([cols[0]], cols[breaks + 1]))
    ends = np.concatenate((cols[breaks], [cols[-1]])) + 1
    boxes = []
    for x0, x1 in zip(starts, ends, strict=True):
        rows = np.flatnonzero(changed[:, x0:x1].any(axis=1))
        boxes.append((int(x0), int(rows[0]), int(x1), int(rows[-1]) + 1))
    return boxes


def encode_film(pngs: Sequence[bytes], webp: bool | None = None) -> Film:
    """The pictures of the steps as a film of key pictures and patches (lossless).

    Parameters
    ----------
    pngs
        One PNG per step, in step order.
    webp
        Lossless WebP (the default where Pillow can write it) or PNG.

    Returns
    -------
    Film
    """
    from PIL import Image

    if webp is None:
        webp = _webp()
    frames: list[dict[str, Any]] = []
    step_frame: list[int] = []
    prev: np.ndarray | None = None
    since_key = 0
    for png in pngs:
        pixels = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))
        if prev is not None and pixels.shape == prev.shape and np.array_equal(pixels, prev):
            step_frame.append(len(frames) - 1)  # the same picture again: stored once
            continue
        patches: list[list[Any]] | None = None
        if prev is not None and pixels.shape == prev.shape and since_key < KEY_EVERY - 1:
            changed = np.any(pixels != prev, axis=2)
            boxes = changed_boxes(changed)
            area = sum((x1 - x0) * (y1 - y0) for x0, y0, x1, y1 in boxes)
            if area <= KEY_AREA * changed.size:
                patches = []
                for x0, y0, x1, y1 in boxes:
                    alpha = np.where(changed[y0:y1, x0:x1], 255, 0).astype(np.uint8)
                    rgba = np.dstack([pixels[y0:y1, x0:x1], alpha])
                    rgba[alpha == 0] = 0  # unchanged: transparent (and compresses to nothing)
                    patches.append([x0, y0, _data_uri(rgba, webp)])
        if patches is None:
            frames.append({"key": True, "p": [[0, 0, _data_uri(pixels, webp)]]})
            since_key = 0
        else:
            frames.append({"key": False, "p": patches})
            since_key += 1
        step_frame.append(len(frames) - 1)
        prev = pixels
    if not step_frame:
        raise ValueError("pngs: no picture to encode")
    first = Image.open(io.BytesIO(pngs[0]))
    return Film(first.width, first.height, frames, step_frame)


def around_markers(n_steps: int, marker_steps: Sequence[int], radius: int) -> list[int]:
    """The steps within ``radius`` of a timeline marker, and the first and last step.

    Parameters
    ----------
    n_steps
        How many steps there are.
    marker_steps
        The steps that carry a marker.
    radius
        How many steps on each side of a marker.

    Returns
    -------
    list of int
        Sorted steps.

    Examples
    --------
    >>> around_markers(100, [10, 12, 50], 2)
    [0, 8, 9, 10, 11, 12, 13, 14, 48, 49, 50, 51, 52, 99]
    """
    keep = {0, n_steps - 1}
    for m in marker_steps:
        keep.update(range(max(0, m - radius), min(n_steps, m + radius + 1)))
    return sorted(keep)


def _ranges(steps: Sequence[int]) -> str:
    """``"1–5, 50–70, 198"`` (1-based, as the header counts)."""
    parts: list[str] = []
    start = prev = steps[0]
    for s in [*steps[1:], None]:
        if s is not None and s == prev + 1:
            prev = s
            continue
        parts.append(f"{start + 1}" if start == prev else f"{start + 1}–{prev + 1}")
        if s is not None:
            start = prev = s
    return ", ".join(parts)


def player_data(explorer: Explorer, steps: Sequence[int], note: str = "") -> dict[str, Any]:
    """What the player shows at each of ``steps``: the film, the texts, the markers.

    Parameters
    ----------
    explorer
        The explorer to replay.
    steps
        Which of its steps (0-based, in order).
    note
        Which steps the player holds, if not all (shown under it, before the explorer's
        :meth:`~namo_edu.widgets.Explorer.player_note`).

    Returns
    -------
    dict
        The player's JSON data: per step its picture (``f``), texts and pseudocode
        ``lines`` (one per listing, see :meth:`~namo_edu.widgets.Explorer.pseudocode_lines`);
        ``code``, the listings' HTML with nothing highlighted (the script highlights).
    """
    film = encode_film([explorer.png(k) for k in steps])
    index = {k: i for i, k in enumerate(steps)}
    listings = explorer.pseudocode()
    texts = []
    for i, k in enumerate(steps):
        texts.append({"f": film.step_frame[i], "header": explorer.header_text(k),
                      "text": explorer.narration_text(k), "queue": explorer.queue_html(k),
                      "lines": list(explorer.pseudocode_lines(k)) if listings else []})
    markers = [[index[s], sym, f"{label} (step {s + 1})"] for s, sym, label in explorer.markers if s in index]
    start = index.get(explorer.cursor, 0)
    return {"w": film.width, "h": film.height, "frames": film.frames, "steps": texts, "markers": markers,
            "start": start, "legend": explorer.legend_html(),
            "code": pc.listing_html(listings) if listings else "", "note": note,
            "live": explorer.player_note(), "speeds": list(_speeds().items())}


def _speeds() -> dict[str, int]:
    from ._base import SPEEDS

    return SPEEDS


def _json(data: dict[str, Any]) -> str:
    """JSON safe inside a ``<script>`` element."""
    return (json.dumps(data, ensure_ascii=False, separators=(",", ":"))
            .replace("</", "<\\/").replace("<!--", "<\\!--"))


def player_fragment(explorer: Explorer, steps: Sequence[int] | None = None,
                    max_bytes: int | None = PLAYER_BUDGET) -> str:
    """The player as an HTML fragment (a ``div`` with its data and script), for any page.

    Parameters
    ----------
    explorer
        The explorer to replay.
    steps
        Which steps (all by default).
    max_bytes
        The budget of the fragment. Over it, only the steps around the timeline markers are
        kept, as many as fit, and a note under the player says which. None: no budget.

    Returns
    -------
    str
    """
    ks = list(range(explorer.n_steps)) if steps is None else list(steps)
    data = player_data(explorer, ks)
    page = _fragment(data)
    if max_bytes is None or len(page.encode("utf-8")) <= max_bytes:
        return page
    marks = sorted({s for s, _, _ in explorer.markers if s in set(ks)})
    per_step = len(page.encode("utf-8")) / len(ks)
    # The largest radius whose steps, at this film's cost per step, fit; then check.
    radius = max(0, min(len(ks), 64))
    while radius > 0 and len(_subset(ks, marks, radius)) * per_step > 0.9 * max_bytes:
        radius //= 2
    while True:
        chosen = _subset(ks, marks, radius)
        note = (f"This page holds {len(chosen)} of the {explorer.n_steps} steps, those around the "
                f"timeline markers: {_ranges(chosen)}. The notebook steps through all of them.")
        page = _fragment(player_data(explorer, chosen, note))
        if radius == 0 or len(page.encode("utf-8")) <= max_bytes:
            return page
        radius //= 2


def _subset(ks: list[int], marks: list[int], radius: int) -> list[int]:
    pos = {k: i for i, k in enumerate(ks)}
    chosen = around_markers(len(ks), [pos[m] for m in marks], radius)
    return [ks[i] for i in chosen]


def _fragment(data: dict[str, Any]) -> str:
    digest = hashlib.sha1(_json(data).encode("utf-8")).hexdigest()[:10]
    return (_FRAGMENT.replace("__ID__", digest).replace("__W__", str(int(data["w"])))
            .replace("__LEGEND__", data["legend"])
            .replace("__LEGEND_HIDDEN__", "" if data["legend"] else " hidden")
            .replace("__NOTE_HIDDEN__", "" if data["note"] or data["live"] else " hidden")
            .replace("__NOTE__", html.escape(" ".join(t for t in (data["note"], data["live"]) if t),
                                             quote=False))
            .replace("__CSS__", PLAYER_CSS)
            .replace("__SCRIPT__", PLAYER_JS)
            .replace("__DATA__", _json(data)))


def player_page(fragment: str, title: str) -> str:
    """A standalone page around a player fragment (``namo-edu export … -o player.html``).

    Parameters
    ----------
    fragment
        From :func:`player_fragment`.
    title
        The page title.

    Returns
    -------
    str
    """
    t = html.escape(title)
    body = fragment.replace('data-autofocus="0"', 'data-autofocus="1"', 1)  # the page's one player
    return (f'<!doctype html>\n<html lang="en"><head><meta charset="utf-8"><title>{t}</title>\n'
            '<meta name="viewport" content="width=device-width, initial-scale=1">\n'
            "<style>body{font-family:sans-serif;max-width:1000px;margin:1em auto;padding:0 1em}</style>"
            f"</head>\n<body><h1>{t}</h1>\n{body}\n</body></html>\n")


#: Scoped to the player: a documentation theme's own styles (and its dark mode) stay in charge
#: of the text colours.
PLAYER_CSS = """
.namo-player { margin: 0.5em 0 1em; outline: none; }
.namo-player:focus-visible { outline: 2px solid #0072B2; outline-offset: 4px; }
.namo-player .namo-header { font-weight: 600; font-size: 14px; margin-bottom: 4px; }
.namo-player canvas.namo-view { display: block; max-width: 100%; height: auto; background: #fff;
  border: 1px solid #ccc; }
.namo-player .namo-legend, .namo-player .namo-queue { font-size: 12px; margin: 4px 0; }
.namo-player .namo-chip { display: inline-block; border: 1px solid currentColor; border-radius: 4px;
  padding: 0 4px; margin: 1px 2px; font-family: monospace; font-size: 12px; }
.namo-player .namo-chip.namo-front { border-width: 2px; }
.namo-player .namo-narration { font-size: 14px; line-height: 1.4; min-height: 2.8em; margin: 4px 0; }
.namo-player .namo-body { display: flex; flex-wrap: wrap; align-items: flex-start; gap: 4px 16px; }
.namo-player .namo-main { flex: 0 1 auto; max-width: 100%; }
.namo-player .namo-code { flex: 1 1 360px; min-width: 300px; max-width: 560px; }
.namo-player .namo-timeline { position: relative; height: 22px; border-bottom: 1px solid #999;
  margin: 4px 10px; }
.namo-player .namo-timeline button { position: absolute; top: 0; transform: translateX(-50%);
  border: 0; background: none; padding: 0; font-size: 13px; line-height: 20px; cursor: pointer;
  color: inherit; }
.namo-player .namo-timeline .namo-cursor { position: absolute; top: -2px; transform: translateX(-50%);
  font-weight: 700; pointer-events: none; }
.namo-player input.namo-slider { width: 100%; margin: 4px 0; }
.namo-player .namo-controls button, .namo-player .namo-controls select { font-size: 14px;
  margin: 2px 4px 2px 0; }
.namo-player .namo-note, .namo-player .namo-keys { font-size: 12px; margin: 2px 0; }
"""

#: The pseudocode's styles (:data:`namo_edu.pseudocode.CSS`), scoped to the player.
PLAYER_CSS += pc.CSS.replace(".namo-code", ".namo-player .namo-code")

#: The player's behaviour. One function per player element: a page may hold several.
PLAYER_JS = r"""
(function () {
  const root = document.currentScript.closest(".namo-player");
  const D = JSON.parse(root.querySelector("script.namo-player-data").textContent);
  const $ = (cls) => root.querySelector("." + cls);
  const canvas = $("namo-view"), ctx = canvas.getContext("2d");
  canvas.width = D.w; canvas.height = D.h;
  const slider = $("namo-slider"), playBtn = root.querySelector("[data-act=play]");
  const speed = $("namo-speed"), code = $("namo-code");
  const n = D.steps.length;
  slider.max = n - 1;
  for (const [label, ms] of D.speeds) {
    const o = document.createElement("option"); o.value = ms; o.textContent = label;
    if (label === "1×") o.selected = true;
    speed.appendChild(o);
  }
  // The film: frame i is a key picture or patches over frame i-1 (see namo_edu/widgets/_player.py).
  const keyOf = [];
  D.frames.forEach((f, i) => keyOf.push(f.key ? i : keyOf[i - 1]));
  const pictures = D.frames.map((f) => f.p.map(([x, y, src]) => {
    const img = new Image(); img.src = src; return [x, y, img]; }));
  const ready = Promise.all(pictures.flat().map(([, , img]) => img.decode()));
  let drawn = -1, loaded = false;
  function draw(f) {
    if (f === drawn) return;
    const from = (drawn >= keyOf[f] && drawn < f) ? drawn + 1 : keyOf[f];
    for (let i = from; i <= f; i++) for (const [x, y, img] of pictures[i]) ctx.drawImage(img, x, y);
    drawn = f;
    canvas.dataset.frame = f;
  }
  // The pseudocode (D.code, HTML of namo_edu.pseudocode.listing_html): per step one line per
  // listing (s.lines); the innermost one is executed (▶, class namo-current), the ones before
  // it are the calls it runs in (▷, namo-caller) -- as listing_html marks them.
  const listings = [];
  if (D.code) {
    code.outerHTML = D.code;
    listings.push(...root.querySelectorAll(".namo-code .namo-listing"));
  }
  function highlight(lines) {
    let inner = -1;
    lines.forEach((l, j) => { if (l !== null) inner = j; });
    listings.forEach((listing, j) => listing.querySelectorAll("li").forEach((li) => {
      const on = lines[j] === +li.dataset.line, now = on && j === inner;
      li.classList.toggle("namo-current", now);
      li.classList.toggle("namo-caller", on && !now);
      if (now) li.setAttribute("aria-current", "step"); else li.removeAttribute("aria-current");
      li.querySelector(".namo-mark").textContent = now ? "\u25B6" : on ? "\u25B7" : " ";
    }));
  }
  const timeline = $("namo-timeline"), pos = (i) => (100 * i / Math.max(1, n - 1)).toFixed(2) + "%";
  for (const [i, sym, label] of D.markers) {
    const b = document.createElement("button"); b.type = "button"; b.textContent = sym;
    b.title = label; b.setAttribute("aria-label", "go to: " + label); b.style.left = pos(i);
    b.onclick = () => show(i); timeline.appendChild(b);
  }
  const cursor = document.createElement("span"); cursor.className = "namo-cursor";
  cursor.textContent = "│"; cursor.title = "you are here"; timeline.appendChild(cursor);
  let k = 0, timer = null;
  function show(i) {
    k = Math.max(0, Math.min(n - 1, i));
    const s = D.steps[k];
    $("namo-header").textContent = s.header;
    $("namo-narration").textContent = s.text;
    $("namo-queue").innerHTML = s.queue;
    canvas.setAttribute("aria-label", s.text);
    slider.value = k; cursor.style.left = pos(k); root.dataset.step = k;
    highlight(s.lines);
    if (loaded) draw(s.f);
  }
  function play() {
    if (timer) { clearInterval(timer); timer = null; playBtn.textContent = "Play"; return; }
    if (k >= n - 1) show(0);
    playBtn.textContent = "Pause";
    timer = setInterval(() => { if (k >= n - 1) play(); else show(k + 1); }, +speed.value);
  }
  const act = { first: () => show(0), back: () => show(k - 1), step: () => show(k + 1),
                last: () => show(n - 1), play: play };
  root.querySelectorAll("[data-act]").forEach((b) => { b.onclick = act[b.dataset.act]; });
  speed.onchange = () => { if (timer) { play(); play(); } };
  slider.oninput = () => show(+slider.value);
  canvas.onclick = () => root.focus();
  root.addEventListener("keydown", (e) => {
    const t = e.target.tagName;
    if (t === "INPUT" || t === "SELECT" || (t === "BUTTON" && e.key === " ")) return;
    const keys = { ArrowRight: act.step, ArrowLeft: act.back, Home: act.first, End: act.last, " ": play };
    if (keys[e.key]) { e.preventDefault(); keys[e.key](); }
  });
  show(D.start);
  ready.then(() => { loaded = true; draw(D.steps[k].f); root.dataset.ready = "1"; },
             () => { $("namo-note").hidden = false;
                     $("namo-note").textContent = "This browser could not decode the pictures."; });
  if (root.dataset.autofocus === "1") root.focus();
})();
"""

_FRAGMENT = """<div class="namo-player" id="namo-player-__ID__" tabindex="0" data-autofocus="0" \
aria-label="step-through player: arrow keys step, Home and End jump, space plays">
<style>__CSS__</style>
<div class="namo-header" aria-live="polite"></div>
<div class="namo-body"><div class="namo-main" style="max-width:min(100%,__W__px)">
<canvas class="namo-view" role="img" aria-label=""></canvas>
<div class="namo-legend"__LEGEND_HIDDEN__>__LEGEND__</div>
<div class="namo-queue"></div>
<p class="namo-narration" aria-live="polite"></p>
</div><div class="namo-code" hidden></div></div>
<div class="namo-timeline"></div>
<input class="namo-slider" type="range" min="0" value="0" aria-label="step">
<div class="namo-controls"><button type="button" data-act="first" title="first step">|&#x25C0; first</button>\
<button type="button" data-act="back" title="one step back">&#x25C0; Back</button>\
<button type="button" data-act="step" title="one step forward">Step &#x25B6;</button>\
<button type="button" data-act="last" title="last step">last &#x25B6;|</button>\
<button type="button" data-act="play">Play</button>\
<label> speed <select class="namo-speed"></select></label></div>
<p class="namo-note"__NOTE_HIDDEN__>__NOTE__</p>
<p class="namo-keys">Keys (click the picture first): &larr; / &rarr; step, Home / End, space plays. \
Made by namo_edu.</p>
<script type="application/json" class="namo-player-data">__DATA__</script>
<script>__SCRIPT__</script>
</div>"""

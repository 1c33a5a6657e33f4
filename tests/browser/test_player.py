"""An exported offline player (``Explorer.to_html``) in a real browser, with no network.

The page is written from the Fig. 4 trace, served by ``python -m http.server`` on 127.0.0.1
and opened in chromium; requests to any other host are refused and recorded. The test
presses every control (first, back, step, last, play, a timeline marker, the slider, the
keys) and reads what the player shows; at several steps it reads the canvas back and
compares it, pixel for pixel, with the PNG the widget shows at that step.
"""

from __future__ import annotations

import base64
import io
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("playwright.sync_api", reason="needs the browser extra: pip install -e '.[browser]'")
from playwright.sync_api import Page, Route, expect  # noqa: E402

pytestmark = pytest.mark.browser

from explorer_traces import fig4_trace  # noqa: E402 (tests/, on the path for tests/conftest.py)

from namo_edu.widgets import SearchTreeExplorer  # noqa: E402

STEPS = list(range(150, 198))  # the Level 2 expansion and the plan: 48 steps, a few seconds to draw


def _canvas(page: Page) -> np.ndarray:
    from PIL import Image

    uri = page.eval_on_selector(".namo-player canvas", "c => c.toDataURL('image/png')")
    return np.asarray(Image.open(io.BytesIO(base64.b64decode(uri.split(",", 1)[1]))).convert("RGB"))


def _rgb(png: bytes) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))


def test_exported_player_steps_offline_and_draws_the_widgets_pictures(
        page: Page, tmp_path: Path, serve_folder: Callable[[Path], str]) -> None:
    ex = SearchTreeExplorer(fig4_trace())
    folder = tmp_path / "site"
    folder.mkdir()
    ex.to_html(folder / "player.html", steps=STEPS, title="Fig. 4, Level 2")
    base = serve_folder(folder)
    outside: list[str] = []

    def local_only(route: Route) -> None:
        if route.request.url.startswith(base + "/"):
            route.continue_()
        else:
            outside.append(route.request.url)
            route.abort()

    page.route("**/*", local_only)
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(f"{base}/player.html", wait_until="load")
    player = page.locator(".namo-player")
    expect(player).to_have_attribute("data-ready", "1", timeout=20_000)
    header, narration = player.locator(".namo-header"), player.locator(".namo-narration")

    def at(k: int) -> None:
        """The player shows explorer step ``k``: texts, picture, the pseudocode line highlighted."""
        expect(header).to_have_text(ex.header_text(k))
        expect(narration).to_have_text(ex.narration_text(k))
        assert np.array_equal(_canvas(page), _rgb(ex.png(k))), f"picture of step {k + 1}"
        key, line = ex.pseudocode_line(k) or ("", 0)
        current = player.locator(f".namo-listing[data-listing='{key}'] li.namo-current")
        expect(current).to_have_attribute("data-line", str(line))
        expect(current.locator(".namo-mark")).to_have_text("▶")
        expect(player.locator("li.namo-current")).to_have_count(1)
        lines = ex.pseudocode_lines(k)
        callers = [str(n) for n, x in zip(lines, ex.pseudocode(), strict=True)
                   if n is not None and x.key != key]
        assert player.locator("li.namo-caller").evaluate_all("els => els.map(e => e.dataset.line)") == callers

    at(150)
    player.locator("[data-act=step]").click()
    at(151)
    player.locator("[data-act=back]").click()
    at(150)
    player.locator("[data-act=last]").click()
    at(197)
    player.locator("[data-act=first]").click()
    at(150)
    # a timeline marker jumps to its step
    player.locator(".namo-timeline button[title^='Level 2 reached']").click()
    at(161)
    # the keys (the page's one player has the focus)
    page.keyboard.press("ArrowRight")
    at(162)
    page.keyboard.press("End")
    expect(header).to_have_text(ex.header_text(197))
    page.keyboard.press("Home")
    expect(header).to_have_text(ex.header_text(150))
    # the slider
    player.locator("input.namo-slider").fill(str(STEPS.index(180)))
    at(180)
    # Play at 8×, then pause: it moved on and stays put
    player.locator("select.namo-speed").select_option(label="8×")
    play = player.locator("[data-act=play]")
    play.click()
    expect(header).not_to_have_text(ex.header_text(180), timeout=5_000)
    play.click()
    expect(play).to_have_text("Play")
    shown = header.inner_text()
    page.wait_for_timeout(500)
    assert header.inner_text() == shown
    assert int(player.get_attribute("data-step") or -1) > STEPS.index(180)
    assert not errors, errors
    assert not outside, f"the player asked another host for {outside}"

"""The built documentation site in a real browser, as an offline reader sees it.

The site is built once per test session (``tests/docs_build.py``, shared with
``tests/test_docs.py``), served by ``python -m http.server`` on 127.0.0.1 (``serve_folder``), and
opened in chromium (pytest-playwright's ``page``, launched by ``conftest.py``). Requests to
any other host are refused (and recorded), so the pages are checked as a reader with no
network sees them:

* the Level 2 tutorial shows its figures, and its explorer, an offline player, draws and
  steps with no kernel: to the first Level 2 step, where header and narration change;
* every tutorial page typesets its math with the MathJax the site serves (no raw ``\\(`` or
  ``$`` TeX left in the visible text) and asks no other host for anything, except the widget
  manager of a page that shows a live widget (notebook 08's progress bar).

Screenshots go to ``test-artifacts/`` (``NAMO_EDU_SHOT_DIR`` overrides).
"""

from __future__ import annotations

import os
import re
import types
from collections.abc import Callable
from pathlib import Path

import pytest

pytest.importorskip("playwright.sync_api", reason="needs the browser extra: pip install -e '.[browser]'")
from file_modules import load  # noqa: E402
from playwright.sync_api import Page, Request, Route, expect  # noqa: E402

pytestmark = pytest.mark.browser

REPO = Path(__file__).resolve().parents[2]
NOTEBOOK = REPO / "notebooks" / "04_level2_search.ipynb"
SHOTS = Path(os.environ.get("NAMO_EDU_SHOT_DIR") or REPO / "test-artifacts")
PAGE = "tutorials/04_level2_search.html"
#: What a page showing a live widget view still loads from a CDN (myst-nb's widget manager).
WIDGET_MANAGER = ("https://cdnjs.cloudflare.com/ajax/libs/require.js/",
                  "https://cdn.jsdelivr.net/npm/@jupyter-widgets/html-manager@")
STEP_RE = re.compile(r"step (\d+)/(\d+)$")


def _docs_build() -> types.ModuleType:
    """``tests/docs_build.py``, the session's site builder (this folder is not a package)."""
    return load("docs_build", REPO / "tests" / "docs_build.py")


def _offline(page: Page, base: str) -> list[str]:
    """Refuse every request to another host than ``base``; the list fills with their URLs."""
    outside: list[str] = []

    def local_only(route: Route) -> None:
        if route.request.url.startswith(base + "/"):
            route.continue_()
        else:
            outside.append(route.request.url)
            route.abort()

    page.route("**/*", local_only)
    return outside


@pytest.fixture
def site_url(tmp_path_factory: pytest.TempPathFactory, serve_folder: Callable[[Path], str]) -> str:
    """The built site, served on 127.0.0.1."""
    if not NOTEBOOK.exists():
        pytest.skip("notebooks/04_level2_search.ipynb does not exist yet: no tutorial page to open")
    site = _docs_build().session_site(tmp_path_factory)
    # Warnings fail tests/test_docs.py; here only the pages matter.
    assert (site.html / PAGE).is_file(), site.output[-6000:]
    return serve_folder(site.html)


def test_level2_tutorial_page_shows_its_figures(page: Page, site_url: str) -> None:
    """Every picture of the page loads, and the explorer's player draws its first step."""
    _offline(page, site_url)
    page.goto(f"{site_url}/{PAGE}", wait_until="load")
    main = "article[role=main] img"
    page.wait_for_function(
        "sel => Array.from(document.querySelectorAll(sel)).every(img => img.complete)", arg=main)
    images = page.eval_on_selector_all(main, "imgs => imgs.map(img => [img.src, img.naturalWidth])")
    broken = [src for src, width in images if width <= 0]
    assert not broken, f"images that did not load: {broken}"
    player = page.locator("article[role=main] .namo-player")
    assert player.count() >= 1, f"{PAGE} shows no explorer player"
    expect(player.first).to_have_attribute("data-ready", "1", timeout=30_000)
    inked = player.first.locator("canvas").evaluate(
        "c => { const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;"
        " let n = 0; for (let i = 0; i < d.length; i += 4) if (d[i] < 128) n++; return n; }")
    assert inked > 1000, f"the player's picture is blank ({inked} dark pixels)"
    SHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SHOTS / "docs_level2.png"), full_page=True)


def test_level2_explorer_steps_to_level2_without_a_kernel(page: Page, site_url: str) -> None:
    outside = _offline(page, site_url)
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(f"{site_url}/{PAGE}", wait_until="load")
    player = page.locator("article[role=main] .namo-player").first
    expect(player).to_have_attribute("data-ready", "1", timeout=30_000)
    header, narration = player.locator(".namo-header"), player.locator(".namo-narration")
    expect(header).to_have_text(STEP_RE)
    h0, n0 = header.inner_text(), narration.inner_text()
    m = STEP_RE.search(h0)
    assert m is not None and m.group(1) == "1", h0
    n_steps = int(m.group(2))
    assert n_steps > 100, f"{h0!r}: the player holds only {n_steps} steps"
    assert "Level 2" not in h0 and "Level 2" not in n0

    player.locator("[data-act=step]").click()  # one step: header and narration change
    expect(header).to_have_text(re.compile(rf"step 2/{n_steps}$"))
    expect(narration).not_to_have_text(n0)
    picture = player.locator("canvas.namo-view")
    before = picture.screenshot()

    # the timeline marker "Level 2 reached" jumps to the first step of the Level 2 expansion
    marker = player.locator(".namo-timeline button[title^='Level 2 reached']")
    expect(marker).to_have_count(1)
    marker.click()
    expect(header).to_contain_text("Level 2")
    expect(narration).to_have_text(re.compile(r"^Level 2: "))
    level2 = int(STEP_RE.search(header.inner_text()).group(1))  # type: ignore[union-attr]
    assert picture.screenshot() != before, "the picture did not change"
    # and the keys step on from there
    player.locator("canvas.namo-view").click()
    page.keyboard.press("ArrowRight")
    expect(header).to_have_text(re.compile(rf"step {level2 + 1}/{n_steps}$"))
    page.keyboard.press("ArrowLeft")
    expect(header).to_have_text(re.compile(rf"Level 2 · step {level2}/{n_steps}$"))
    expect(narration).to_have_text(re.compile(r"^Level 2: "))

    SHOTS.mkdir(parents=True, exist_ok=True)
    player.scroll_into_view_if_needed()
    player.screenshot(path=str(SHOTS / "docs_level2_player.png"))
    assert not errors, errors
    assert not outside, f"{PAGE} asked another host for {outside}"


def test_tutorial_pages_render_their_math_offline(page: Page, site_url: str,
                                                  tmp_path_factory: pytest.TempPathFactory) -> None:
    html = _docs_build().session_site(tmp_path_factory).html
    pages = sorted(p.relative_to(html).as_posix() for p in (html / "tutorials").glob("*.html"))
    assert len(pages) >= 9, pages
    typeset = 0
    for name in pages:
        outside = _offline(page, site_url)
        requests: list[str] = []

        def record(request: Request, into: list[str] = requests) -> None:
            into.append(request.url)

        page.on("request", record)
        page.goto(f"{site_url}/{name}", wait_until="load")
        # MathJax (deferred: it has run by "load") typesets, then resolves its startup promise
        page.evaluate("async () => { if (window.MathJax && MathJax.startup) await MathJax.startup.promise; }")
        text = page.inner_text("article[role=main]")
        assert "\\(" not in text and "\\[" not in text, f"{name}: raw TeX in the page: {text[:300]!r}"
        assert "$" not in text, f"{name}: a $ in the visible text: {text[text.index('$') - 80:][:160]!r}"
        formulas = page.locator("article[role=main] mjx-container").count()
        if page.locator("article[role=main] .math").count():
            assert formulas > 0, f"{name}: its math was not typeset"
            assert any(r.startswith(f"{site_url}/_static/mathjax/tex-chtml.js") for r in requests), name
            typeset += formulas
            if name.startswith("tutorials/01"):
                SHOTS.mkdir(parents=True, exist_ok=True)
                page.locator("article[role=main] .math").first.scroll_into_view_if_needed()
                page.screenshot(path=str(SHOTS / "docs_math_01.png"))
        shows_widget = page.locator("script[type='application/vnd.jupyter.widget-view+json']").count() > 0
        stray = [u for u in outside if not (shows_widget and u.startswith(WIDGET_MANAGER))]
        assert not stray, f"{name} asked another host for {stray}"
        page.unroute("**/*")
        page.remove_listener("request", record)
    assert typeset > 10, f"only {typeset} formulas typeset across the tutorials"

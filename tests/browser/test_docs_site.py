"""The built documentation site in a real browser: the Level 2 tutorial page shows its figures.

The site is built once per test session (``tests/docs_build.py``, shared with
``tests/test_docs.py``), served by ``python -m http.server`` on 127.0.0.1 (``serve_folder``), and
opened in chromium (pytest-playwright's ``page``, launched by ``conftest.py``). Requests to
any other host are refused, so the page is checked as an offline reader sees it. The
screenshot goes to ``test-artifacts/docs_level2.png`` (``NAMO_EDU_SHOT_DIR`` overrides).
"""

from __future__ import annotations

import importlib.util
import os
import sys
import types
from collections.abc import Callable
from pathlib import Path

import pytest

pytest.importorskip("playwright.sync_api", reason="needs the browser extra: pip install -e '.[browser]'")
from playwright.sync_api import Page, Route  # noqa: E402

pytestmark = pytest.mark.browser

REPO = Path(__file__).resolve().parents[2]
NOTEBOOK = REPO / "notebooks" / "04_level2_search.ipynb"
SHOTS = Path(os.environ.get("NAMO_EDU_SHOT_DIR") or REPO / "test-artifacts")
PAGE = "tutorials/04_level2_search.html"


def _docs_build() -> types.ModuleType:
    """``tests/docs_build.py``, the session's site builder (this folder is not a package)."""
    if "docs_build" in sys.modules:
        return sys.modules["docs_build"]
    spec = importlib.util.spec_from_file_location("docs_build", REPO / "tests" / "docs_build.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["docs_build"] = module
    spec.loader.exec_module(module)
    return module


def test_level2_tutorial_page_shows_its_images(page: Page, tmp_path_factory: pytest.TempPathFactory,
                                               serve_folder: Callable[[Path], str]) -> None:
    if not NOTEBOOK.exists():
        pytest.skip("notebooks/04_level2_search.ipynb does not exist yet: no tutorial page to open")
    site = _docs_build().session_site(tmp_path_factory)
    # Warnings fail tests/test_docs.py; here only the page matters.
    assert (site.html / PAGE).is_file(), site.output[-6000:]
    base = serve_folder(site.html)

    def local_only(route: Route) -> None:
        if route.request.url.startswith(base + "/"):
            route.continue_()
        else:
            route.abort()

    page.route("**/*", local_only)
    page.goto(f"{base}/{PAGE}", wait_until="load")
    main = "article[role=main] img"
    page.wait_for_function(
        "sel => Array.from(document.querySelectorAll(sel)).every(img => img.complete)", arg=main)
    images = page.eval_on_selector_all(main, "imgs => imgs.map(img => [img.src, img.naturalWidth])")
    assert images, f"{PAGE} shows no image in its main content"
    broken = [src for src, width in images if width <= 0]
    assert not broken, f"images that did not load: {broken}"
    SHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SHOTS / "docs_level2.png"), full_page=True)

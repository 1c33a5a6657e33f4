"""Notebook 04 (Level 2 search) in a real browser: the trace explorer renders and steps.

The explorer's widget contract (namo_edu.widgets): a VBox holding the buttons "|◀ first", "◀ Back",
"Step ▶", "last ▶|", a Play, an IntSlider, an HTML header with class ``namo-header`` ("IDBFS depth 1 ·
step 1/198"), an HTML narration with class ``namo-narration`` (one sentence per step) and an
Image with class ``namo-view``. Screenshots go to ``test-artifacts/`` at the repository root
(``NAMO_EDU_SHOT_DIR`` overrides); they are not kept in git.

One press changes several widgets, each through its own comm message, so the header can
change before the narration does: after every press the test waits for the header to change
and then for header and narration to stay put (see ``_settle``).

Every control's label must be shown whole (no "|◀ …"): each button, description and
dropdown of the explorer is measured in the page (its text no wider than its box, its box
inside the explorer's). The pseudocode panel (class ``namo-code``) must highlight the line
the step executes: the same line as the explorer of the committed Fig. 4 trace, which is
what notebook 04 plans (``tests/test_trace_offline.py``).
"""

from __future__ import annotations

import os
import re
import time
from pathlib import Path

import pytest

pytest.importorskip("playwright.sync_api", reason="needs the browser extra: pip install -e '.[browser]'")
from playwright.sync_api import Locator, Page, expect  # noqa: E402
from playwright.sync_api import TimeoutError as PlaywrightTimeout  # noqa: E402

pytestmark = pytest.mark.browser

from explorer_traces import fig4_trace  # noqa: E402 (tests/, on the path for tests/conftest.py)

from namo_edu.widgets import SearchTreeExplorer  # noqa: E402

SHOTS = Path(os.environ.get("NAMO_EDU_SHOT_DIR") or Path(__file__).resolve().parents[2] / "test-artifacts")
FIRST_WIDGET_TIMEOUT = 90_000  # ms: the notebook plans on a small scene before the explorer shows
STEP_TIMEOUT = 20_000  # ms: one button press -> kernel round trip -> widgets redrawn
QUIET = 0.6  # s without any change in header and narration = the redraw has landed
STEP_RE = re.compile(r"step\s+(\d+)\s*/\s*(\d+)")


def _explorer(page: Page) -> tuple[Locator, Locator, Locator]:
    """The first step-through explorer on the page, its header and its narration, once they show.

    Its header is the first ``.namo-header`` saying "step k/N" (an IDBFS-rounds explorer above
    it says "round k/N" and is passed over).
    """
    header = page.locator(".namo-header").filter(has_text=STEP_RE).first
    expect(header).to_be_visible(timeout=FIRST_WIDGET_TIMEOUT)
    expect(header).to_contain_text(STEP_RE, timeout=STEP_TIMEOUT)
    # nearest enclosing VBox that also holds the Step button: scopes every other lookup, so a
    # notebook with several explorers still works on the first one
    box = header.locator(
        "xpath=ancestor::div[contains(concat(' ', normalize-space(@class), ' '), ' widget-vbox ')]"
        "[.//button[normalize-space()='Step ▶']][1]"
    )
    expect(box).to_have_count(1)
    narration = box.locator(".namo-narration").first
    expect(narration).to_be_visible()
    return box, header, narration


def _button(box: Locator, label: str) -> Locator:
    return box.locator("button.jupyter-button", has_text=re.compile(rf"^\s*{re.escape(label)}\s*$"))


def _step_of(header_text: str) -> tuple[int, int]:
    m = STEP_RE.search(header_text)
    assert m, f"header {header_text!r} does not say 'step k/N'"
    return int(m.group(1)), int(m.group(2))


def _settle(header: Locator, narration: Locator) -> tuple[str, str]:
    """(header, narration) once neither has changed for ``QUIET`` seconds (or STEP_TIMEOUT)."""
    deadline = time.monotonic() + STEP_TIMEOUT / 1000
    last = (header.inner_text(), narration.inner_text().strip())
    quiet_since = time.monotonic()
    while time.monotonic() < deadline:
        time.sleep(0.1)
        now = (header.inner_text(), narration.inner_text().strip())
        if now != last:
            last, quiet_since = now, time.monotonic()
        elif time.monotonic() - quiet_since >= QUIET:
            break
    return last


def _press(button: Locator, header: Locator, narration: Locator) -> tuple[str, str]:
    """Click, wait until the header changes and the redraw settles; return (header, narration)."""
    before = header.inner_text()
    button.click()
    expect(header).not_to_have_text(before, timeout=STEP_TIMEOUT)
    return _settle(header, narration)


#: Every control of the explorer whose text could be cut: buttons, descriptions, dropdowns.
_CUT_LABELS = """box => {
  const cut = [];
  const outer = box.getBoundingClientRect();
  for (const el of box.querySelectorAll("button, .widget-label, select, .widget-readout")) {
    const r = el.getBoundingClientRect();
    if (r.width === 0 || r.height === 0) continue;  // not shown (a closed accordion)
    const text = (el.innerText || el.value || "").trim();
    if (!text) continue;  // an icon-only button (Play's ▶ ■ ↻)
    if (el.scrollWidth > el.clientWidth + 1 || r.left < outer.left - 1 || r.right > outer.right + 1)
      cut.push(`${el.tagName.toLowerCase()} "${text}": text ${el.scrollWidth}px in ${el.clientWidth}px, `
               + `box ${Math.round(r.left)}-${Math.round(r.right)} in ${Math.round(outer.left)}-`
               + `${Math.round(outer.right)}`);
  }
  return cut;
}"""


def _labels_fit(box: Locator) -> None:
    """Every label of the explorer is shown whole, inside the explorer."""
    for label in ("|◀ first", "◀ Back", "Step ▶", "last ▶|"):
        button = _button(box, label)
        expect(button).to_be_visible()
        expect(button).to_have_text(label)
    cut = box.evaluate(_CUT_LABELS)
    assert not cut, "labels cut short:\n" + "\n".join(cut)


def _highlighted(box: Locator) -> tuple[str, int, str]:
    """The pseudocode line the panel highlights: (listing, line, text), and its marker is ▶."""
    line = box.locator(".namo-code li.namo-current")
    expect(line).to_have_count(1)
    expect(line.locator(".namo-mark")).to_have_text("▶")
    listing = line.locator("xpath=ancestor::div[contains(@class, 'namo-listing')][1]")
    return (str(listing.get_attribute("data-listing")), int(line.get_attribute("data-line") or 0),
            line.locator(".namo-text").inner_text())


def _expect_line(box: Locator, step: int) -> None:
    """The panel highlights what the Fig. 4 explorer highlights at ``step`` (1-based)."""
    ex = SearchTreeExplorer(fig4_trace())
    want = ex.pseudocode_line(step - 1)
    assert want is not None
    from namo_edu.pseudocode import LISTINGS

    text = LISTINGS[want[0]].lines[want[1] - 1].strip()
    deadline = time.monotonic() + STEP_TIMEOUT / 1000
    got = _highlighted(box)
    while got != (*want, text) and time.monotonic() < deadline:  # its own comm message: may lag
        time.sleep(0.1)
        got = _highlighted(box)
    assert got == (*want, text), f"step {step}: highlighted {got}, not {(*want, text)}"


def _screenshot(page: Page, box: Locator, name: str) -> None:
    """Screenshot the page with the whole explorer in view, its top edge first.

    Voilà and JupyterLab scroll inside their own containers, so ``full_page`` does not help:
    grow the viewport by the explorer's height instead (plus room for Lab's menus and status bar).
    """
    bb = box.bounding_box()
    if bb is not None:
        size = page.viewport_size or {"width": 1280, "height": 720}
        height = min(3000, max(size["height"], int(bb["height"]) + 200))
        page.set_viewport_size({"width": size["width"], "height": height})
    box.evaluate("e => e.scrollIntoView({block: 'start'})")
    time.sleep(0.3)  # let the scroll and relayout land
    SHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SHOTS / name))


def test_voila_level2_step_back(voila_server: str, page: Page) -> None:
    page.goto(voila_server + "/", wait_until="domcontentloaded")  # Voilà executes the notebook now
    box, header, narration = _explorer(page)
    h0, narr0 = _settle(header, narration)
    k0, n = _step_of(h0)
    assert k0 == 1, f"explorer starts at step {k0}, not 1: {h0!r}"
    assert n >= 4, f"the trace has only {n} steps; this test steps to 4 and back"
    expect(box.locator("img.namo-view").first).to_be_visible()
    _labels_fit(box)
    _expect_line(box, 1)
    step, back = _button(box, "Step ▶"), _button(box, "◀ Back")

    # Step 1 -> 2: the narration is a new sentence
    h1, _ = _press(step, header, narration)
    assert _step_of(h1) == (2, n), h1
    expect(narration, "narration did not change after the first Step").not_to_have_text(
        narr0, timeout=STEP_TIMEOUT
    )
    # Step 2 -> 3, 3 -> 4
    h2, narr2 = _press(step, header, narration)
    assert _step_of(h2) == (3, n), h2
    h3, _ = _press(step, header, narration)
    assert _step_of(h3) == (4, n), h3
    # Back 4 -> 3: the same step again, so the same sentence as after the second Step
    h4, _ = _press(back, header, narration)
    assert _step_of(h4) == (3, n), h4
    expect(header).to_contain_text(re.compile(rf"step\s+3\s*/\s*{n}\b"))
    expect(narration, "narration after Back differs from the one after the second Step").to_have_text(
        narr2, timeout=STEP_TIMEOUT
    )
    _expect_line(box, 3)

    _screenshot(page, box, "voila_level2.png")


def _run_all_cells(page: Page, tries: int = 3) -> None:
    """Run ▸ Run All Cells, as a user would: if the menu does not open (JupyterLab still busy
    starting up, both cores loaded), close it and open it again.

    The item is found by its label in the open menu: JupyterLab 4.7 no longer gives every
    entry of this menu, this one among them, the ``menuitem`` role.
    """
    item = page.locator(".lm-Menu-content").get_by_text("Run All Cells", exact=True)
    for _ in range(tries - 1):
        page.get_by_role("menuitem", name="Run", exact=True).click()
        try:
            item.click(timeout=10_000)
            return
        except PlaywrightTimeout:
            page.keyboard.press("Escape")
    page.get_by_role("menuitem", name="Run", exact=True).click()
    item.click()


def test_lab_level2_run_all_and_step(lab_server: str, page: Page) -> None:
    """A new user's path: open notebook 04 in JupyterLab, Run All, step the explorer."""
    page.goto(lab_server + "/lab/tree/04_level2_search.ipynb", wait_until="domcontentloaded")
    expect(page.get_by_text(re.compile(r"Python 3 \(ipykernel\) \| Idle"))).to_be_visible(timeout=90_000)
    _run_all_cells(page)
    # Run All ends with the exercise's worked answer: once it has printed, nothing runs any more.
    expect(page.get_by_text(re.compile(r"✓ level2_expansion: your function agrees"))).to_be_visible(
        timeout=FIRST_WIDGET_TIMEOUT)

    box, header, narration = _explorer(page)
    header.scroll_into_view_if_needed()
    h0, _ = _settle(header, narration)
    k0, n = _step_of(h0)
    assert k0 == 1, f"explorer starts at step {k0}, not 1: {h0!r}"
    _labels_fit(box)
    _expect_line(box, 1)
    h1, _ = _press(_button(box, "Step ▶"), header, narration)
    assert _step_of(h1) == (2, n), h1
    _expect_line(box, 2)
    _press(_button(box, "last ▶|"), header, narration)
    _expect_line(box, n)  # the plan: Algorithm 3, line 11
    _labels_fit(box)

    _screenshot(page, box, "lab_level2.png")

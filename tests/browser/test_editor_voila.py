"""Notebook 11 in Voilà: a learner builds a room in the ``RoomEditor`` by clicks, plans it, steps it.

Everything in the browser is done the way a learner does it: pick a teaching scene in the
``load`` drop-down and press Load, press Add (the ``object`` drop-down gains the new name),
type a position into the ``object x`` slider's number box so that the new square lands on
o11 (the issues line then says it cannot plan and Plan is disabled), move it to a free place
(the issues line says the room can be planned), pick the planner, press Plan, and step the
explorer that opens under the editor while its pseudocode panel (class ``namo-code``) moves
its highlighted line.

The exact texts are the library's own: the test process builds the same room through the
editor's Python API, with the search settings of the notebook's parameters cell (read from
the notebook, in fast mode), and plans it with the same seed — the same trace — so the
result line, the explorer's "step k/N" and the highlighted line at every step are known
before the browser shows them (``RoomEditor.plan``, ``Explorer.pseudocode_line``).

Screenshots: ``<tmp_path>/shots/`` and a copy in ``/tmp/editor-shots/`` (``NAMO_EDU_SHOT_DIR``
overrides), one per stage: ``editor_01_loaded.png`` … ``editor_06_last.png``.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("playwright.sync_api", reason="needs the browser extra: pip install -e '.[browser]'")
from playwright.sync_api import Locator, Page, expect  # noqa: E402

from namo_edu.pseudocode import LISTINGS  # noqa: E402
from namo_edu.scenarios import TEACHING_SCENES  # noqa: E402
from namo_edu.widgets import RoomEditor  # noqa: E402

from .test_notebook04 import _CUT_LABELS, STEP_RE, _button, _highlighted, _settle  # noqa: E402

pytestmark = pytest.mark.browser

NOTEBOOK_11 = Path(__file__).resolve().parents[2] / "notebooks" / "11_build_a_room.ipynb"
SHOT_COPIES = Path(os.environ.get("NAMO_EDU_SHOT_DIR") or "/tmp/editor-shots")
FIRST_WIDGET_TIMEOUT = 120_000  # ms: Voilà runs the whole notebook (three plans) before it shows
ACTION_TIMEOUT = 30_000  # ms: one edit or press -> kernel round trip -> widgets redrawn
PLAN_TIMEOUT = 90_000  # ms: the Plan button runs the search in the kernel

SCENE = "fig3"  # loaded from the drop-down (the notebook opens on fig4)
NEW = "o15"  # the name Add gives the square: fig3 has o11 … o14
ONTO = 12.5  # cm: object x of o15 that puts it on o11 (o11's centroid)
FREE = (15.0, 5.0)  # cm: a free place near the goal
PLANNER = "straight"
STEPS = 3  # Step presses


@pytest.fixture
def notebook() -> Path:
    """Serve notebook 11 (overrides the conftest's notebook 04)."""
    return NOTEBOOK_11


def _notebook_parameters(monkeypatch: pytest.MonkeyPatch) -> dict[str, Any]:
    """The names the notebook's ``parameters`` cell defines, run in fast mode (as Voilà's kernel is)."""
    nb = json.loads(NOTEBOOK_11.read_text(encoding="utf-8"))
    (cell,) = [c for c in nb["cells"] if "parameters" in c["metadata"].get("tags", [])]
    monkeypatch.setenv("NAMO_EDU_FAST", "1")
    names: dict[str, Any] = {}
    exec("".join(cell["source"]), names)  # noqa: S102 - our own committed notebook
    return names


@dataclass(frozen=True)
class Expected:
    """What the browser must show for the room the test builds, planned in this process."""

    result_line: str
    n_steps: int
    lines: list[tuple[str, int, str]]  # per step (0-based): (listing, line, text) highlighted
    header_1: str


def _expected(monkeypatch: pytest.MonkeyPatch) -> Expected:
    """Build the room of the clicks below through the editor's Python API and plan it."""
    p = _notebook_parameters(monkeypatch)
    editor = RoomEditor(TEACHING_SCENES[SCENE](),
                        plan_options={"samples": p["SAMPLES"], "max_level": p["MAX_LEVEL"],
                                      "time_limit": p["TIME_LIMIT"]})
    editor.plan_seed.value = p["SEED"]
    assert editor.add() == NEW
    editor.move(NEW, x=FREE[0])
    editor.move(NEW, y=FREE[1])
    assert editor.problems == []
    editor.planner.value = PLANNER
    editor.plan()
    ex = editor.explorer
    assert ex is not None
    lines = []
    for k in range(ex.n_steps):
        where = ex.pseudocode_line(k)
        assert where is not None, f"step {k + 1} highlights no line"
        lines.append((where[0], where[1], LISTINGS[where[0]].lines[where[1] - 1].strip()))
    return Expected(editor.result_line.value, ex.n_steps, lines, ex.header_text(0))


# ---------------------------------------------------------------------------- the page


def _editor(page: Page) -> Locator:
    """The first room editor on the page: the VBox around the first issues line holding a Plan button."""
    issues = page.locator(".namo-issues").first
    expect(issues).to_be_visible(timeout=FIRST_WIDGET_TIMEOUT)
    box = issues.locator(
        "xpath=ancestor::div[contains(concat(' ', normalize-space(@class), ' '), ' widget-vbox ')]"
        "[.//button[normalize-space()='Plan']][1]"
    )
    expect(box).to_have_count(1)
    return box


def _labelled(box: Locator, kind: str, label: str) -> Locator:
    """The control of class ``widget-<kind>`` whose description reads ``label`` exactly."""
    return box.locator(f".widget-{kind}").filter(
        has=box.page.locator("label.widget-label", has_text=re.compile(rf"^\s*{re.escape(label)}\s*$")))


def _select(box: Locator, label: str) -> Locator:
    select = _labelled(box, "dropdown", label).locator("select")
    expect(select).to_have_count(1)
    return select


def _type_into_slider(box: Locator, label: str, value: float) -> None:
    """Type a value into a slider's number box (its readout is editable) and press Enter."""
    readout = _labelled(box, "hslider", label).locator(".widget-readout")
    expect(readout).to_have_count(1)
    readout.click()
    readout.fill(f"{value:g}")
    readout.press("Enter")
    expect(readout).to_have_text(f"{value:.2f}", timeout=ACTION_TIMEOUT)


def _plain(html_text: str) -> str:
    """The text a browser shows for an HTML widget value written by ``html.escape``."""
    return html_text.replace("&lt;", "<").replace("&gt;", ">").replace("&amp;", "&")


def _labels_fit(box: Locator, what: str) -> None:
    cut = box.evaluate(_CUT_LABELS)
    assert not cut, f"{what}: labels cut short:\n" + "\n".join(cut)


def _expect_line(explorer: Locator, want: tuple[str, int, str], step: int) -> tuple[str, int, str]:
    """The explorer's pseudocode panel highlights ``want`` (its own comm message: it may lag)."""
    deadline = time.monotonic() + ACTION_TIMEOUT / 1000
    got = _highlighted(explorer)
    while got != want and time.monotonic() < deadline:
        time.sleep(0.1)
        got = _highlighted(explorer)
    assert got == want, f"step {step}: highlighted {got}, not {want}"
    return got


class Shots:
    """Screenshots of the page, in ``<tmp_path>/shots`` and copied to :data:`SHOT_COPIES`."""

    def __init__(self, page: Page, folder: Path) -> None:
        self.page, self.folder, self.count = page, folder, 0
        folder.mkdir(parents=True, exist_ok=True)
        SHOT_COPIES.mkdir(parents=True, exist_ok=True)

    def take(self, name: str, top: Locator, height: int = 900) -> Path:
        """The page with ``top`` at the top of a 1280 × ``height`` viewport (Voilà scrolls inside its
        own container, so ``full_page`` would not help)."""
        self.page.set_viewport_size({"width": 1280, "height": height})
        top.evaluate("e => e.scrollIntoView({block: 'start'})")
        time.sleep(0.4)  # let the scroll and relayout land
        self.count += 1
        path = self.folder / f"editor_{self.count:02d}_{name}.png"
        self.page.screenshot(path=str(path))
        shutil.copy(path, SHOT_COPIES / path.name)
        return path


# ---------------------------------------------------------------------------- the test


def test_voila_build_a_room_plan_and_step(voila_server: str, page: Page, tmp_path: Path,
                                          monkeypatch: pytest.MonkeyPatch) -> None:
    want = _expected(monkeypatch)
    assert len({w[:2] for w in want.lines[:STEPS + 1]}) > 1, "the first steps all highlight one line"
    shots = Shots(page, tmp_path / "shots")
    page.set_viewport_size({"width": 1280, "height": 900})
    page.goto(voila_server + "/", wait_until="domcontentloaded")  # Voilà executes the notebook now
    box = _editor(page)
    issues = box.locator(".namo-issues")
    plan_btn = _button(box, "Plan")
    expect(issues).to_contain_text("fig4", timeout=ACTION_TIMEOUT)  # the notebook's scene

    # load the teaching scene from the drop-down
    _select(box, "load").select_option(SCENE)
    _button(box, "Load").click()
    expect(issues).to_contain_text(re.compile(rf"^{SCENE} · 4 objects · .* ✓ no problems"),
                                   timeout=ACTION_TIMEOUT)
    objects = _select(box, "object")
    expect(objects.locator("option")).to_have_text(["o11", "o12", "o13", "o14"])
    _labels_fit(box, "the editor")
    shots.take("loaded", box)

    # Add: a square appears, and the object drop-down gains its name
    _button(box, "Add").click()
    expect(objects.locator("option")).to_have_text(["o11", "o12", "o13", "o14", NEW], timeout=ACTION_TIMEOUT)
    expect(objects).to_have_value(NEW)
    expect(issues).to_contain_text(f"{SCENE} · 5 objects", timeout=ACTION_TIMEOUT)

    # onto o11: the room cannot be planned
    _type_into_slider(box, "object x (cm)", ONTO)
    expect(issues).to_contain_text(f"✗ cannot plan: o11 overlaps {NEW}", timeout=ACTION_TIMEOUT)
    expect(plan_btn).to_be_disabled()
    shots.take("invalid", box)

    # to a free place: it can
    _type_into_slider(box, "object x (cm)", FREE[0])
    _type_into_slider(box, "object y (cm)", FREE[1])
    expect(issues).to_contain_text("✓ no problems: the room can be planned", timeout=ACTION_TIMEOUT)
    expect(plan_btn).to_be_enabled()

    # choose the planner and plan: the explorer opens under the editor
    _select(box, "planner").select_option(PLANNER)
    shots.take("valid", box)
    plan_btn.click()
    expect(box.locator(".namo-result")).to_have_text(_plain(want.result_line), timeout=PLAN_TIMEOUT)
    header = box.locator(".namo-header").filter(has_text=STEP_RE).first
    expect(header).to_have_text(want.header_1, timeout=ACTION_TIMEOUT)
    explorer = header.locator(
        "xpath=ancestor::div[contains(concat(' ', normalize-space(@class), ' '), ' widget-vbox ')]"
        "[.//button[normalize-space()='Step ▶']][1]"
    )
    expect(explorer).to_have_count(1)
    narration = explorer.locator(".namo-narration").first
    _settle(header, narration)
    seen = [_expect_line(explorer, want.lines[0], 1)]
    _labels_fit(explorer, "the explorer")
    shots.take("planned", box.locator(".namo-result"), height=1300)  # the result line, then the explorer

    # Step: the header counts on and the highlighted line follows the trace
    for k in range(2, STEPS + 2):
        _button(explorer, "Step ▶").click()
        expect(header).to_contain_text(f"step {k}/{want.n_steps}", timeout=ACTION_TIMEOUT)
        seen.append(_expect_line(explorer, want.lines[k - 1], k))
    assert len(set(seen)) > 1, f"the highlighted line never changed: {seen}"
    shots.take("stepped", explorer, height=1000)

    # last step: the plan (Algorithm 3's "return the plan")
    _button(explorer, "last ▶|").click()
    expect(header).to_contain_text(f"step {want.n_steps}/{want.n_steps}", timeout=ACTION_TIMEOUT)
    _expect_line(explorer, want.lines[-1], want.n_steps)
    _labels_fit(box, "the editor with its explorer")
    shots.take("last", box, height=1600)  # the whole editor: room, result line, explorer

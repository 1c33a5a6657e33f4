"""The teaching notebooks: committed clean, thin, and each one runs and shows what it promises.

Every notebook in ``notebooks/`` is executed top to bottom in a fresh ``python3`` kernel with
``NAMO_EDU_FAST=1`` (the notebooks' parameters cell shrinks samples and budgets when it is
set) and ``MPLBACKEND=Agg`` — once per test session, by ``executed_notebooks``, whose run the
documentation build renders too — then its outputs are checked: no error, no traceback or warning
on stderr, and the pictures, explorers and numbers the prose talks about. Explorers are
checked through the widget state nbclient stores: their header must read step 1.

The structure tests read the committed files only: no outputs, no execution counts, no
stored widget state; one ``parameters`` cell that reads ``NAMO_EDU_FAST``; a title citing
the paper; an Exercise at the end, followed only by its worked answers (code cells whose
source is hidden by default).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import pytest
from executed_notebooks import executed

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient", reason="needs the test extra: pip install -e '.[test]'")

pytestmark = pytest.mark.notebooks

NOTEBOOKS_DIR = Path(__file__).resolve().parents[1] / "notebooks"
NOTEBOOKS = sorted(NOTEBOOKS_DIR.glob("*.ipynb"))
EXPECTED = [
    "01_world_and_push.ipynb",
    "02_placement.ipynb",
    "03_level1_search.ipynb",
    "04_level2_search.ipynb",
    "05_iterative_deepening.ipynb",
    "06_shrinking_rrt.ipynb",
    "07_minimal_collision.ipynb",
    "08_table_one.ipynb",
    "09_reproducing_table_one.ipynb",
    "10_side_by_side.ipynb",
    "11_build_a_room.ipynb",
]
WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
WIDGET_STATE = "application/vnd.jupyter.widget-state+json"
FAST_LINE = 'FAST = os.environ.get("NAMO_EDU_FAST", "0") == "1"'

def _tried(name: str) -> list[str]:
    """The exercise's two checks: the learner's stub (not implemented) and the worked answer."""
    return [rf"✗ {name}: not implemented yet",
            rf"✓ {name}: your function agrees with the reference on \d+ cases"]


#: What each executed notebook must show. ``text``: regexes over its stdout and text
#: outputs; ``mimes``: output types it must display; ``header``: a regex (searched) that the
#: header of one of its explorers (the widget with class ``namo-header``) must match: the
#: explorer opens at its first step.
EXPECT: dict[str, dict[str, Any]] = {
    "01": {"mimes": {"image/png", "image/gif"},
           "text": [*_tried("push_termination"),
                    r"push o9 at 90°: cleared after [\d.]+ cm",
                    r"push o11 at 180°: blocked after [\d.]+ cm; blocking object: o10\b"]},
    "02": {"mimes": {WIDGET_VIEW}, "header": r"^angle 0° ·.* \d+/\d+$",
           "text": [*_tried("overlap_map"),
                    r"plan: .*\(Level 1\).* · footprint cleared"]},
    "03": {"mimes": {WIDGET_VIEW}, "header": r"^IDBFS depth 0 ·.* step 1/\d+$",
           "text": [*_tried("level1_expansion"),
                    r"plan: o13 at \d+° \(Level 1\), o11 at \d+° \(Level 1\) · footprint cleared"]},
    # The browser test presses Step ×3 and Back on this explorer and expects "step 3/N".
    "04": {"mimes": {WIDGET_VIEW}, "header": r"^IDBFS depth 0 ·.* step 1/\d+$",
           "text": [*_tried("level2_expansion"),
                    r"plan: o14 at 0° \(Level 2\), o13 at 90° \(Level 2\) · footprint cleared"]},
    "05": {"mimes": {WIDGET_VIEW}, "header": r"^IDBFS depth 0 ·.* 1/3$",
           "text": [*_tried("subgoal_test"),
                    r"IDBFS depth 1: +\d+ pushes \(Level 1: \d+\), 0 repeated",
                    r"IDBFS depth 2: +\d+ pushes \(Level 1: \d+, Level 2: \d+\), [1-9]\d* repeated"]},
    "06": {"mimes": {WIDGET_VIEW}, "header": r"\bsample 0 · shrink step 0 · scale 1\.00 ·.* step 1/\d+$",
           "text": [*_tried("shrink_ladder"),
                    r"plan: .* · footprint cleared", r"deepest shrink step: [1-9]"]},
    "07": {"mimes": {WIDGET_VIEW, "image/png", "text/markdown"}, "header": r"^IDBFS depth 0 ·.* step 1/\d+$",
           "text": [r"\| mincol \| yes \|", r"validated: True", r"✓ condition 3: objects stationary"]},
    "08": {"mimes": {"text/markdown", "image/png"},
           "text": [r"# Table I: successes per clutter level",
                    r"\| rrt \| ours \|", r"\| straight \| ours \|", r"\| mincol \| ours \|",
                    r"no-level2 +success=False"]},
    "09": {"mimes": {"text/markdown", "image/png"},
           "text": [r"\| rrt \|", r"\| straight \|", r"\| mincol \|", r"the package's default reading: ",
                    r"Closest to the paper's Table I: "]},
    # The Compare widget holds one explorer per planner; the first opens at its first step.
    "10": {"mimes": {WIDGET_VIEW, "text/markdown"}, "header": r"step 1/\d+$",
           "text": [r"\| straight \| (yes|no)", r"\| mincol \| \d+ \| \d+ \| \d+ \|",
                    r"the exhaustive tree has \(ng\)\^n = [\d.]+e\+\d+ nodes",
                    r"straight-line search simulated \d+ pushes"]},
    # The browser test (tests/browser/test_editor_voila.py) builds a room in this editor by clicks.
    "11": {"mimes": {WIDGET_VIEW, "image/png"}, "header": r"^IDBFS depth 0 ·.* step 1/\d+$",
           "text": [r"RoomEditor\('fig4'\): ✓ no problems: the room can be planned",
                    r"added o15 at x = 9\.50, y = 4\.00 cm: ✓ no problems: the room can be planned",
                    r"o15 moved onto o11: ✗ cannot plan: o11 overlaps o15 · Plan disabled: True",
                    (r"o15 moved to x = 15, y = 5 cm: ✓ no problems: the room can be planned"
                     r" · Plan disabled: False"),
                    r"straight: ✓ success · \d+ push(es)? · footprint cleared",
                    r"step 1: Algorithm 3, line 1: for IDBFS depth d = 0, 1, …, L_max:",
                    r"… the line moves [1-9]\d* times in \d+ steps",
                    r"1\. fig4: straight: ✓ success · 2 pushes · footprint cleared · o14 at \d+° \(Level 2\)",
                    r"3\. o13 moved up to y = 4 cm: ✗ cannot plan: o13 overlaps o14 · Plan disabled: True"]},
}


def _read(path: Path) -> Any:
    return nbformat.read(path, as_version=4)


def _stem(path: Path) -> str:
    return path.name.split("_", 1)[0]


def _ids(paths: list[Path]) -> list[str]:
    return [p.stem for p in paths]


def test_the_eleven_notebooks_are_there() -> None:
    assert [p.name for p in NOTEBOOKS] == EXPECTED
    assert set(EXPECT) == {_stem(p) for p in NOTEBOOKS}


# ---------------------------------------------------------------------------- committed files


@pytest.mark.parametrize("path", NOTEBOOKS, ids=_ids(NOTEBOOKS))
def test_committed_without_outputs(path: Path) -> None:
    nb = _read(path)
    nbformat.validate(nb)
    dirty = [i for i, c in enumerate(nb.cells)
             if c.cell_type == "code" and (c.outputs or c.execution_count is not None)]
    assert not dirty, f"{path.name}: cells {dirty} have outputs or execution counts; strip them"
    assert "widgets" not in nb.metadata, f"{path.name}: stored widget state; strip it"
    assert nb.metadata.kernelspec.name == "python3"
    assert nb.metadata.kernelspec.language == "python"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=_ids(NOTEBOOKS))
def test_one_parameters_cell_reads_the_fast_switch(path: Path) -> None:
    nb = _read(path)
    code = [c for c in nb.cells if c.cell_type == "code"]
    tagged = [c for c in nb.cells if "parameters" in c.metadata.get("tags", [])]
    assert len(tagged) == 1, f"{path.name}: {len(tagged)} cells tagged 'parameters', want 1"
    cell = tagged[0]
    assert cell is code[0], f"{path.name}: the parameters cell must be the first code cell"
    assert "import os" in cell.source and FAST_LINE in cell.source
    # Heavy settings shrink in fast mode: at least one setting depends on FAST.
    assert re.search(r"\bif FAST else\b", cell.source), f"{path.name}: no setting depends on FAST"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=_ids(NOTEBOOKS))
def test_title_prose_and_exercise(path: Path) -> None:
    nb = _read(path)
    first, last = nb.cells[0], nb.cells[-1]
    assert first.cell_type == "markdown" and first.source.startswith("# "), f"{path.name}: no title"
    assert re.search(r"Sec\. (III|IV|V)", first.source), f"{path.name}: the title cell cites no section"
    marks = [i for i, c in enumerate(nb.cells) if c.cell_type == "markdown"]
    exercise = nb.cells[marks[-1]]
    assert re.match(r"#+ *Exercise", exercise.source), f"{path.name}: the last prose cell must be an Exercise"
    after = nb.cells[marks[-1] + 1:]
    # The learner's cells (tag "exercise": a stub to fill in and its check), then the answers.
    tries = [c for c in after if "exercise" in c.metadata.get("tags", [])]
    answers = after[len(tries):]
    assert after[:len(tries)] == tries, f"{path.name}: the learner's cells come first after the Exercise"
    hidden = [c.cell_type == "code" and c.metadata.get("jupyter", {}).get("source_hidden") for c in answers]
    assert answers and all(hidden), f"{path.name}: after the Exercise come its answers, hidden by default"
    assert last is answers[-1]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=_ids(NOTEBOOKS))
def test_objectives_and_prerequisites_open_every_notebook(path: Path) -> None:
    first = _read(path).cells[0].source
    for head in ("**Objectives.**", "**Prerequisites.**"):
        assert re.search(rf"^{re.escape(head)} \S", first, re.M), f"{path.name}: the first cell has no {head}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=_ids(NOTEBOOKS))
def test_notebooks_are_thin(path: Path) -> None:
    """No algorithm code in a notebook: no functions or classes, no physics engine of its own.

    The one exception is the exercise: the learner's stub (a cell tagged ``exercise``) and
    its worked answer (a hidden cell) define the one rule the learner implements.
    """
    for i, c in enumerate(_read(path).cells):
        if c.cell_type != "code":
            continue
        tags, jupyter = c.metadata.get("tags", []), c.metadata.get("jupyter", {})
        learner = "exercise" in tags or jupyter.get("source_hidden")
        defs = re.findall(r"^\s*(?:def|class|async def) (\w+)", c.source, re.M)
        assert not defs or (learner and len(defs) == 1 and not c.source.lstrip().startswith("class")), (
            f"{path.name}: cell {i} defines code")
        assert not re.search(r"^\s*(import|from) (pymunk|shapely)\b", c.source, re.M), (
            f"{path.name}: cell {i} uses the geometry or physics engine directly")


# ---------------------------------------------------------------------------- execution


def _outputs(nb: Any) -> list[Any]:
    return [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]


def _texts(nb: Any) -> str:
    parts = []
    for o in _outputs(nb):
        if o.output_type == "stream" and o.name == "stdout":
            parts.append(o.text)
        elif o.output_type in ("execute_result", "display_data"):
            for mime in ("text/plain", "text/markdown"):
                if mime in o.get("data", {}):
                    parts.append(o.data[mime])
    return "\n".join(parts)


def _widget_models(nb: Any) -> dict[str, Any]:
    state = nb.metadata.get("widgets", {}).get(WIDGET_STATE, {})
    models: dict[str, Any] = state.get("state", {})
    return models


def _headers(nb: Any) -> list[str]:
    return [m["state"].get("value", "") for m in _widget_models(nb).values()
            if m.get("model_name") == "HTMLModel" and "namo-header" in m["state"].get("_dom_classes", [])]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=_ids(NOTEBOOKS))
def test_notebook_runs_in_fast_mode(path: Path, tmp_path_factory: pytest.TempPathFactory) -> None:
    # Executed once per session (see executed_notebooks): the docs build renders the same run.
    nb = _read(executed(path, tmp_path_factory))

    outs = _outputs(nb)
    errors = [f"{o.ename}: {o.evalue}" for o in outs if o.output_type == "error"]
    assert not errors, f"{path.name}: {errors}"
    stderr = "".join(o.text for o in outs if o.output_type == "stream" and o.name == "stderr")
    assert not re.search(r"Traceback|Warning\b|Error\b", stderr), f"{path.name} wrote to stderr:\n{stderr}"

    expect = EXPECT[_stem(path)]
    mimes = {m for o in outs for m in o.get("data", {})}
    assert expect["mimes"] <= mimes, f"{path.name}: missing outputs {expect['mimes'] - mimes}"
    text = _texts(nb)
    for pattern in expect["text"]:
        assert re.search(pattern, text), f"{path.name}: no output matches {pattern!r}:\n{text}"

    if WIDGET_VIEW in expect["mimes"]:
        models = _widget_models(nb)
        views = [o.data[WIDGET_VIEW]["model_id"] for o in outs if WIDGET_VIEW in o.get("data", {})]
        assert views and all(v in models for v in views), f"{path.name}: a displayed widget has no state"
        headers = _headers(nb)
        assert headers, f"{path.name}: no explorer header in the widget state"
        # The first explorer opens at its first step (notebook 04: what the browser test needs).
        assert any(re.search(expect["header"], h) for h in headers), (
            f"{path.name}: no explorer header matches {expect['header']!r}: {headers}")

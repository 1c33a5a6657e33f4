"""The documentation site: the paper map cannot rot, and the site builds offline with no warning.

The first group reads ``docs/paper_map.md`` and checks that every ``namo_edu`` object it
links to exists, that every ``tests/…::test_…`` it names is a test function, that it covers
each part of the paper the map must cover, and that the numbers it quotes are the
package's defaults. The second group builds the site once (``docs_build.session_site``,
``sphinx-build -W --keep-going``, notebooks executed in fast mode) and checks the pages; the
third checks that they read offline: each tutorial explorer is an offline player within its
budget, no page is over 5 MB, MathJax comes from the site itself
(``tests/browser/test_docs_site.py`` opens the pages in chromium).
"""

from __future__ import annotations

import ast
import importlib
import re
import zlib
from functools import cache
from pathlib import Path
from typing import Any

import pytest
from docs_build import ROOT, SiteBuild, session_site
from player_helpers import player_sizes, players

from namo_edu.widgets._player import PLAYER_BUDGET

pytestmark = pytest.mark.docs

DOCS = ROOT / "docs"
PAPER_MAP = DOCS / "paper_map.md"
ROLE = re.compile(r"\{py:(?:func|meth|class|attr|data|mod|obj|exc)\}`~?([^`]+)`")
TEST_REF = re.compile(r"`(tests/[\w/]+\.py)::(\w+)(?:\[[^\]`]*\])?`")

#: What the map must cover: a name, and a pattern that the first cell of one of its table
#: rows matches. That row must also link to code.
REQUIRED = {
    "linear push": r"linear push",
    "pusher 1 × 4 cm": r"pusher .*1 cm × 4 cm",
    "push direction": r"push direction",
    "push distance": r"push distance",
    "push termination rule (1)": r"termination rule \(1\)",
    "push termination rule (2)": r"termination rule \(2\)",
    "end-state condition 1": r"end-state condition 1",
    "end-state condition 2": r"end-state condition 2",
    "end-state condition 3": r"end-state condition 3",
    "shrinking footprint": r"shrinking footprint.*0\.9",
    "Level 1": r"^Level 1\b",
    "Level 2": r"^Level 2\b",
    "Level k": r"^Level k\b",
    "IDBFS": r"^IDBFS",
    "placement heuristic": r"placement heuristic",
    "convolution": r"convolution",
    "rejection sampling": r"rejection sampling",
    "RRT-Connect baseline": r"RRT-Connect baseline",
    "minimal collision planner": r"minimal collision planner",
    "straight-line planner": r"straight-line planner",
    "room": r"room 38 cm × 19 cm",
    "clutter levels": r"clutter levels 18, 37, 43, 49 and 56 %",
    "10 trials": r"10 trial runs",
    "time limit": r"time limit",
    "L_max": r"`L_max` = 3",
    "samples": r"20 path samples",
}


@cache
def map_text() -> str:
    return PAPER_MAP.read_text(encoding="utf-8")


def table_rows(text: str) -> list[list[str]]:
    """The cells of every table row of a Markdown page (header and rule rows left out)."""
    rows = []
    for line in text.splitlines():
        if not line.startswith("|") or re.fullmatch(r"\|[\s|:-]+\|", line):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cells[0] not in ("paper element", "element"):
            rows.append(cells)
    return rows


def resolve(name: str) -> Any:
    """The object a dotted name refers to: the longest importable module, then attributes."""
    parts = name.split(".")
    for k in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:k]))
        except ImportError:
            continue
        for attr in parts[k:]:
            obj = getattr(obj, attr)  # AttributeError names what is missing
        return obj
    raise ImportError(name)


def test_the_map_has_links_and_tests_to_check() -> None:
    assert len(set(ROLE.findall(map_text()))) > 60
    assert len(set(TEST_REF.findall(map_text()))) > 50


def test_every_object_the_paper_map_links_to_exists() -> None:
    names = sorted(set(ROLE.findall(map_text())))
    missing = []
    for name in names:
        assert name.startswith("namo_edu"), f"the map links to {name}, which is not part of namo_edu"
        try:
            resolve(name)
        except (ImportError, AttributeError) as exc:
            missing.append(f"{name}: {exc}")
    assert not missing, "the paper map links to objects that do not exist:\n" + "\n".join(missing)


@cache
def _defined_tests(path: str) -> frozenset[str]:
    """Names of the test functions defined at the top level of a test file (read, not run)."""
    tree = ast.parse((ROOT / path).read_text(encoding="utf-8"))
    functions = (node for node in tree.body if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef))
    return frozenset(node.name for node in functions if node.name.startswith("test"))


def test_every_test_the_paper_map_names_exists() -> None:
    refs = sorted(set(TEST_REF.findall(map_text())))
    missing = []
    for path, name in refs:
        if not (ROOT / path).is_file():
            missing.append(f"{path}: no such file")
        elif name not in _defined_tests(path):
            missing.append(f"{path}::{name}: no such test function")
    assert not missing, "the paper map names tests that do not exist:\n" + "\n".join(missing)


def test_every_row_of_the_paper_map_links_code_and_names_a_test() -> None:
    rows = table_rows(map_text())
    assert len(rows) > 60
    for cells in rows:
        assert len(cells) == 3, cells
        element, code, tests = cells
        assert ROLE.search(code), f"row {element!r}: no link to code"
        assert TEST_REF.search(tests) or "no dedicated test" in tests, f"row {element!r}: no test"


@pytest.mark.parametrize("name", list(REQUIRED))
def test_the_paper_map_covers(name: str) -> None:
    pattern = re.compile(REQUIRED[name], re.IGNORECASE)
    rows = [cells for cells in table_rows(map_text()) if pattern.search(cells[0])]
    assert rows, f"no row of docs/paper_map.md covers {name} (first cell matching {REQUIRED[name]!r})"
    assert any(ROLE.search(cells[1]) for cells in rows), f"the rows for {name} link to no code"


def test_paper_map_quotes_the_package_defaults() -> None:
    """The numbers the map quotes from the paper are the package's defaults."""
    from namo_edu import experiments, scenarios
    from namo_edu.model import PathSpec, PusherSpec, RobotSpec
    from namo_edu.push_search import SearchSettings

    s = SearchSettings()
    assert (s.max_level, s.samples, s.directions, s.time_limit) == (3, 20, 24, 120.0)
    assert scenarios.PAPER_CLUTTER == (0.18, 0.37, 0.43, 0.49, 0.56)
    x0, y0, x1, y1 = scenarios.PAPER_ROOM
    assert (x1 - x0, y1 - y0) == (19.0, 38.0)
    assert (PusherSpec().depth, PusherSpec().width) == (1.0, 4.0)
    assert (RobotSpec().length, RobotSpec().width) == (4.5, 2.25)
    assert (PathSpec().length, PathSpec().width) == (17.5, 1.5)
    paper = experiments.preset("paper")
    assert (paper.n_trials, paper.clutter, paper.settings) == (10, scenarios.PAPER_CLUTTER, s)
    text = map_text()
    for quoted in ("`L_max` = 3", "20 path samples", "24 push directions", "π/12",
                   "18, 37, 43, 49 and 56 %", "10 trial runs", "1 cm × 4 cm", "ours 120 s",
                   "38 cm × 19 cm", "1.5 cm wide and 17.5 cm long", "4.5 cm long and 2.25 cm wide",
                   "0.9 A_(n−1)", "distance cap (10 cm)"):
        assert quoted in text, quoted


def test_getting_started_copies_the_readme_commands_exactly() -> None:
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    section = readme.split("## Two commands", 1)[1].split("\n## ", 1)[0]
    commands = re.findall(r"```bash\n(.*?)```", section, re.DOTALL)
    assert len(commands) == 2
    page = (DOCS / "getting_started.md").read_text(encoding="utf-8")
    for command in commands:
        assert f"```bash\n{command}```" in page, command


# ---------------------------------------------------------------------------- the built site


@pytest.fixture(scope="session")
def site(tmp_path_factory: pytest.TempPathFactory) -> SiteBuild:
    return session_site(tmp_path_factory)


@pytest.fixture(scope="session")
def built(site: SiteBuild) -> Path:
    """The HTML folder of the build. With ``--keep-going`` a build that warns still writes
    every page, so these tests check the pages even then; the warnings fail
    ``test_the_site_builds_with_no_warning``."""
    assert (site.html / "index.html").is_file(), site.output[-6000:]
    return site.html


def page(built: Path, name: str) -> str:
    return (built / name).read_text(encoding="utf-8")


def inventory(built: Path) -> set[str]:
    """Names of the Python objects of the site's ``objects.inv``."""
    data = (built / "objects.inv").read_bytes()
    body = zlib.decompress(data.split(b"\n", 4)[4]).decode("utf-8")
    return {line.split(" ")[0] for line in body.splitlines() if " py:" in line}


def test_the_site_builds_with_no_warning(site: SiteBuild) -> None:
    assert site.returncode == 0, site.output[-6000:]
    assert not site.warnings(), "\n".join(site.warnings())


@pytest.mark.parametrize("name", ["index.html", "getting_started.html", "concepts.html", "paper_map.html",
                                  "results.html", "architecture.html", "api.html", "scenario_reference.html",
                                  "tutorials/index.html", "genindex.html", "py-modindex.html"])
def test_the_key_pages_are_built(built: Path, name: str) -> None:
    html = page(built, name)
    assert "<article" in html and "furo" in html


def test_the_api_page_documents_every_public_module(built: Path) -> None:
    html = page(built, "api.html")
    for mod in ("", ".polygon", ".model", ".files", ".geometry", ".physics", ".scenarios", ".placement",
                ".push_search", ".rrt", ".planners", ".trace", ".validate", ".trials", ".runner", ".tables",
                ".experiments", ".viz", ".cli"):
        assert f'id="module-namo_edu{mod}"' in html, mod
    assert 'id="namo_edu.planners.plan"' in html
    assert 'id="namo_edu.physics.World.simulate_push"' in html


def test_every_link_of_the_paper_map_is_documented(built: Path) -> None:
    documented = inventory(built)
    missing = sorted(set(ROLE.findall(map_text())) - documented)
    assert not missing, f"linked from the paper map but not on the API page: {missing}"


def test_the_pages_embed_their_figures(built: Path) -> None:
    for name, at_least in (("concepts.html", 7), ("architecture.html", 2), ("results.html", 1)):
        images = re.findall(r'<img[^>]+src="([^"]+)"', page(built, name))
        assert len(images) >= at_least, (name, images)
        for src in images:
            assert (built / src).is_file(), (name, src)


def test_the_bad_file_example_shows_its_one_line_error(built: Path) -> None:
    html = page(built, "scenario_reference.html")
    assert "exit code: 2" in html
    assert "obstacles[1].vertices: polygon is not convex" in html
    assert "Traceback" not in html


def test_every_notebook_becomes_a_tutorial_page(built: Path) -> None:
    notebooks = sorted(p.stem for p in (ROOT / "notebooks").glob("*.ipynb"))
    index = page(built, "tutorials/index.html")
    for stem in notebooks:
        assert (built / "tutorials" / f"{stem}.html").is_file(), stem
        assert f'href="{stem}.html"' in index, stem
    if not notebooks:
        assert "No tutorial notebooks yet" in index


# ---------------------------------------------------------------------------- offline reading

#: Tutorials whose explorers must be steppable on the page (an offline player each).
PLAYER_PAGES = ["02_placement", "03_level1_search", "04_level2_search", "05_iterative_deepening",
                "06_shrinking_rrt", "07_minimal_collision"]
PAGE_LIMIT = 5_000_000  # bytes: the largest page of the site
WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"


def html_pages(built: Path) -> list[Path]:
    return sorted(p for p in built.rglob("*.html") if "_static" not in p.parts)


@pytest.mark.parametrize("stem", PLAYER_PAGES)
def test_tutorial_explorers_are_offline_players_within_budget(built: Path, stem: str) -> None:
    if not (ROOT / "notebooks" / f"{stem}.ipynb").exists():
        pytest.skip(f"notebooks/{stem}.ipynb is gone")
    html = page(built, f"tutorials/{stem}.html")
    sizes = player_sizes(html)
    assert sizes, f"{stem}: no offline player on the page (its explorer shows as a still picture)"
    assert max(sizes) <= PLAYER_BUDGET, f"{stem}: players of {sizes} bytes"
    for data in players(html):
        assert len(data["steps"]) > 1 and data["frames"][0]["key"]
    # the page shows players, not live widgets: no widget state, no widget manager from a CDN
    if WIDGET_VIEW not in html:
        assert "widget-state+json" not in html and "html-manager" not in html


def test_the_level2_player_holds_every_step(built: Path) -> None:
    # The notebook's explorer, then the exercise's (the reference run beside the learner's).
    data, exercise = players(page(built, "tutorials/04_level2_search.html"))
    assert exercise["steps"][0]["header"].startswith("IDBFS depth 0 · step 1/")
    assert len(data["steps"]) == 198 and data["note"] == ""
    assert data["steps"][0]["header"] == "IDBFS depth 0 · step 1/198"
    assert any(m[2].startswith("Level 2 reached") for m in data["markers"])


def test_the_largest_page_is_at_most_5_mb(built: Path) -> None:
    sizes = {p.relative_to(built).as_posix(): p.stat().st_size for p in html_pages(built)}
    largest = max(sizes, key=sizes.__getitem__)
    assert sizes[largest] <= PAGE_LIMIT, f"{largest}: {sizes[largest]} bytes"


def test_math_is_served_by_the_site_itself(built: Path) -> None:
    with_math = 0
    for path in html_pages(built):
        html = path.read_text(encoding="utf-8")
        scripts = re.findall(r'<script[^>]+src="([^"]*mathjax[^"]*)"', html, re.IGNORECASE)
        assert all(not s.startswith(("http:", "https:", "//")) for s in scripts), (path.name, scripts)
        for src in scripts:
            assert (path.parent / src.split("?")[0]).resolve().is_file(), (path.name, src)
        if 'class="math' in html:
            assert scripts, f"{path.name} shows math but loads no MathJax"
            with_math += 1
    assert with_math >= 6
    fonts = built / "_static" / "mathjax" / "output" / "chtml" / "fonts" / "woff-v2"
    assert (fonts / "MathJax_Main-Regular.woff").is_file()
    assert (built / "_static" / "mathjax" / "input" / "tex" / "extensions" / "ams.js").is_file()

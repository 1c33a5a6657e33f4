"""Every "design §N" reference in the code and the pages points to a section of docs/design.md."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
REF = re.compile(r"design\s*§\s*(\d+(?:\.\d+)*)")


def _sections() -> set[str]:
    text = (ROOT / "docs" / "design.md").read_text(encoding="utf-8")
    return set(re.findall(r"^#+\s*(\d+(?:\.\d+)*)\.?\s", text, re.M))


def test_the_design_page_has_the_sections_the_code_cites() -> None:
    sections = _sections()
    assert {"1", "1.1", "2.1", "2.5", "3", "4.1", "4.2", "4.3"} <= sections
    files = [*(ROOT / "namo_edu").rglob("*.py"), *(ROOT / "docs").glob("*.md"), ROOT / "README.md",
             ROOT / "CONTRIBUTING.md", *(ROOT / "notebooks").glob("*.ipynb"), *(ROOT / "tests").glob("*.py")]
    cited: dict[str, set[str]] = {}
    for f in files:
        for ref in REF.findall(f.read_text(encoding="utf-8")):
            cited.setdefault(ref, set()).add(f.relative_to(ROOT).as_posix())
    dangling = {ref: sorted(where) for ref, where in cited.items() if ref not in sections}
    assert cited and not dangling, f"design § references with no section in docs/design.md: {dangling}"

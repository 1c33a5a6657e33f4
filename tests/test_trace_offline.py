"""A saved trace replays without pymunk: every explorer steps through it.

The child process installs an import blocker for ``pymunk`` before anything of namo_edu is
imported, so ``namo_edu.physics`` cannot load; it then loads the trace files the parent
saved, drives each explorer with its buttons (Step ▶ three times, ◀ Back once) and prints
what they show as JSON.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path
from typing import Any

import pytest
from explorer_traces import fig4_trace, mincol_trace

CHILD = textwrap.dedent("""
    import json, sys

    class BlockPymunk:
        def find_spec(self, name, path=None, target=None):
            if name == "pymunk" or name.startswith("pymunk."):
                raise ImportError(f"{name} is blocked in this test")
            return None

    sys.meta_path.insert(0, BlockPymunk())
    out = {"pymunk_at_start": "pymunk" in sys.modules}
    try:
        import namo_edu.physics  # noqa: F401
        out["physics"] = "imported"
    except ImportError as exc:
        out["physics"] = f"ImportError: {exc}"
    out["physics_in_modules"] = "namo_edu.physics" in sys.modules

    from namo_edu.trace import SearchTrace
    from namo_edu.widgets import IDBFSExplorer, PlacementExplorer, RRTExplorer, SearchTreeExplorer

    fig4 = SearchTrace.load(sys.argv[1])
    mincol = SearchTrace.load(sys.argv[2])
    explorers = {
        "tree fig4": SearchTreeExplorer(fig4),
        "tree mincol": SearchTreeExplorer(mincol),
        "rrt mincol": RRTExplorer(mincol),
        "placement fig4": PlacementExplorer(fig4),
        "idbfs fig4": IDBFSExplorer(fig4),
        "idbfs mincol": IDBFSExplorer(mincol),
    }
    out["headers"], out["narrations"], out["png"] = {}, {}, {}
    for name, ex in explorers.items():
        for _ in range(3):
            ex.step_btn.click()
        ex.back_btn.click()
        out["headers"][name] = ex.header.value
        out["narrations"][name] = ex.narration.value
        out["png"][name] = bytes(ex.image.value)[:8].hex()

    tree = explorers["tree fig4"]
    tree.slider.value = 140
    out["tree at 140"] = [tree.header.value, tree.node.id, tree.queue.value]
    out["try_push"] = repr(tree.try_push("o13", 0.0))
    out["try_text"] = tree.try_text.value
    out["pymunk_at_end"] = "pymunk" in sys.modules
    print("RESULT " + json.dumps(out))
""")


@pytest.fixture(scope="module")
def offline(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    folder = tmp_path_factory.mktemp("traces")
    fig4, mincol = folder / "fig4.json", folder / "mincol.json"
    fig4_trace().save(fig4)
    mincol_trace().save(mincol)
    env = {**os.environ, "MPLBACKEND": "Agg"}
    proc = subprocess.run([sys.executable, "-c", CHILD, str(fig4), str(mincol)], capture_output=True,
                          text=True, timeout=600, env=env, cwd=Path(__file__).resolve().parents[1])
    assert proc.returncode == 0, proc.stderr
    lines = [ln for ln in proc.stdout.splitlines() if ln.startswith("RESULT ")]
    assert len(lines) == 1, proc.stdout + proc.stderr
    return json.loads(lines[0][len("RESULT "):])


def test_pymunk_is_blocked_in_the_child(offline: dict[str, Any]) -> None:
    assert offline["pymunk_at_start"] is False
    assert offline["physics"] == "ImportError: pymunk is blocked in this test"
    assert offline["physics_in_modules"] is False
    assert offline["pymunk_at_end"] is False


def test_every_explorer_steps_through_a_saved_trace(offline: dict[str, Any]) -> None:
    assert offline["headers"] == {
        "tree fig4": "IDBFS depth 0 · sample 1 · step 3/198",
        "tree mincol": "IDBFS depth 0 · sample 0 · scale 0.95 · step 3/158",
        "rrt mincol": "IDBFS depth 0 · sample 0 · shrink step 2 · scale 0.90 · step 3/25",
        "placement fig4": "angle 4° · step 18/31",  # starts at 0°, index 15
        "idbfs fig4": "IDBFS depth 1 · round 2/3",  # 3 rounds: Step ▶ stops at the last
        "idbfs mincol": "IDBFS depth 0 · round 1/2",
    }
    assert set(offline["png"].values()) == {b"\x89PNG\r\n\x1a\n".hex()}


def test_the_narrations_offline(offline: dict[str, Any]) -> None:
    said = offline["narrations"]
    assert said["tree fig4"] == ("Footprint sample 1: the straight path at (9.3, 4.9), 14°, overlaps o14, "
                                 "shelf1, shelf2 (10.4 cm²). At IDBFS depth 0 no push is allowed: "
                                 "next sample.")
    assert said["idbfs fig4"] == "IDBFS depth 1: 45 pushes simulated (45 at Level 1)."
    assert said["rrt mincol"].startswith("RRT-Connect with the body at scale 0.90 (81 % of its area) failed")


def test_the_search_replays_offline_but_a_push_cannot_be_tried(offline: dict[str, Any]) -> None:
    assert offline["tree at 140"] == ["IDBFS depth 2 · sample 3 · sub-goal o13 · Level 1 · step 141/198", 53,
                                      "<b>queue:</b> empty"]
    assert offline["try_push"] == "None"
    assert offline["try_text"] == ("Trying a push needs pymunk, which is not importable "
                                   "(pymunk is blocked in this test).")

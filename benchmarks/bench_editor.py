"""Benchmark of the room editor: milliseconds per redraw while an object is dragged.

The issue's target: the editor redraws a moved object in under 150 ms. An object of the
43 % paper room is dragged by its x slider, ``--moves`` steps of ``--step`` cm, each step
through the path a slider event takes (the move, the room's problems, the picture, the
issues line, the controls). The drag crosses into a neighbour, so a few steps change the
room's problems and redraw the world layer; the others only redraw the moved object over
the saved world. A full redraw (what selecting or adding costs) is timed beside it,
and a baseline measured in the same run — an empty Agg figure of the editor's picture size
saved as PNG — gives ratios that are robust to how loaded the machine is.

Run: ``python benchmarks/bench_editor.py [--clutter 43] [--layout grid] [--moves 30]``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from namo_edu import scenarios
from namo_edu.views import figure_png
from namo_edu.widgets import RoomEditor


def _stats(ts: list[float]) -> tuple[float, float, float]:
    """Median, 90th percentile and maximum, in ms."""
    ts = sorted(ts)
    return (1000 * statistics.median(ts), 1000 * ts[min(len(ts) - 1, int(0.9 * len(ts)))], 1000 * ts[-1])


def _baseline(size: tuple[float, float], dpi: float, n: int) -> list[float]:
    out = []
    for _ in range(n):
        t0 = time.perf_counter()
        fig = Figure(figsize=size)
        FigureCanvasAgg(fig)
        figure_png(fig, dpi)
        out.append(time.perf_counter() - t0)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--clutter", type=float, default=43)
    ap.add_argument("--layout", default="grid")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--object", default="o1")
    ap.add_argument("--moves", type=int, default=30)
    ap.add_argument("--step", type=float, default=0.05, help="cm per move")
    args = ap.parse_args()
    print(f"load average {' '.join(f'{v:.2f}' for v in os.getloadavg())} on {os.cpu_count()} cores")
    editor = RoomEditor(scenarios.paper_room(args.clutter / 100, args.seed, layout=args.layout))
    editor.object_picker.value = args.object
    world_draws = 0
    compose = editor._picture._compose

    def counted() -> None:
        nonlocal world_draws
        world_draws += 1
        compose()

    editor._picture._compose = counted  # type: ignore[method-assign]
    x0 = editor.pose(args.object).x
    moves = []
    for i in range(1, args.moves + 1):
        t0 = time.perf_counter()
        editor.obj_x.value = x0 + i * args.step
        moves.append(time.perf_counter() - t0)
    drag_world = world_draws
    fulls = []
    for _ in range(10):
        t0 = time.perf_counter()
        editor._changed(full=True)
        fulls.append(time.perf_counter() - t0)
    fig = editor._picture.fig
    assert fig is not None
    base = statistics.median(_baseline(tuple(fig.get_size_inches()), editor._picture.dpi, 10))
    print(f"paper room {args.clutter:g} %, {args.layout}, seed {args.seed}: {args.moves} moves of "
          f"{args.object} by {args.step:g} cm ({drag_world} of them changed the room's problems and "
          f"redrew the world layer); problems at the end: {editor.problems or 'none'}")
    print(f"baseline (empty {fig.get_size_inches()[0]:.1f} x {fig.get_size_inches()[1]:.1f} in figure "
          f"to PNG at {editor._picture.dpi} dpi): {1000 * base:.1f} ms")
    print(f"{'redraw':<22} {'n':>3} {'median ms':>10} {'p90 ms':>8} {'max ms':>8} {'median / baseline':>18}")
    for name, ts in (("move (slider drag)", moves), ("full (select, add)", fulls)):
        med, p90, top = _stats(ts)
        print(f"{name:<22} {len(ts):>3} {med:>10.1f} {p90:>8.1f} {top:>8.1f} {med / (1000 * base):>18.2f}")


if __name__ == "__main__":
    main()

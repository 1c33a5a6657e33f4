"""The offline player of an explorer (``namo_edu.widgets._player``), read back without a browser.

Its pictures are a film of key pictures and patches: replayed here the way the player's
script draws them, every step must give exactly the PNG the widget shows. Its texts are the
widget's; a step that repeats the previous picture stores nothing new; over its budget it
keeps the steps around the timeline markers and says so. ``tests/browser/test_player.py``
drives the same player in chromium.
"""

from __future__ import annotations

import numpy as np
import pytest
from player_helpers import decode, player_sizes, players, replay, rgb

from namo_edu.pseudocode import Listing, listing_html
from namo_edu.scenarios import fig3_scene
from namo_edu.trace import SearchTrace
from namo_edu.widgets import IDBFSExplorer, PlacementExplorer, SearchTreeExplorer
from namo_edu.widgets._base import STATIC_PLAYER_ENV
from namo_edu.widgets._player import KEY_EVERY, PATCH_GAP, changed_boxes, encode_film

WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
#: Steps 41-80 of the Fig. 4 tree: the first blocked pushes, four steps with one picture
#: (44-47, see test_widgets.py::test_save_gif_has_one_frame_per_step), a marker at 54.
WINDOW = list(range(40, 80))


@pytest.fixture(scope="module")
def tree(fig4: SearchTrace) -> SearchTreeExplorer:
    return SearchTreeExplorer(fig4)


@pytest.fixture(scope="module")
def window(tree: SearchTreeExplorer) -> dict:
    (data,) = players(tree.player_html(steps=WINDOW))
    return data


def test_every_step_replays_to_the_widgets_picture(tree: SearchTreeExplorer, window: dict) -> None:
    pictures = replay(window)
    for i, k in enumerate(WINDOW):
        assert np.array_equal(pictures[window["steps"][i]["f"]], rgb(tree.png(k))), f"step {k + 1}"


def test_patches_are_opaque_where_the_picture_changed_and_clear_elsewhere(window: dict) -> None:
    patches = [p for f in window["frames"] if not f["key"] for p in f["p"]]
    assert patches, "no step of the window was stored as patches"
    for _, _, uri in patches:
        alpha = np.asarray(decode(uri).convert("RGBA"))[..., 3]
        assert set(np.unique(alpha)) <= {0, 255}


def test_a_repeated_picture_is_stored_once(tree: SearchTreeExplorer, window: dict) -> None:
    frames = [s["f"] for s in window["steps"]]
    same = [WINDOW.index(k) for k in (43, 44, 45, 46)]
    assert len({frames[i] for i in same}) == 1
    assert len(window["frames"]) < len(WINDOW)
    assert frames == sorted(frames)  # the film runs forward with the steps


def test_a_jump_draws_at_most_key_every_pictures(window: dict) -> None:
    since = 0
    for frame in window["frames"]:
        since = 0 if frame["key"] else since + 1
        assert since < KEY_EVERY


def test_the_texts_are_the_widgets(tree: SearchTreeExplorer, window: dict) -> None:
    assert [s["header"] for s in window["steps"]] == [tree.header_text(k) for k in WINDOW]
    assert [s["text"] for s in window["steps"]] == [tree.narration_text(k) for k in WINDOW]
    assert [s["queue"] for s in window["steps"]] == [tree.queue_html(k) for k in WINDOW]
    assert window["legend"] == tree.legend_html() and "sub-goal solved" in window["legend"]
    # markers: (player index, symbol, label with the explorer's own step number)
    assert [WINDOW.index(54), "⊣", "blocking object found (step 55)"] in window["markers"]
    assert window["note"] == ""
    # the pseudocode: the listings once, and each step's line per listing (Algorithm 3, push search)
    assert window["code"] == listing_html(tree.pseudocode())
    assert [s["lines"] for s in window["steps"]] == [list(tree.pseudocode_lines(k)) for k in WINDOW]
    # what only the live widget does is said under the player
    assert window["live"] == tree.player_note() and "Try your own push" in window["live"]
    assert f'<p class="namo-note">{window["live"]}</p>' in tree.player_html(steps=[0, 1])


def test_the_player_starts_where_the_explorer_is() -> None:
    ex = PlacementExplorer(fig3_scene())  # opens at the angle 0°, not at the first angle
    (data,) = players(ex.player_html())
    assert data["start"] == ex.cursor > 0
    assert data["steps"][data["start"]]["header"] == ex.header.value


def test_the_whole_fig4_player_fits_the_budget(tree: SearchTreeExplorer) -> None:
    """All 198 steps, lossless, in well under the 1.5 MB an explorer may weigh on a page
    (the old player with one PNG per step weighed 6.7 MB)."""
    page = tree.player_html()
    (size,) = player_sizes(page)
    assert size < 1_000_000
    (data,) = players(page)
    assert len(data["steps"]) == 198 and data["note"] == ""
    assert {m[1] for m in data["markers"]} == {"▮", "⊣", "▲", "✓", "★"}


def test_over_its_budget_it_keeps_the_steps_around_the_markers(tree: SearchTreeExplorer) -> None:
    page = tree.player_html(steps=WINDOW, max_bytes=60_000)
    (size,) = player_sizes(page)
    assert size <= 60_000
    (data,) = players(page)
    headers = [s["header"] for s in data["steps"]]
    kept = [int(h.rsplit("step ", 1)[1].split("/")[0]) for h in headers]  # 1-based, as shown
    assert 41 in kept and 80 in kept and 55 in kept  # first, last, the marker at step 55
    assert len(kept) < len(WINDOW)
    assert data["note"].startswith(f"This page holds {len(kept)} of the 198 steps, those around the "
                                   "timeline markers: 41")
    assert data["note"].endswith("The notebook steps through all of them.")
    pictures = replay(data)
    for s, k in zip(data["steps"], kept, strict=True):
        assert np.array_equal(pictures[s["f"]], rgb(tree.png(k - 1)))


def test_pseudocode_lines_reach_the_player(fig4: SearchTrace) -> None:
    class WithCode(IDBFSExplorer):
        def pseudocode(self) -> tuple[Listing, ...]:
            return (Listing("toy", "A toy", "TOY()", ("for d = 0, 1, …", "  search to depth d")),)

        def pseudocode_lines(self, k: int) -> tuple[int | None, ...]:
            return (1 if k == 0 else 2,)

    (data,) = players(WithCode(fig4).player_html())
    assert data["code"].startswith('<div class="namo-code"><div class="namo-listing" data-listing="toy">')
    assert data["code"].count("<li") == 2 and "namo-current" not in data["code"]  # the script highlights
    assert [s["lines"] for s in data["steps"]] == [[1], [2], [2]]


def test_an_explorer_without_pseudocode_has_an_empty_slot() -> None:
    (data,) = players(PlacementExplorer(fig3_scene()).player_html(steps=[0, 1]))
    assert data["code"] == "" and [s["lines"] for s in data["steps"]] == [[], []]


def test_only_the_switch_adds_the_player_to_the_display(fig4: SearchTrace,
                                                        monkeypatch: pytest.MonkeyPatch) -> None:
    ex = IDBFSExplorer(fig4)
    monkeypatch.delenv(STATIC_PLAYER_ENV, raising=False)
    data = ex._repr_mimebundle_()
    data = data[0] if isinstance(data, tuple) else data
    assert WIDGET_VIEW in data and "image/png" in data and "text/html" not in data
    monkeypatch.setenv(STATIC_PLAYER_ENV, "1")
    data = ex._repr_mimebundle_()
    data = data[0] if isinstance(data, tuple) else data
    assert WIDGET_VIEW in data and "image/png" in data  # a live kernel still shows the widget
    (player,) = players(data["text/html"])
    assert [s["header"] for s in player["steps"]] == [ex.header_text(k) for k in range(3)]


def test_changed_boxes_cover_every_change_and_keep_parts_apart() -> None:
    rng = np.random.default_rng(0)
    for _ in range(20):
        m = np.zeros((40, 120), bool)
        for _ in range(rng.integers(1, 6)):
            y, x = rng.integers(0, 40), rng.integers(0, 120)
            m[y:y + rng.integers(1, 5), x:x + rng.integers(1, 9)] = True
        covered = np.zeros_like(m)
        boxes = changed_boxes(m)
        for x0, y0, x1, y1 in boxes:
            assert 0 <= x0 < x1 <= 120 and 0 <= y0 < y1 <= 40
            covered[y0:y1, x0:x1] = True
        assert not (m & ~covered).any()
        xs = sorted((b[0], b[2]) for b in boxes)
        assert all(b[0] - a[1] >= PATCH_GAP for a, b in zip(xs, xs[1:], strict=False))  # kept apart


def test_a_film_of_pictures_of_other_sizes_starts_again_with_a_key(tree: SearchTreeExplorer) -> None:
    from namo_edu.views import figure_png, idbfs_figure

    small = figure_png(idbfs_figure(tree.trace, 0))
    film = encode_film([tree.png(0), small, tree.png(1)])
    assert [f["key"] for f in film.frames] == [True, True, True]
    assert film.step_frame == [0, 1, 2]
    assert (film.width, film.height) == decode(film.frames[0]["p"][0][2]).size

"""Read an explorer's offline player out of a page: its data, and its pictures replayed.

``replay`` draws the film the way the player's script does (``namo_edu/widgets/_player.py``):
frame i is a key picture, or patches drawn over frame i-1; patches are opaque where the
picture changed and transparent elsewhere. The tests compare what it draws with the PNG
that the widget shows at the same step.
"""

from __future__ import annotations

import base64
import io
import json
import re
from typing import Any

import numpy as np
from PIL import Image

PLAYER_DATA = re.compile(r'<script type="application/json" class="namo-player-data">(.*?)</script>', re.S)
PLAYER = re.compile(r'<div class="namo-player".*?<script type="application/json" class="namo-player-data">'
                    r".*?</script>\s*<script>.*?</script>\s*</div>", re.S)


def players(page: str) -> list[dict[str, Any]]:
    """The data of every player on a page, in page order."""
    return [json.loads(m) for m in PLAYER_DATA.findall(page)]


def player_sizes(page: str) -> list[int]:
    """The size (bytes of UTF-8) of every player on a page: its HTML, data and script."""
    return [len(m.encode("utf-8")) for m in PLAYER.findall(page)]


def decode(uri: str) -> Image.Image:
    """A ``data:image/…;base64,`` URI as a Pillow image."""
    head, b64 = uri.split(",", 1)
    assert head in ("data:image/webp;base64", "data:image/png;base64"), head
    return Image.open(io.BytesIO(base64.b64decode(b64)))


def replay(data: dict[str, Any]) -> list[np.ndarray]:
    """The RGB picture of every frame of a player's film, drawn as the browser draws it."""
    canvas: Image.Image | None = None
    pictures = []
    for frame in data["frames"]:
        if frame["key"]:
            assert len(frame["p"]) == 1 and frame["p"][0][:2] == [0, 0]
            canvas = decode(frame["p"][0][2]).convert("RGBA")
        else:
            assert canvas is not None, "the film does not start with a key picture"
            canvas = canvas.copy()
            for x, y, uri in frame["p"]:
                patch = decode(uri).convert("RGBA")
                canvas.alpha_composite(patch, (x, y))
        pictures.append(np.asarray(canvas.convert("RGB")))
    return pictures


def rgb(png: bytes) -> np.ndarray:
    """A PNG's pixels (RGB)."""
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))

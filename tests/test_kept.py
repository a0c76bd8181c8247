"""Decoded images are kept for the next load of the same bytes, and never served stale (pure, no GL)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from shaderlab.assets import load_cube_faces, load_image
from shaderlab.assets._kept import KeptFiles
from shaderlab.assets._mipmaps import mip_chain
from shaderlab.errors import AssetError


def _png(path: Path, value: int, size: tuple[int, int] = (8, 4)) -> None:
    Image.fromarray(np.full((size[1], size[0], 3), value, np.uint8)).save(path)


def test_the_same_bytes_give_the_same_image_and_new_bytes_a_new_one(tmp_path: Path) -> None:
    path = tmp_path / "t.png"
    _png(path, 10)
    first = load_image(path)
    assert load_image(path) is first and load_image(str(path)) is first
    assert load_image(path, flip=False) is not first  # another layout of the same file
    # Rewritten at once with as many bytes (a modification time could not tell the two apart).
    size = path.stat().st_size
    _png(path, 200)
    assert path.stat().st_size == size
    second = load_image(path)
    assert second is not first and int(second.pixels[0, 0, 0]) == 200 and int(first.pixels[0, 0, 0]) == 10
    # A file turned unreadable is its error again, not the last good image.
    path.write_bytes(b"not a png")
    with pytest.raises(AssetError, match="cannot read image"):
        load_image(path)


def test_a_kept_image_is_read_only_and_keeps_its_mipmap_levels(tmp_path: Path) -> None:
    path = tmp_path / "t.png"
    _png(path, 77, (16, 8))
    image = load_image(path)
    assert not image.pixels.flags.writeable
    levels = image.mip_levels
    want = mip_chain(image.pixels)
    assert levels is not None and want is not None and len(levels) == len(want) == 4
    assert all(np.array_equal(a, b) and not a.flags.writeable for a, b in zip(levels, want))
    assert load_image(path).mip_levels is levels  # made once for every texture of this image
    _png(tmp_path / "odd.png", 1, (6, 4))
    assert load_image(tmp_path / "odd.png").mip_levels is None  # 6 does not halve to 1


def test_cube_faces_share_the_kept_faces(tmp_path: Path) -> None:
    for i, name in enumerate(("posx", "negx", "posy", "negy", "posz", "negz")):
        _png(tmp_path / f"{name}.png", 30 * i, (4, 4))
    a, b = load_cube_faces(tmp_path), load_cube_faces(tmp_path)
    assert all(x is y for x, y in zip(a.faces, b.faces))
    assert [int(f.pixels[0, 0, 0]) for f in a.faces] == [0, 30, 60, 90, 120, 150]


def test_the_store_keeps_small_files_only_and_drops_the_least_recently_used(tmp_path: Path) -> None:
    kept: KeptFiles[str] = KeptFiles(max_bytes=100, max_file_bytes=20)
    made: list[str] = []

    def load(name: str) -> str:
        path = tmp_path / name
        return kept.load(name, str(path), lambda: made.append(name) or path.read_text(), lambda value: 30)

    for name, text in (("a", "aaaa"), ("b", "bbbb"), ("big", "x" * 21)):
        (tmp_path / name).write_text(text)
    assert [load("a"), load("a"), load("big"), load("big")] == ["aaaa", "aaaa", "x" * 21, "x" * 21]
    assert made == ["a", "big", "big"]  # a file over max_file_bytes is made on every load
    load("b")
    (tmp_path / "c").write_text("cccc")
    load("a")  # a used last: b is the least recently used when c comes (3 x 34 bytes > 100)
    load("c")
    made.clear()
    assert [load("a"), load("c"), load("b")] == ["aaaa", "cccc", "bbbb"] and made == ["b"]

    def fail() -> str:
        raise AssetError("broken")

    with pytest.raises(AssetError, match="broken"):
        kept.load("d", str(tmp_path / "a"), fail, len)
    made.clear()
    assert [load("c"), load("b")] == ["cccc", "bbbb"] and made == []  # a failed make drops nothing

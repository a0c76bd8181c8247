"""Mipmaps built on the CPU: the box filter itself (no GL), and the levels on the GPU against the
ones the driver's own glGenerateMipmap makes, level by level, for 2D textures and cube maps."""

from __future__ import annotations

import ctypes

import numpy as np
import pytest

from shaderlab.assets import CubeFaces, ImageData
from shaderlab.assets._mipmaps import mip_chain

RNG = np.random.default_rng(12)


def _mean_rounded(block: np.ndarray) -> np.ndarray:
    """What one texel of the next level holds, written out: the two texels of each row averaged
    (rounding half up), then the two rows' results averaged the same way."""
    top = (block[0, 0].astype(int) + block[0, 1] + 1) // 2
    bottom = (block[1, 0].astype(int) + block[1, 1] + 1) // 2
    return (top + bottom + 1) // 2


def test_each_level_halves_with_a_rounded_box_filter():
    image = RNG.integers(0, 256, (8, 4, 3), dtype=np.uint8)
    levels = mip_chain(image)
    assert levels is not None
    assert [lv.shape for lv in levels] == [(4, 2, 3), (2, 1, 3), (1, 1, 3)]
    for above, level in zip([image, *levels], levels):
        assert level.dtype == np.uint8 and level.flags.c_contiguous
        for y in range(level.shape[0]):
            for x in range(level.shape[1]):
                if above.shape[1] == 1:  # one texel wide: only rows pair up
                    want = (above[2 * y, 0].astype(int) + above[2 * y + 1, 0] + 1) // 2
                else:
                    want = _mean_rounded(above[2 * y:2 * y + 2, 2 * x:2 * x + 2])
                assert (level[y, x] == want).all(), (level.shape, y, x)


def test_flat_colours_stay_flat_and_extremes_do_not_wrap():
    for value in (0, 1, 128, 254, 255):
        levels = mip_chain(np.full((16, 16, 4), value, np.uint8))
        assert levels is not None and all((lv == value).all() for lv in levels)


@pytest.mark.parametrize("shape", [(3, 4, 3), (4, 6, 1), (12, 16, 3), (0, 4, 3)])
def test_sides_that_do_not_halve_to_one_are_left_to_the_driver(shape):
    assert mip_chain(np.zeros(shape, np.uint8)) is None


def test_a_single_texel_has_no_levels_below_it():
    assert mip_chain(np.zeros((1, 1, 3), np.uint8)) == []


# --- on the GPU --------------------------------------------------------------------------------

_FORMATS = {1: 0x1903, 2: 0x8227, 3: 0x1907, 4: 0x1908}


def _read_level(ctx, tex, target: int, level: int, shape: tuple[int, ...]) -> np.ndarray:
    """A level as the GPU holds it (moderngl reads only levels its own build_mipmaps made)."""
    from shaderlab.gl._infolog import context_loader

    load = context_loader(ctx)
    get = ctypes.CFUNCTYPE(None, ctypes.c_uint, ctypes.c_int, ctypes.c_uint, ctypes.c_uint, ctypes.c_void_p)(
        load(b"glGetTexImage"))
    store = ctypes.CFUNCTYPE(None, ctypes.c_uint, ctypes.c_int)(load(b"glPixelStorei"))
    out = np.zeros(shape, np.uint8)  # a level the GPU lacks reads as zeros, never as leftovers
    tex.use(0)
    store(0x0D05, 1)  # GL_PACK_ALIGNMENT
    get(target, level, _FORMATS[shape[2]], 0x1401, out.ctypes.data)
    return out


def _same_as_driver(ctx, ours: np.ndarray, driver: np.ndarray) -> None:
    # llvmpipe (what CI renders with) rounds as the CPU chain does: the levels must be equal. Other
    # drivers pick their own filter (the GL spec names none): within one level of each other there.
    if "llvmpipe" in ctx.info["GL_RENDERER"]:
        np.testing.assert_array_equal(ours, driver)
    else:
        assert np.abs(ours.astype(int) - driver).max() <= 1


@pytest.mark.parametrize("height,width,components", [(64, 64, 3), (32, 8, 4), (4, 16, 1), (8, 2, 2)])
def test_2d_levels_equal_the_drivers(ctx, height, width, components):
    from shaderlab.gl import texture_2d

    pixels = RNG.integers(0, 256, (height, width, components), dtype=np.uint8)
    ours = texture_2d(ctx, ImageData(pixels, "random.png"))
    driver = ctx.texture((width, height), components, pixels.tobytes(), alignment=1)
    driver.build_mipmaps()
    levels = mip_chain(pixels)
    assert levels is not None
    for number, level in enumerate(levels, start=1):
        _same_as_driver(ctx, _read_level(ctx, ours, 0x0DE1, number, level.shape),
                        _read_level(ctx, driver, 0x0DE1, number, level.shape))
    assert ctx.error == "GL_NO_ERROR"


def test_cube_map_levels_equal_the_drivers(ctx):
    from shaderlab.gl import cube_map

    faces = [RNG.integers(0, 256, (16, 16, 3), dtype=np.uint8) for _ in range(6)]
    ours = cube_map(ctx, CubeFaces(tuple(ImageData(f, f"face{i}.png") for i, f in enumerate(faces)), 16, 3))
    driver = ctx.texture_cube((16, 16), 3, b"".join(f.tobytes() for f in faces), alignment=1)
    driver.build_mipmaps()
    for face in range(6):
        for number, level in enumerate(mip_chain(faces[face]) or [], start=1):
            target = 0x8515 + face
            _same_as_driver(ctx, _read_level(ctx, ours, target, number, level.shape),
                            _read_level(ctx, driver, target, number, level.shape))


def test_odd_sided_textures_still_get_the_drivers_mipmaps(ctx):
    from shaderlab.gl import texture_2d

    # 6x3: no exact halving, so the driver builds the chain; a 1x1 level must exist (the texture is
    # complete and samples its colour, not black, under a mipmapped filter).
    pixels = np.full((3, 6, 3), 200, np.uint8)
    tex = texture_2d(ctx, ImageData(pixels, "odd.png"))
    np.testing.assert_array_equal(_read_level(ctx, tex, 0x0DE1, 2, (1, 1, 3)), [[[200, 200, 200]]])

"""Uploading mipmap levels that moderngl cannot: ``glTexImage2D`` for levels 1..n, through ctypes.

moderngl allocates level 0 only and writes to levels ``build_mipmaps`` made; a chain built on the
CPU (:func:`shaderlab.assets._mipmaps.mip_chain`) needs each level defined. The entry points come
from the context's own loader (see :mod:`shaderlab.gl._infolog`), so this runs on any platform;
when they cannot be had, or the driver reports an error, the caller falls back to
``build_mipmaps``. The texture is bound on unit 0 for the upload; every draw binds its textures
again, so no binding the renderer relies on changes.
"""

from __future__ import annotations

import ctypes
from collections.abc import Sequence
from typing import Any

import moderngl
import numpy as np

from shaderlab import _log
from shaderlab.gl._infolog import context_loader

__all__ = ["upload_levels"]

log = _log.get(__name__)

_TEXTURE_2D = 0x0DE1
_CUBE_MAP_POSITIVE_X = 0x8515
_UNSIGNED_BYTE = 0x1401
_UNPACK_ALIGNMENT = 0x0CF5
# Per channel count: moderngl's internal format for uint8 data, and the matching pixel format.
_FORMATS = {1: (0x8229, 0x1903), 2: (0x822B, 0x8227), 3: (0x8051, 0x1907), 4: (0x8058, 0x1908)}
_UNIT = 0  # any unit works: draws bind their own textures again before drawing

_u, _i, _p = ctypes.c_uint, ctypes.c_int, ctypes.c_void_p
_TEX_IMAGE_2D = ctypes.CFUNCTYPE(None, _u, _i, _i, _i, _i, _i, _u, _u, _p)
_PIXEL_STOREI = ctypes.CFUNCTYPE(None, _u, _i)


def upload_levels(ctx: moderngl.Context, tex: moderngl.Texture | moderngl.TextureCube,
                  faces: Sequence[Sequence[np.ndarray]]) -> bool:
    """Define levels 1..n of ``tex`` from ``faces``: one list of levels for a 2D texture, six (in
    +X, -X, +Y, -Y, +Z, -Z order) for a cube map, each level (H, W, C) uint8 C-contiguous with C
    the texture's channels. True when every level went up without a GL error."""
    gl = _gl(ctx)
    if gl is None:
        return False
    tex_image, pixel_store = gl
    internal, fmt = _FORMATS[tex.components]
    cube = isinstance(tex, moderngl.TextureCube)
    _ = ctx.error  # reading it clears an earlier error: the check below is about these calls alone
    tex.use(_UNIT)
    pixel_store(_UNPACK_ALIGNMENT, 1)
    for face, levels in enumerate(faces):
        target = _CUBE_MAP_POSITIVE_X + face if cube else _TEXTURE_2D
        for number, level in enumerate(levels, start=1):
            height, width = level.shape[:2]
            tex_image(target, number, internal, width, height, 0, fmt, _UNSIGNED_BYTE, level.ctypes.data)
    error = ctx.error
    if error != "GL_NO_ERROR":
        log.debug("uploading mipmap levels failed with %s; the driver builds them instead", error)
        return False
    return True


def _gl(ctx: moderngl.Context) -> tuple[Any, Any] | None:
    # Looked up per call, not cached: some platforms' entry points belong to one context (WGL).
    loader = context_loader(ctx)
    tex_image = loader(b"glTexImage2D") if loader else None
    pixel_store = loader(b"glPixelStorei") if loader else None
    if not (tex_image and pixel_store):
        return None
    return _TEX_IMAGE_2D(tex_image), _PIXEL_STOREI(pixel_store)

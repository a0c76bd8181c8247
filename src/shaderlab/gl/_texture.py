"""2D textures and cube maps from decoded images."""

from __future__ import annotations

import moderngl

from shaderlab.assets import CubeFaces, ImageData
from shaderlab.errors import AssetError
from shaderlab.gl._levels import upload_levels

__all__ = ["cube_map", "texture_2d"]

# Grey images keep one or two channels on the GPU; the swizzle makes them sample as grey RGB.
_SWIZZLE = {1: "RRR1", 2: "RRRG"}


def texture_2d(
    ctx: moderngl.Context, image: ImageData, *, mipmaps: bool = True, anisotropy: float = 16.0
) -> moderngl.Texture:
    """Upload ``image`` (rows bottom first, as ``assets.load_image`` gives them) with trilinear
    filtering and anisotropy (clamped to what the driver offers), repeating at the edges."""
    _check_size(ctx, "GL_MAX_TEXTURE_SIZE", image.width, image.height, image.path)
    tex = ctx.texture((image.width, image.height), image.components, image.pixels.tobytes(), alignment=1)
    if image.components in _SWIZZLE:
        tex.swizzle = _SWIZZLE[image.components]
    if mipmaps:
        _build_mipmaps(ctx, tex, [image])
        tex.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
        tex.anisotropy = min(float(anisotropy), float(ctx.max_anisotropy))
    else:
        tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
    tex.repeat_x = tex.repeat_y = True
    return tex


def cube_map(ctx: moderngl.Context, faces: CubeFaces, *, mipmaps: bool = True) -> moderngl.TextureCube:
    """Upload six faces in +X, -X, +Y, -Y, +Z, -Z order, each first image row at t = 0 as the
    OpenGL major-axis table expects (so the faces are not flipped). Seamless filtering is enabled
    on the context when it is created."""
    _check_size(ctx, "GL_MAX_CUBE_MAP_TEXTURE_SIZE", faces.size, faces.size, faces.faces[0].path)
    data = b"".join(face.pixels.tobytes() for face in faces.faces)
    tex = ctx.texture_cube((faces.size, faces.size), faces.components, data, alignment=1)
    if faces.components in _SWIZZLE:
        tex.swizzle = _SWIZZLE[faces.components]
    if mipmaps:
        _build_mipmaps(ctx, tex, list(faces.faces))
        tex.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
    else:
        tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
    return tex


def _build_mipmaps(ctx: moderngl.Context, tex: moderngl.Texture | moderngl.TextureCube,
                   faces: list[ImageData]) -> None:
    """Levels 1..n of ``tex`` from its level-0 ``faces``: built on the CPU where the sides halve
    exactly (:mod:`shaderlab.assets._mipmaps` says why), else, or if the upload fails, by the driver.
    The CPU's levels are kept with each image (``ImageData.mip_levels``): a texture made again from
    the same loaded image (see ``assets.load_image``) reuses them."""
    chains = [face.mip_levels for face in faces]
    if any(chain is None for chain in chains) or not upload_levels(ctx, tex, [c for c in chains if c is not None]):
        tex.build_mipmaps()


def _check_size(ctx: moderngl.Context, limit_name: str, width: int, height: int, path: str) -> None:
    """Past the driver's limit the upload fails without an exception and the texture samples black."""
    limit = int(ctx.info.get(limit_name, 16384))
    if width > limit or height > limit:
        raise AssetError(f"image {path} is {width}x{height} pixels; this OpenGL driver takes textures up to "
                         f"{limit}x{limit}: resize it")

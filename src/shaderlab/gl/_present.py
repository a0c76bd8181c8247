"""Copying a rendered texture to the window, pixel for pixel.

The viewer renders the 3D view offscreen (the same RGBA8 target as headless renders, so F12 saves
exactly what ``shaderlab render`` would) and then presents it. moderngl's ``ctx.screen`` keeps the
size the window had at start, so a blit through it would clip after a resize; drawing one
triangle that fetches texels by window coordinate works at any size.
"""

from __future__ import annotations

import moderngl

__all__ = ["Presenter"]

_VERTEX = """#version 410
void main() {
    // One triangle covering the viewport: (-1,-1), (3,-1), (-1,3).
    vec2 p = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);
    gl_Position = vec4(p, 0.0, 1.0);
}
"""
_FRAGMENT = """#version 410
uniform sampler2D image;
uniform ivec2 origin;  // the image's bottom-left corner in window pixels
uniform vec4 outside;  // the colour around it
out vec4 frag_color;
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy) - origin;
    ivec2 size = textureSize(image, 0);
    bool inside = all(greaterThanEqual(p, ivec2(0))) && all(lessThan(p, size));
    frag_color = inside ? texelFetch(image, p, 0) : outside;
}
"""


class Presenter:
    """Draws a texture into the default framebuffer at its own size, with no filtering, anywhere in it."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self.program = ctx.program(vertex_shader=_VERTEX, fragment_shader=_FRAGMENT)
        self.vao = ctx.vertex_array(self.program, [])
        origin, outside = self.program["origin"], self.program["outside"]
        assert isinstance(origin, moderngl.Uniform) and isinstance(outside, moderngl.Uniform)  # our own shader
        self._origin, self._outside = origin, outside

    def present(self, texture: moderngl.Texture, size: tuple[int, int], at: tuple[int, int] = (0, 0),
                outside: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> None:
        """Fill the window (``size`` pixels) with ``texture`` at its own size, its top-left corner
        at ``at`` (window pixels from the top left), and ``outside`` colour around it."""
        ctx = self.ctx
        ctx.screen.use()
        ctx.viewport = (0, 0, size[0], size[1])  # after use(): use() applies the stale screen size
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE | moderngl.BLEND)
        self._origin.value = (at[0], size[1] - at[1] - texture.height)
        self._outside.value = (*outside, 1.0)
        texture.use(0)
        self.vao.render(moderngl.TRIANGLES, vertices=3)

    def release(self) -> None:
        self.vao.release()
        self.program.release()

"""One headless context kept for many renders: the object a script or a notebook holds.

``render_image`` without a context makes a context, compiles every program, uploads every mesh and
texture, draws once and throws it all away. A :class:`Session` keeps its context and, per scene, the
:class:`~shaderlab.render.Renderer` that holds those GPU objects, so the next render of the same
scene (edited or not: nodes, uniforms and transforms may change between renders) only draws.
Each call makes the session's context current in the calling thread for its duration, so a
session can be used from any thread one call at a time (a notebook's kernel, a worker). After a
call no context is current in that thread (moderngl's ``with ctx:`` ends with none current, not
with the one before): code that also draws with a context of its own makes it current again with
``with ctx:``, and shaderlab says so (ContextError) if it does not, rather than drawing into the
wrong context.

The result of a render shows itself in Jupyter (``_repr_png_``) and saves itself as a PNG::

    with shaderlab.Session() as session:
        scene = session.scene("default")
        for angle in range(0, 360, 30):
            scene.nodes[0].rotate = (0.0, float(angle), 0.0)
            session.render(scene, size=(320, 180)).save(f"turn_{angle:03d}.png")
"""

from __future__ import annotations

import io
import os
import weakref
from pathlib import Path
from typing import Any

import moderngl
import numpy as np
from numpy.typing import NDArray
from PIL import Image

from shaderlab.clock import inputs_at
from shaderlab.errors import ShaderlabError
from shaderlab.gl import create_headless_context, describe_context
from shaderlab.gl._lifetime import Releasable
from shaderlab.render._headless import Offscreen, save_png
from shaderlab.render._renderer import Renderer
from shaderlab.render._semantics import FrameInputs
from shaderlab.scene import Camera, Scene, load_scene
from shaderlab.scene._build import check_scene

__all__ = ["RenderResult", "Session"]


class RenderResult:
    """The pixels of one render: (H, W, 3) uint8 RGB, top row first; shown as a PNG in Jupyter."""

    def __init__(self, pixels: NDArray[np.uint8]) -> None:
        self.pixels = pixels

    @property
    def size(self) -> tuple[int, int]:
        """(width, height) in pixels."""
        return int(self.pixels.shape[1]), int(self.pixels.shape[0])

    def __array__(self, dtype: np.dtype[Any] | None = None, copy: bool | None = None) -> NDArray[Any]:
        return self.pixels if dtype is None else self.pixels.astype(dtype)

    def image(self) -> Image.Image:
        return Image.fromarray(self.pixels)

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the PNG to ``path`` (whole or not at all); returns the path."""
        return save_png(self.pixels, path)

    def _repr_png_(self) -> bytes:
        buffer = io.BytesIO()
        self.image().save(buffer, format="PNG")
        return buffer.getvalue()

    def __repr__(self) -> str:
        return f"<RenderResult {self.size[0]}x{self.size[1]}>"


class Session(Releasable):
    """A headless OpenGL context of its own, and a renderer per scene it has drawn.

    ``backend`` is as for :func:`~shaderlab.gl.create_headless_context` (None: the platform's
    choice). ``strict=False`` draws a program that does not compile with the fallback program
    instead of raising. Release it with ``release()`` or use it as a context manager.
    """

    def __init__(self, *, backend: str | None = None, strict: bool = True) -> None:
        self.ctx: moderngl.Context | None = create_headless_context(backend=backend)
        self.strict = strict
        self._renderers: dict[int, tuple[weakref.ref[Scene], Renderer]] = {}
        self._targets: dict[tuple[int, int], Offscreen] = {}

    def __repr__(self) -> str:
        state = "released" if self.ctx is None else describe_context(self.ctx)
        return f"<shaderlab.Session {state}, {len(self._renderers)} scene(s)>"

    def _context(self) -> moderngl.Context:
        if self.ctx is None:
            raise ShaderlabError("this Session was released; make a new one")
        return self.ctx

    def scene(self, source: str | os.PathLike[str]) -> Scene:
        """:func:`~shaderlab.scene.load_scene`, for symmetry: a scene file or built-in name."""
        return load_scene(source)

    def renderer(self, scene: Scene) -> Renderer:
        """The renderer kept for ``scene`` (made on first use: programs compile here and raise)."""
        ctx = self._context()
        kept = self._renderers.get(id(scene))
        if kept is not None and kept[0]() is scene:
            return kept[1]
        check_scene(scene)  # a scene built or edited in code gets every check a scene file gets
        with ctx:
            renderer = Renderer(ctx, scene, strict=self.strict)
        key = id(scene)

        def gone(_ref: weakref.ref[Scene]) -> None:  # the scene was garbage-collected: free its GPU objects
            self._drop(key)

        self._renderers[key] = (weakref.ref(scene, gone), renderer)
        return renderer

    def _drop(self, key: int) -> None:
        kept = self._renderers.pop(key, None)
        if kept is not None and self.ctx is not None:
            with self.ctx:
                kept[1].release()

    def forget(self, scene: Scene) -> None:
        """Release the GPU objects kept for ``scene`` (its next render makes them again)."""
        self._drop(id(scene))

    def reload(self, scene: Scene) -> None:
        """Recompile ``scene``'s programs from their files (after editing a shader)."""
        renderer = self.renderer(scene)
        with self._context():
            renderer.reload()

    def render(self, scene: Scene | str | os.PathLike[str], *, size: tuple[int, int] | None = None,
               camera: Camera | None = None, at: float = 0.0, inputs: FrameInputs | None = None) -> RenderResult:
        """Draw ``scene`` (a Scene, a scene file or a built-in name) at ``size`` (default: the
        scene's), seen by ``camera`` (default: the scene's), at ``at`` seconds of the clock (or
        with explicit ``inputs``)."""
        if not isinstance(scene, Scene):
            scene = load_scene(scene)
        renderer = self.renderer(scene)
        ctx = self._context()
        wanted = size or scene.render.size
        with ctx:
            target = self._targets.get((int(wanted[0]), int(wanted[1])))
            if target is None:
                target = Offscreen(ctx, wanted)
                self._targets[target.size] = target
            renderer.draw(target.framebuffer, camera, inputs=inputs if inputs is not None else inputs_at(at))
            return RenderResult(target.read())

    def release(self) -> None:
        if self.ctx is None:
            return
        with self.ctx:
            for _, renderer in self._renderers.values():
                renderer.release()
            for target in self._targets.values():
                target.release()
        self._renderers.clear()
        self._targets.clear()
        self.ctx.release()
        self.ctx = None

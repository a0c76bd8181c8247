"""Rendering: a Scene drawn into a framebuffer, on a window or headless."""

from __future__ import annotations

from shaderlab.render._headless import Offscreen, read_pixels, render_image, render_to_png, save_png
from shaderlab.render._renderer import FrameStats, Renderer
from shaderlab.render._semantics import FrameInputs
from shaderlab.render._session import RenderResult, Session

__all__ = ["FrameInputs", "FrameStats", "Offscreen", "RenderResult", "Renderer", "Session", "read_pixels", "render_image",
           "render_to_png", "save_png"]

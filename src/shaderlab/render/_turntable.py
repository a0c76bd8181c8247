"""Turntables and frame sequences: a scene rendered N times while the camera orbits or time runs.

- Orbit: frame ``i`` of ``N`` sees the scene from the camera rotated by ``360 * i / N`` degrees
  about its ``up`` axis through its ``target`` (right-handed: counter-clockwise seen from above),
  one full turn over the sequence, so a looping GIF has no seam. The light stays where the scene
  puts it.
- Time: frame ``i`` is drawn at ``start + i / fps`` seconds of the one clock
  (:func:`shaderlab.clock.inputs_at`; ``i / fps`` with 30 fps by default, one frame of a 30 fps
  video: :data:`DEFAULT_TIME_STEP`), so every time uniform of the conventions table (``time``, ``u_time``,
  ``iTime``, ``iFrame``...) animates, and frame ``i`` equals ``render --at i/FPS``.

Both can run together. Frame 0 is the scene as a plain render at ``start`` shows it (angle 0). Frames
are written as a GIF (streamed, frame by frame), an MP4 (by the ffmpeg of imageio-ffmpeg, the ``video``
extra; :mod:`shaderlab.render._mp4` checks how it ended) or as ``frame_0000.png``... in a folder, each file whole or not at all.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Iterator
from dataclasses import replace
from pathlib import Path
from typing import Literal

import moderngl
import numpy as np
from numpy.typing import NDArray

from shaderlab import _log
from shaderlab._atomic import atomic_file, atomic_path
from shaderlab.clock import inputs_at
from shaderlab.errors import ShaderlabError, cannot_write, what_is
from shaderlab.gl import create_headless_context
from shaderlab.render._gif import GifStream, gif_duration_ms
from shaderlab.render._headless import Offscreen, save_png
from shaderlab.render._mp4 import Mp4Stream, ffmpeg_exe
from shaderlab.render._renderer import Renderer
from shaderlab.scene import Camera, Scene

__all__ = [
    "DEFAULT_TIME_STEP",
    "FrameFormat",
    "frame_format",
    "frame_name",
    "orbit_camera",
    "render_frames",
    "write_frames",
]

log = _log.get(__name__)

#: Seconds the clock advances per frame unless told otherwise: one frame at 30 fps.
DEFAULT_TIME_STEP = 1.0 / 30.0

FrameFormat = Literal["gif", "mp4", "folder"]


def orbit_camera(camera: Camera, degrees: float) -> Camera:
    """A copy of ``camera`` moved ``degrees`` about its up axis through its target (right-handed).

    The distance to the target, the height along up and the up vector itself stay as they were.
    """
    up = np.asarray(camera.up, dtype=np.float64)
    length = float(np.linalg.norm(up))
    if length == 0.0:
        raise ShaderlabError("cannot orbit: the camera's up vector is zero; set [camera] up, e.g. [0.0, 1.0, 0.0]")
    k = up / length
    target = np.asarray(camera.target, dtype=np.float64)
    v = np.asarray(camera.position, dtype=np.float64) - target
    a = math.radians(degrees)
    # Rodrigues' rotation of v about the unit axis k.
    rotated = v * math.cos(a) + np.cross(k, v) * math.sin(a) + k * float(k @ v) * (1.0 - math.cos(a))
    x, y, z = (float(c) for c in target + rotated)
    return replace(camera, position=(x, y, z))


def render_frames(
    scene: Scene,
    frames: int,
    *,
    orbit: bool = True,
    time: bool = False,
    fps: float = 1.0 / DEFAULT_TIME_STEP,
    start: float = 0.0,
    size: tuple[int, int] | None = None,
    ctx: moderngl.Context | None = None,
) -> Iterator[NDArray[np.uint8]]:
    """Render ``frames`` pictures of ``scene``, each (H, W, 3) uint8 top row first, one at a time.

    ``orbit`` turns the camera once around over the sequence; with ``time`` frame ``i`` is at
    ``start + i / fps`` seconds (without it every frame is at ``start``). ``size``
    defaults to the scene's. Without ``ctx`` a headless context is made for the sequence.
    """
    if frames < 1:
        raise ShaderlabError(f"a frame sequence needs at least 1 frame, got {frames}")
    if not (fps > 0.0 and math.isfinite(fps)):
        raise ShaderlabError(f"frames per second must be a positive number, got {fps}")
    if not math.isfinite(start):
        raise ShaderlabError(f"the start time must be a finite number of seconds, got {start}")
    own = ctx is None
    context = create_headless_context() if ctx is None else ctx
    renderer: Renderer | None = None
    target: Offscreen | None = None
    try:
        renderer = Renderer(context, scene)
        target = Offscreen(context, size or scene.render.size)
        for i in range(frames):
            camera = orbit_camera(scene.camera, 360.0 * i / frames) if orbit else scene.camera
            # start + i / fps, not a running sum: frame i is exactly the frame ``--at`` that time.
            inputs = inputs_at(start + i / fps if time else start, fps)
            renderer.draw(target.framebuffer, camera, inputs=inputs)
            yield target.read()
    finally:
        if target is not None:
            target.release()
        if renderer is not None:
            renderer.release()
        if own:
            context.release()


def frame_format(out: Path) -> FrameFormat:
    """What ``out`` asks for: ``.gif``, ``.mp4``, or a folder (no extension, or an existing folder)."""
    suffix = out.suffix.lower()
    if os.path.isdir(out) or suffix == "":  # os.path: no exception for a name too long or holding a NUL
        return "folder"
    if suffix in (".gif", ".mp4"):
        return "gif" if suffix == ".gif" else "mp4"
    raise ShaderlabError(
        f"output {out}: frames go to a .gif, an .mp4 or a folder (frame_0000.png...); got '{out.suffix}' "
        f"(for one picture, leave out --orbit/--time/--frames)"
    )


def frame_name(index: int, count: int) -> str:
    """``frame_0000.png``: zero-padded to 4 digits, more when the sequence is longer."""
    return f"frame_{index:0{max(4, len(str(count - 1)))}d}.png"


def write_frames(frames: Iterable[NDArray[np.uint8]], out: Path, *, count: int, fps: float = 30.0) -> list[Path]:
    """Write ``count`` frames to ``out`` (see :func:`frame_format`); returns the files written.

    GIFs loop forever with ``1000 / fps`` ms per frame (GIF keeps hundredths of a second) and are
    written frame by frame (:class:`~shaderlab.render._gif.GifStream`), so a long sequence needs
    the memory of one frame. MP4 is H.264 at ``fps``, yuv420p for players' sake, so an odd width or
    height is padded by repeating the last column or row. A GIF or MP4 is written to a temporary
    file beside ``out`` and renamed over it when complete, and each frame of a folder is written
    the same way (:mod:`shaderlab._atomic`): Ctrl-C, SIGTERM, a full disk (even one that fills as
    ffmpeg writes the MP4's trailer) or a failing encoder leave any earlier file whole and no partial
    one. Raises ShaderlabError naming the extra to install when imageio-ffmpeg is missing, and for a
    frame rate a GIF cannot hold.
    """
    kind = frame_format(out)
    if kind == "folder":
        return _write_folder(frames, out, count)
    if kind == "gif":
        duration = gif_duration_ms(fps)  # before any frame is rendered
        with atomic_file(out) as fh:
            stream = GifStream(fh, duration)
            for frame in frames:
                stream.add(frame)
            stream.close()
        return [out]
    exe = ffmpeg_exe()  # a missing extra is said before any frame is rendered
    with atomic_path(out) as temporary:
        video = Mp4Stream(temporary, fps, name=out, exe=exe)
        try:
            for frame in frames:
                video.add(frame)
            video.close()  # ffmpeg's exit status and messages checked before the rename
        finally:
            video.kill()  # Ctrl-C, SIGTERM, an error: ffmpeg goes with the temporary file
    return [out]


def _write_folder(frames: Iterable[NDArray[np.uint8]], out: Path, count: int) -> list[Path]:
    if os.path.exists(out) and not os.path.isdir(out):
        what = what_is(out)
        raise ShaderlabError(f"output {out} is {what}; give a folder for frame_0000.png...")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except (OSError, ValueError) as exc:
        raise cannot_write(out / frame_name(0, count), exc) from None
    written = []
    for i, frame in enumerate(frames):
        written.append(save_png(frame, out / frame_name(i, count)))  # each frame whole, or not there
    stale = sorted(p.name for p in out.glob("frame_*.png") if p not in written)
    if stale:
        log.warning("%s also holds %d frame file(s) from an earlier run (%s...); they were left alone",
                    out, len(stale), stale[0])
    return written

"""The viewer's camera, as in the course: fly with the mouse and WASD, or orbit the target.

Pure: it turns input (keys held, mouse motion, wheel) and elapsed time into a ``scene.Camera``;
the window code only reports input. Angles are radians, distances world units, time seconds.

As the course framework's FPS camera (CG_Labs ``FPSCamera``, with the assignments' settings):
3 units per second, 0.003 radians per pixel of mouse motion, Shift x4 and Ctrl x0.25, W/S along
the view, A/D along the view's right, Q/E along the view's up. Motion follows the true elapsed
time of each frame, so holding W for two seconds goes as far at 5 frames per second as at 60.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from shaderlab.scene import Camera

__all__ = ["MAX_STEP", "CameraController", "MoveInput"]

_MAX_PITCH = math.radians(89.0)  # stay off the poles: looking straight up makes yaw meaningless
# The longest step one frame may take: a frame slower than this (a stall of several seconds, while
# a key's release went unseen) moves as if it had lasted this long. 1 fps still moves truly.
MAX_STEP = 1.0


@dataclass
class MoveInput:
    """What the user holds this frame. ``forward`` etc. are -1, 0 or +1 (W/S, D/A, E/Q)."""

    forward: float = 0.0
    right: float = 0.0
    up: float = 0.0
    fast: bool = False  # Shift: x4 (as in the course's FPSCamera)
    slow: bool = False  # Ctrl: x0.25
    look: tuple[float, float] = (0.0, 0.0)  # mouse motion while dragging, in window pixels
    wheel: float = 0.0  # scroll steps, positive away from the user


@dataclass
class CameraController:
    """Fly (default) or orbit camera starting from, and resettable to, ``home``.

    Fly: dragging turns the view (yaw about the scene's up, pitch clamped below 89 degrees), keys
    move along the view. Orbit: dragging or A/D and Q/E turn the camera about ``target`` (keys at
    ``speed`` units per second along the circle), W/S and the wheel dolly towards it and away
    (the wheel 10% a step); the target stays.
    """

    home: Camera
    speed: float = 3.0  # world units per second at normal speed (the course's 3 m/s)
    sensitivity: float = 0.003  # radians per window pixel (the course's 0.003)
    orbit: bool = False
    position: np.ndarray = field(init=False)
    target_distance: float = field(init=False)
    yaw: float = field(init=False)
    pitch: float = field(init=False)
    _up: np.ndarray = field(init=False)
    _basis: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        """Back to the scene's camera."""
        up = np.asarray(self.home.up, dtype=np.float64)
        self._up = up / np.linalg.norm(up)
        # A right-handed frame with the scene's up as y, so yaw and pitch mean the usual thing.
        ref = np.array([0.0, 0.0, -1.0]) if abs(self._up[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
        x = np.cross(ref, self._up)
        x /= np.linalg.norm(x)
        z = np.cross(x, self._up)
        # Rows: right, up, back; at yaw 0 and pitch 0 the camera looks along -back.
        self._basis = np.stack([x, self._up, z])
        self.position = np.asarray(self.home.position, dtype=np.float64).copy()
        view = np.asarray(self.home.target, dtype=np.float64) - self.position
        self.target_distance = float(np.linalg.norm(view)) or 1.0
        local = self._basis @ (view / self.target_distance)
        self.pitch = float(np.clip(math.asin(np.clip(local[1], -1.0, 1.0)), -_MAX_PITCH, _MAX_PITCH))
        self.yaw = math.atan2(local[0], -local[2])

    @property
    def forward(self) -> np.ndarray:
        """Unit view direction in world space."""
        cp = math.cos(self.pitch)
        local = np.array([math.sin(self.yaw) * cp, math.sin(self.pitch), -math.cos(self.yaw) * cp])
        out: np.ndarray = self._basis.T @ local
        return out

    @property
    def right(self) -> np.ndarray:
        r = np.cross(self.forward, self._up)
        out: np.ndarray = r / np.linalg.norm(r)
        return out

    @property
    def target(self) -> np.ndarray:
        out: np.ndarray = self.position + self.forward * self.target_distance
        return out

    @property
    def view_up(self) -> np.ndarray:
        """The view's up (perpendicular to forward and right)."""
        return np.cross(self.right, self.forward)

    def update(self, dt: float, move: MoveInput) -> None:
        """Advance by ``dt`` seconds (at most ``MAX_STEP``) of ``move``."""
        dt = min(max(dt, 0.0), MAX_STEP)
        dx, dy = move.look
        # One modifier at a time, Ctrl's first, as the course framework's camera tests them.
        step = self.speed * dt * (0.25 if move.slow else 4.0 if move.fast else 1.0)
        if self.orbit:
            centre = self.target
            # Keys orbit at `step` along the circle: an angle of step / distance.
            angle = step / max(self.target_distance, 1e-6)
            self.yaw += dx * self.sensitivity + move.right * angle
            self.pitch = float(np.clip(self.pitch - dy * self.sensitivity - move.up * angle, -_MAX_PITCH, _MAX_PITCH))
            if move.wheel:
                self.target_distance = max(1e-3, self.target_distance * 0.9 ** move.wheel)
            if move.forward:
                self.target_distance = max(1e-3, self.target_distance - move.forward * step)
            self.position = centre - self.forward * self.target_distance
            return
        self.yaw += dx * self.sensitivity
        self.pitch = float(np.clip(self.pitch - dy * self.sensitivity, -_MAX_PITCH, _MAX_PITCH))
        if move.wheel:
            self.position = self.position + self.forward * move.wheel * 0.1 * self.target_distance
        if move.forward or move.right or move.up:
            self.position = self.position + step * (
                move.forward * self.forward + move.right * self.right + move.up * self.view_up
            )

    def camera(self) -> Camera:
        """The scene camera this controller describes now (fov, near, far from ``home``)."""
        return replace(
            self.home,
            position=tuple(float(v) for v in self.position),  # type: ignore[arg-type]
            target=tuple(float(v) for v in self.target),  # type: ignore[arg-type]
            up=tuple(float(v) for v in self._up),  # type: ignore[arg-type]
        )

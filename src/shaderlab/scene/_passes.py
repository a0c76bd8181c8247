"""Render passes: what a scene draws before (and into) its final image, as plain data, and the
pass graph checked and resolved without GL.

A scene's ``passes`` run in the order written, every frame. Each pass draws into its ``target``
(None: the final image) either the scene's nodes (``draw = "scene"``, all of them, or the ``nodes``
named and the nodes of the ``tags`` given, each with its own program or the pass's ``program``) or one full-screen triangle with the
pass's ``program`` (``draw = "fullscreen"``). A pass's outputs are textures named after it, which
later passes bind by sampler name (``textures = { u_scene = "scene" }``):

========================  ==================================================================
``NAME``                  colour attachment 0 of pass NAME, as this frame drew it
``NAME.1`` .. ``NAME.7``  the other colour attachments (``count`` > 1: multiple render targets)
``NAME.depth``            its depth texture (``depth = true``), read through a ``sampler2D``
``NAME.previous``         as the frame before drew it (also ``NAME.1.previous``...)
========================  ==================================================================

A pass that reads its own output reads the previous frame's (feedback); such a target, and any
read with ``.previous``, is kept twice and the two are swapped each frame (ping-pong). Reading a
pass that runs later in the frame without ``.previous`` is an error (the texture is not drawn yet;
when the later pass also reads this one, a cycle). When no pass draws the final image, the last
pass's first colour texture is copied into it.

:func:`plan_passes` checks a scene's passes against its nodes, programs and textures and returns
what the GL runner (``render._passes``) needs: per pass, each sampler's source. Problems are
:class:`PassProblem` (a plain text and the pass and key it is about); the scene parser adds the
file and line, code-built scenes get the scene's name.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

from shaderlab._close import close_matches

# As the scene model's (``_model`` names this module's PassSpec, so this one imports nothing of it).
BlendMode = Literal["none", "alpha", "additive"]

__all__ = [
    "DRAWS",
    "FORMATS",
    "LightView",
    "MAX_ATTACHMENTS",
    "PassPlan",
    "PassProblem",
    "PassSource",
    "PassSpec",
    "PassTarget",
    "PassUse",
    "PointView",
    "PlannedPass",
    "TARGET_FILTERS",
    "TARGET_WRAPS",
    "parse_reference",
    "pass_uses",
    "plan_passes",
]

#: Colour formats of a pass's textures: 8 bits per channel, or 16- or 32-bit floats.
FORMATS = ("rgba8", "rgba16f", "rgba32f")
#: What a pass draws.
DRAWS = ("scene", "fullscreen")
TARGET_FILTERS = ("linear", "nearest")
TARGET_WRAPS = ("clamp", "repeat")
#: Colour attachments one target may have (OpenGL 4.1 guarantees 8 draw buffers).
MAX_ATTACHMENTS = 8
# A reference's suffixes.
_DEPTH = "depth"
_PREVIOUS = "previous"


@dataclass(frozen=True)
class PassTarget:
    """The textures a pass draws into: ``count`` colour textures of ``format`` (0: depth only)
    and, with ``depth``, a depth texture; ``size`` (width, height) pixels, None for the final
    image's size. ``filter`` and ``wrap`` are how later passes sample them."""

    size: tuple[int, int] | None = None
    format: str = "rgba8"
    count: int = 1
    depth: bool = True
    filter: str = "linear"
    wrap: str = "clamp"
    cube: bool = False  # a cube map (``size`` square, one colour texture), its six faces drawn from a point


@dataclass(frozen=True)
class PointView:
    """A cube target's six faces drawn from ``position`` (world), 90 degrees each, from ``near``
    to ``far``: an environment map seen from there."""

    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    near: float = 0.1
    far: float = 100.0


@dataclass(frozen=True)
class LightView:
    """A pass drawn from the light's position looking where it shines (a shadow map): a
    perspective of ``fov_y`` degrees from ``near`` to ``far``, the target's aspect ratio."""

    fov_y: float = 90.0
    near: float = 0.1
    far: float = 100.0


@dataclass(frozen=True)
class PassSpec:
    """One pass: see the module docstring. ``textures`` are (sampler, reference) pairs;
    ``uniforms`` are set on a full-screen pass's triangle, or on every node a scene pass draws
(a node's own uniforms win); ``camera`` None is the scene's (or the viewer's), a
:class:`LightView` the light's;
    ``clear`` is an RGBA colour, None for the scene's background, or ``False`` to keep what the
    target holds; ``depth_test`` and ``blend`` are the pass's draw state (blend for full-screen
    passes: scene nodes blend as each says)."""

    name: str
    target: PassTarget | None = None
    draw: Literal["scene", "fullscreen"] = "scene"
    nodes: tuple[str, ...] = ()
    tags: tuple[str, ...] = ()
    program: str | None = None
    textures: tuple[tuple[str, str], ...] = ()
    uniforms: tuple[tuple[str, Any], ...] = ()  # (name, UniformValue)
    clear: tuple[float, float, float, float] | None | Literal[False] = None
    depth_test: bool = True
    blend: BlendMode = "none"
    camera: LightView | PointView | None = None


@dataclass(frozen=True)
class PassSource:
    """Where a sampler's texture comes from: a scene texture (``texture``), or pass number
    ``pass_index``'s colour ``attachment`` (-1: its depth), this frame's or (``previous``) the
    frame before's."""

    texture: str | None = None
    pass_index: int = -1
    attachment: int = 0
    previous: bool = False


@dataclass(frozen=True)
class PlannedPass:
    spec: PassSpec
    sources: tuple[tuple[str, PassSource], ...]  # (sampler, source), as ``spec.textures``


@dataclass(frozen=True)
class PassPlan:
    """The passes in order with their samplers resolved; ``double`` holds the indexes of the
    passes whose target is kept twice (read in the frame after it is drawn)."""

    passes: tuple[PlannedPass, ...] = ()
    double: frozenset[int] = frozenset()
    names: dict[str, int] = field(default_factory=dict)


class PassProblem(Exception):
    """A mistake in the passes: ``text``, about pass ``index`` (-1: none) and its ``key``."""

    def __init__(self, text: str, index: int = -1, key: str = "") -> None:
        super().__init__(text)
        self.text = text
        self.index = index
        self.key = key


def parse_reference(text: str) -> tuple[str, int, bool]:
    """``NAME[.N|.depth][.previous]`` as (name, attachment (-1: depth), previous)."""
    name, attachment, previous = text, 0, False
    if name.endswith("." + _PREVIOUS):
        name, previous = name[: -len(_PREVIOUS) - 1], True
    head, dot, tail = name.rpartition(".")
    if dot and head:
        if tail == _DEPTH:
            name, attachment = head, -1
        elif tail.isdigit():
            name, attachment = head, int(tail)
    return name, attachment, previous


def _close(word: str, options: Sequence[str]) -> str:
    found = close_matches(word, list(options), n=1, cutoff=0.6)
    return f" (did you mean '{found[0]}'?)" if found else ""


def plan_passes(passes: Sequence[PassSpec], *, textures: Sequence[str], nodes: Sequence[str],
                programs: Sequence[str], tags: Sequence[str] = ()) -> PassPlan:
    """Check ``passes`` against the scene's texture, node, program and node tag names; raises PassProblem."""
    names: dict[str, int] = {}
    for i, spec in enumerate(passes):
        if not spec.name:
            raise PassProblem("a pass needs a name (its output textures are called by it)", i, "name")
        if spec.name in names:
            raise PassProblem(f"another pass is called '{spec.name}' (pass {names[spec.name] + 1}); give each pass "
                              "its own name", i, "name")
        if spec.name in textures:
            raise PassProblem(f"'{spec.name}' is also a texture of the scene; a pass's outputs are textures by its "
                              "name, so give the pass another name", i, "name")
        names[spec.name] = i
    planned: list[PlannedPass] = []
    double: set[int] = set()
    for i, spec in enumerate(passes):
        if spec.draw == "fullscreen" and spec.program is None:
            raise PassProblem('a full-screen pass needs a program, e.g. program = "blur"', i, "program")
        if spec.program is not None and spec.program not in programs:
            raise PassProblem(f"program '{spec.program}' is not defined{_close(spec.program, programs)}; known "
                              f"programs: {', '.join(sorted(programs))}", i, "program")
        if spec.draw == "fullscreen" and spec.nodes:
            raise PassProblem("a full-screen pass draws its program on one triangle, not nodes; leave nodes out, "
                              'or draw = "scene"', i, "nodes")
        for node in spec.nodes:
            if node not in nodes:
                raise PassProblem(f"nodes: no node named '{node}'{_close(node, nodes)}; nodes: "
                                  f"{', '.join(nodes) or 'none'}", i, "nodes")
        if spec.draw == "fullscreen" and spec.tags:
            raise PassProblem("a full-screen pass draws its program on one triangle, not nodes; leave tags out, "
                              'or draw = "scene"', i, "tags")
        for tag in spec.tags:
            if tag not in tags:
                known = ", ".join(sorted(set(tags))) or 'none (give nodes tags = ["NAME"])'
                raise PassProblem(f"tags: no node has the tag '{tag}'{_close(tag, tags)}; tags: {known}", i, "tags")
        target = spec.target
        if target is not None and target.cube and (target.count != 1 or target.size is None
                                                   or target.size[0] != target.size[1]):
            raise PassProblem("a cube target has one colour texture (count = 1) and square faces: give "
                              "size = [N, N]", i, "target")
        if (target is None or not target.cube) and isinstance(spec.camera, PointView):
            raise PassProblem('camera = { from = "point" } draws the six faces of a cube target: give the pass '
                              'target = { cube = true, size = [N, N] }, or camera = "light"', i, "camera")
        if target is not None and target.cube and isinstance(spec.camera, LightView):
            raise PassProblem('a cube target is drawn from a point: camera = { from = "point", position = [x, y, z] }',
                              i, "camera")
        if spec.target is not None and spec.target.count == 0 and not spec.target.depth:
            raise PassProblem("target has no colour textures (count = 0) and no depth: it would draw nothing; "
                              "give count >= 1 or depth = true", i, "target")
        sources: list[tuple[str, PassSource]] = []
        for sampler, ref in spec.textures:
            sources.append((sampler, _resolve(passes, names, i, sampler, ref, textures, double)))
        planned.append(PlannedPass(spec, tuple(sources)))
    return PassPlan(tuple(planned), frozenset(double), names)


def _resolve(passes: Sequence[PassSpec], names: dict[str, int], i: int, sampler: str, ref: str,
             textures: Sequence[str], double: set[int]) -> PassSource:
    spec = passes[i]
    key = f"textures.{sampler}"
    if ref in textures:
        return PassSource(texture=ref)
    name, attachment, previous = parse_reference(ref)
    j = names.get(name)
    if j is None:
        known = [*names, *textures]
        raise PassProblem(f"'{ref}' is neither a pass nor a texture of the scene{_close(name, known)}; passes: "
                          f"{', '.join(names) or 'none'}; textures: {', '.join(textures) or 'none'}", i, key)
    other = passes[j]
    target = other.target
    if target is None:
        raise PassProblem(f"'{ref}': pass '{name}' draws the final image, which no pass can read; give pass "
                          f"'{name}' a target (target = {{ format = \"rgba8\" }}) and let a later pass draw the final "
                          "image", i, key)
    if attachment == -1 and target.cube:
        raise PassProblem(f"'{ref}': pass '{name}' draws a cube map, whose depth is not kept; read '{name}'", i, key)
    if attachment == -1 and not target.depth:
        raise PassProblem(f"'{ref}': pass '{name}' has no depth texture; give its target depth = true", i, key)
    if attachment >= 0 and target.count == 0:
        raise PassProblem(f"'{ref}' reads a depth target as colour: pass '{name}' draws depth only (count = 0); "
                          f"read '{name}.depth'", i, key)
    if attachment >= target.count:
        have = ", ".join([name, *(f"{name}.{k}" for k in range(1, target.count))])
        raise PassProblem(f"'{ref}': pass '{name}' draws {target.count} colour texture"
                          f"{'s' if target.count != 1 else ''} ({have}); raise its count or read one of those", i, key)
    if j > i and not previous:
        back = next((s for s, r in other.textures if parse_reference(r)[0] == spec.name
                     and not parse_reference(r)[2]), None)
        if back is not None:
            raise PassProblem(f"'{ref}' makes a cycle: pass '{spec.name}' reads '{name}', and pass '{name}' (later) "
                              f"reads '{spec.name}' (its {back}); one of them must read the other's previous frame "
                              f"('{name}.previous')", i, key)
        raise PassProblem(f"'{ref}': no earlier pass writes it (pass '{name}' runs later in the frame); move pass "
                          f"'{name}' before pass '{spec.name}', or read '{ref}.previous' for the frame before", i, key)
    if j == i or previous:
        double.add(j)
        previous = True
    return PassSource(pass_index=j, attachment=attachment, previous=previous)


@dataclass(frozen=True)
class PassUse:
    """A pass as one more user of ``program``, for the checks of what sets a program's uniforms:
    ``label`` names it (``"post (pass)"``), ``textures`` (sampler, reference) it binds, ``uniforms``
    the names it sets."""

    program: str
    label: str
    textures: tuple[tuple[str, str], ...]
    uniforms: frozenset[str]
    cubes: frozenset[str] = frozenset()  # the samplers bound to a cube target


def pass_uses(passes: Sequence[PassSpec], node_programs: Sequence[str]) -> list[PassUse]:
    """Which programs ``passes`` draw with and what they bind and set: a full-screen pass its
    program; a scene pass its program override, else every program of ``node_programs`` (the
    programs its nodes draw with: a pass binds samplers for all of them). A pass drawn from the
    light sets ``<name>_world_to_clip`` for itself and every later pass."""
    out: list[PassUse] = []
    views: set[str] = set()  # the matrices of the light views drawn so far
    cube_passes = {spec.name for spec in passes if spec.target is not None and spec.target.cube}
    for spec in passes:
        label = f"{spec.name} (pass)"
        if isinstance(spec.camera, LightView):
            views.add(f"{spec.name}_world_to_clip")
        uniforms = frozenset(name for name, _ in spec.uniforms) | views
        cubes = frozenset(s for s, ref in spec.textures if parse_reference(ref)[0] in cube_passes)
        if spec.program is not None:
            out.append(PassUse(spec.program, label, spec.textures, uniforms, cubes))
        elif spec.textures or uniforms:
            out.extend(PassUse(p, label, spec.textures, uniforms, cubes) for p in dict.fromkeys(node_programs))
    return out

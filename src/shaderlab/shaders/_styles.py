"""Shaders written for other hosts: Shadertoy, The Book of Shaders / glslViewer, lone fragment shaders.

A *style* says how a user's file is adapted before the driver sees it; the adaptation keeps a line
map, so every message still points at the user's file and line:

- ``"shadertoy"``: a file that defines ``mainImage(out vec4, in vec2)`` and no ``main``. Library
  files are wrapped around its code (``shaderlab/shadertoy_prelude.glsl`` declares ``iTime``,
  ``iResolution``, ``iChannel0``...; ``shaderlab/shadertoy_main.glsl`` calls ``mainImage``).
- ``"legacy"``: GLSL 1.x / GLSL ES 1.00 (no ``#version``; ``gl_FragColor``, ``texture2D``,
  ``varying``, ``attribute``), as The Book of Shaders and glslViewer write it: a library prelude
  of macros, and ``gl_FragColor`` rewritten as ``sl_FragColor`` (the same length, so columns hold).

Each wrapped library file is a source string of its own, numbered like an ``#include``d file
(see :mod:`shaderlab.shaders._preprocess`), so a message about it names it, and the user's lines
stay source 0, line for line.

A fragment shader given alone gets a vertex shader written for it (:func:`default_vertex`): one
that feeds each of its inputs by what the input's name says (``v_normal``, ``FragPos``,
``vUv``...), on a full-screen triangle or on a shape in a scene.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path
from typing import NamedTuple

from shaderlab._lazy import lazy_pattern
from shaderlab.conventions import varying_meaning
from shaderlab.errors import ShaderError
from shaderlab.shaders._declarations import Declaration, StageDeclarations
from shaderlab.shaders._include import library_dir
from shaderlab.shaders._source import blank_comments, version_of

__all__ = ["DEFAULT_VERTEX_NAME", "FRAMINGS", "STYLES", "Wrapping", "default_vertex", "detect_style",
           "fragment_version", "is_fullscreen", "wrapping"]

#: How a user's file is adapted ("" : as written).
STYLES = ("", "shadertoy", "legacy")
#: Where a lone fragment shader is drawn: over the whole frame, or on a shape in the default scene.
FRAMINGS = ("fullscreen", "surface")
#: The display name of a vertex shader written by :func:`default_vertex`.
DEFAULT_VERTEX_NAME = "<shaderlab's vertex shader for a lone fragment shader>"

_MAIN_IMAGE = lazy_pattern(r"\bmainImage\s*\(")
_MAIN = lazy_pattern(r"\bvoid\s+main\s*\(")
_LEGACY_NAMES = ("gl_FragColor", "texture2D", "textureCube", "varying", "attribute")
_LEGACY_WORDS = lazy_pattern(rf"\b({'|'.join(_LEGACY_NAMES)})\b")
_FRAG_COLOR = lazy_pattern(r"\bgl_FragColor\b")
# WebGL 1 extensions whose features GLSL 4.1 core has built in (derivatives, explicit-LOD lookups,
# writing depth): their ``#extension`` lines are blanked, since after the library prelude they
# would be "not allowed in the middle of a shader", and a desktop driver knows none of them.
_WEBGL_EXTENSION = lazy_pattern(r"^\s*#\s*extension\s+(?:GL_OES_standard_derivatives|GL_EXT_shader_texture_lod"
                              r"|GL_EXT_frag_depth)\s*:\s*\w+\s*$")
_FRAG_DEPTH_EXT = lazy_pattern(r"\bgl_FragDepthEXT\b")


def _blank(found: re.Match[str]) -> str:
    return " " * len(found.group())


class Wrapping(NamedTuple):
    """How one stage of a style is adapted: library files emitted after ``#version`` (and the
    defines) and after the user's code, and same-length rewrites of the user's lines."""

    before: tuple[Path, ...] = ()
    after: tuple[Path, ...] = ()
    rewrites: tuple[tuple[re.Pattern[str], str | Callable[[re.Match[str]], str]], ...] = ()

    def rewrite(self, line: str) -> str:
        for pattern, replacement in self.rewrites:
            line = pattern.sub(replacement, line)
        return line


def detect_style(text: str) -> str:
    """The style a shader file was written in (see the module docstring): ``"shadertoy"``,
    ``"legacy"`` or ``""`` (modern GLSL, used as written)."""
    code = blank_comments(text)
    # A word test first: a regex starting with \b tries every character of a 10 MB file.
    if "mainImage" in code and _MAIN_IMAGE.search(code) and not ("main" in code and _MAIN.search(code)):
        return "shadertoy"
    if version_of(code) is None and any(w in code for w in _LEGACY_NAMES) and _LEGACY_WORDS.search(code):
        return "legacy"
    return ""


def wrapping(style: str, stage: str) -> Wrapping | None:
    """The adaptation of ``stage`` for ``style``; None when it is used as written."""
    if style not in STYLES:
        raise ShaderError(f"unknown shader style {style!r}; known styles: {', '.join(repr(s) for s in STYLES)}")
    lib = library_dir() / "shaderlab"
    if style == "shadertoy" and stage == "fragment":
        return Wrapping(before=(lib / "shadertoy_prelude.glsl",), after=(lib / "shadertoy_main.glsl",))
    if style == "legacy" and stage == "fragment":
        # Same lengths: gl_FragDepthEXT is gl_FragDepth and three spaces.
        return Wrapping(before=(lib / "legacy_fragment.glsl",),
                        rewrites=((_FRAG_COLOR, "sl_FragColor"), (_WEBGL_EXTENSION, _blank),
                                  (_FRAG_DEPTH_EXT, "gl_FragDepth   ")))
    if style == "legacy" and stage == "vertex":
        return Wrapping(before=(lib / "legacy_vertex.glsl",), rewrites=((_WEBGL_EXTENSION, _blank),))
    return None


def is_fullscreen(style: str, fragment: StageDeclarations) -> bool:
    """Whether a lone fragment shader is a 2D one, drawn over the whole frame: Shadertoy's, or one
    that reads no vertex outputs, or only a texture coordinate or position (glslViewer's 2D
    ``v_texcoord``); otherwise it shades a surface."""
    if style == "shadertoy":
        return True
    inputs = [*fragment.named("in"), *(m for b in fragment.blocks_of("in") for m in b.members)]
    return all(d.name in HOST_VARYINGS or (meaning := varying_meaning(d.name)) is not None
               and meaning[0] in ("texcoord", "position") for d in inputs) and not fragment.blocks_of("in")


_FLOATS = ("float", "vec2", "vec3", "vec4")
# Varyings a host's own vertex shader writes, by framing (vec4 GLSL expressions). GLSL Sandbox's
# surfacePosition spans its surface: height 1 and width the aspect ratio, centred on 0.
HOST_VARYINGS: dict[str, dict[str, str]] = {
    "surfacePosition": {
        "fullscreen": "vec4(vertex.xy * vec2(0.5 * u_resolution.x / u_resolution.y, 0.5), 0.0, 0.0)",
        "surface": "vec4((texcoord.xy - 0.5) * vec2(u_resolution.x / u_resolution.y, 1.0), 0.0, 0.0)",
    },
}


def _value(meaning: tuple[str, str], framing: str) -> str:
    """A vec4 GLSL expression for what an input means, in the vertex shader below."""
    what, space = meaning
    if framing == "fullscreen":
        return {"position": "vec4(vertex.xy, 0.0, 1.0)", "normal": "vec4(0.0, 0.0, 1.0, 0.0)",
                "texcoord": "vec4(texcoord, 1.0)", "tangent": "vec4(1.0, 0.0, 0.0, 0.0)",
                "binormal": "vec4(0.0, 1.0, 0.0, 0.0)", "colour": "vec4(1.0)"}[what]
    world = {"position": "sl_world", "normal": "vec4(sl_normal, 0.0)", "texcoord": "vec4(texcoord, 1.0)",
             "tangent": "vec4(normalize(mat3(vertex_model_to_world) * tangent), 0.0)",
             "binormal": "vec4(normalize(mat3(vertex_model_to_world) * binormal), 0.0)", "colour": "vec4(1.0)"}[what]
    if space == "view" and what in ("position", "normal", "tangent", "binormal"):
        return f"(view_matrix * {world})"
    if space == "model" and what == "position":
        return "vec4(vertex, 1.0)"
    if space == "model" and what == "normal":
        return "vec4(normal, 0.0)"
    return world


def _fed(d: Declaration) -> str:
    """The meaning of input ``d``, or a ShaderError at its declaration saying what to do."""
    where = f"{d.file}:{d.line}:{d.column}: " if d.file and d.line else ""
    if d.type not in _FLOATS:
        raise ShaderError(f"{where}input '{d.name}' is {d.type}; the vertex shader shaderlab writes for a lone "
                          f"fragment shader feeds float and vec2-4 inputs only: give a vertex shader too "
                          f"(shaderlab render FILE.frag FILE.vert)")
    return d.type


def default_vertex(fragment: StageDeclarations, framing: str, version: str = "410") -> str:
    """The text of a vertex shader that feeds every input ``fragment`` declares, by its name.

    ``framing`` ``"fullscreen"`` passes the mesh's positions through as clip coordinates (the
    full-screen triangle); ``"surface"`` transforms them with the course's matrices. Position-like
    inputs get world space (view space for names that say so), normals world-space unit normals,
    texture coordinates the mesh's (0..1 over the screen when full-screen), colours white.
    Raises ShaderError at an input whose name says nothing shaderlab knows.
    """
    if framing not in FRAMINGS:
        raise ShaderError(f"unknown framing {framing!r}; known: {', '.join(FRAMINGS)}")
    outs: list[str] = []
    sets: list[str] = []
    # GLSL ES 1.00 (``#version 100``, WebGL 1) has no in/out or layout: attributes and varyings.
    es100 = version.split()[0] == "100"
    out = "varying" if es100 else "out"

    def feed(d: Declaration, target: str) -> None:
        if d.name in HOST_VARYINGS:
            sets.append(f"\t{target} = {_fed(d)}({HOST_VARYINGS[d.name][framing]});")
            return
        meaning = varying_meaning(d.name)
        if meaning is None:
            where = f"{d.file}:{d.line}:{d.column}: " if d.file and d.line else ""
            raise ShaderError(
                f"{where}cannot tell what input '{d.name}' holds, so shaderlab's vertex shader cannot feed "
                f"it; name it for what it is (v_position, v_normal, v_texcoord, v_color, or FragPos, Normal, "
                f"TexCoords...) or give a vertex shader too (shaderlab render FILE.frag FILE.vert)")
        sets.append(f"\t{target} = {_fed(d)}({_value(meaning, framing)});")

    for d in fragment.named("in"):
        if "[" in d.type:
            raise ShaderError(f"{d.file}:{d.line}: input '{d.name}' is an array; shaderlab's vertex shader for a lone "
                              "fragment shader cannot feed it: give a vertex shader too")
        outs.append(f"{out} {d.type} {d.name};")
        feed(d, d.name)
    for i, block in enumerate(fragment.blocks_of("in")):
        members = "\n".join(f"\t{m.type} {m.name};" for m in block.members)
        outs.append(f"out {block.name} {{\n{members}\n}} sl_out{i};")
        for m in block.members:
            feed(m, f"sl_out{i}.{m.name}")
    es = version.strip().endswith("es") or es100
    head = [f"#version {version}", *(["precision highp float;"] if es else [])]
    names = ("vertex", "normal", "texcoord", "tangent", "binormal")
    head += [f"attribute vec3 {n};" if es100 else f"layout(location = {i}) in vec3 {n};" for i, n in enumerate(names)]
    if framing == "fullscreen":
        body = ["\tgl_Position = vec4(vertex.xy, 0.0, 1.0);"]
    else:
        head += ["uniform mat4 vertex_model_to_world;", "uniform mat4 normal_model_to_world;",
                 "uniform mat4 vertex_world_to_clip;"]
        if any("view_matrix" in s for s in sets):
            head.append("uniform mat4 view_matrix;")
        body = ["\tvec4 sl_world = vertex_model_to_world * vec4(vertex, 1.0);",
                "\tvec3 sl_normal = normalize((normal_model_to_world * vec4(normal, 0.0)).xyz);",
                "\tgl_Position = vertex_world_to_clip * sl_world;"]
    if any("u_resolution" in s for s in sets):
        head.append("uniform vec2 u_resolution;")
    return "\n".join([*head, *outs, "void main()", "{", *body, *sets, "}", ""])


def fragment_version(text: str) -> str:
    """The ``#version`` argument of a fragment file, or 410 (the default) when it has none."""
    found = version_of(blank_comments(text))
    return found[1] if found is not None and found[1] is not None else "410"

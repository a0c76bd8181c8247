"""What the hosts shaders are written for declare before a shader's code, and when to declare it.

three.js prepends its built-in uniforms and attributes to a ``ShaderMaterial``'s code, GLSL
Sandbox runs fragment shaders that read its ``surfacePosition`` varying, older Shadertoy code
says ``iGlobalTime``, and SHADERed binds system variables to names its templates spell ``matVP``,
``matGeo``... A file copied from one of them uses such names without declaring them; the driver
then says "undeclared" a dozen times. A *host prelude* declares them.

Which hosts, per stage, from the prepared text (includes expanded, a style's library files in):

- a host is recognised when the stage uses, undeclared, one of its *marks*, names no other host
  and no GLSL program has by chance (``projectionMatrix``, ``surfacePosition``, ``iGlobalTime``,
  ``matVP``...); a name such as ``position`` or ``time`` alone recognises nothing;
- a recognised host's prelude then declares every name of its table that the stage uses and does
  not declare, as the host declares it (``attribute vec3 position`` is ``in vec3 position``, GLSL
  4.1 core having no ``attribute``), and the names those need; never a name the stage declares
  (a ``RawShaderMaterial`` file declares its own, and gets nothing).

The prelude is generated text, a source string of its own after ``#version`` like a style's
library files (see :mod:`shaderlab.shaders._preprocess`), displayed as
``shaderlab/<host>_declarations.glsl``, so the user's lines keep their numbers. An undeclared-name error
that a host's table would have declared (the file was not recognised as that host's) gets a hint
that says which host and what recognises it (:func:`host_hint`).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from typing import NamedTuple

from shaderlab._diagnostic import Diagnostic
from shaderlab._lazy import lazy_pattern
from shaderlab.conventions import CONVENTION_FAMILIES, FAMILY_DEPENDENT, SEMANTICS, uniform_convention
from shaderlab.shaders._builtins import FUNCTIONS, KEYWORDS, TYPES, VARIABLES
from shaderlab.shaders._declarations import _code_lines, declarations
from shaderlab.shaders._names import declared_names
from shaderlab.shaders._source import ShaderSource

__all__ = ["HOSTS", "Host", "host_hint", "host_names", "host_notes", "hosts_for", "prelude_text"]


class Host(NamedTuple):
    """One host: ``key`` (names its prelude file), ``title``, ``marks`` (names that recognise it),
    and per stage name -> (declaration as GLSL 4.1 text, names it needs declared too)."""

    key: str
    title: str
    marks: frozenset[str]
    vertex: dict[str, tuple[str, tuple[str, ...]]]
    fragment: dict[str, tuple[str, tuple[str, ...]]]
    how: str  # when shaderlab recognises a file as this host's, for the hint
    kind: str  # what a file run as this host's is: "a three.js ShaderMaterial"

    def table(self, stage: str) -> dict[str, tuple[str, tuple[str, ...]]]:
        return self.vertex if stage == "vertex" else self.fragment if stage == "fragment" else {}


def _d(text: str, *needs: str) -> tuple[str, tuple[str, ...]]:
    return (text, needs)


# three.js's WebGLProgram prefixes for a ShaderMaterial (its attributes only in the vertex stage).
_THREE_COMMON = {
    "viewMatrix": _d("uniform mat4 viewMatrix;"),
    "cameraPosition": _d("uniform vec3 cameraPosition;"),
    # The renderer sets it false (conventions.DEFAULT_UNIFORMS): its camera is a perspective one.
    "isOrthographic": _d("uniform bool isOrthographic;"),
}
_THREE_VERTEX = {
    "modelMatrix": _d("uniform mat4 modelMatrix;"),
    "modelViewMatrix": _d("uniform mat4 modelViewMatrix;"),
    "projectionMatrix": _d("uniform mat4 projectionMatrix;"),
    "normalMatrix": _d("uniform mat3 normalMatrix;"),
    **_THREE_COMMON,
    "position": _d("in vec3 position;"),
    "normal": _d("in vec3 normal;"),
    "uv": _d("in vec2 uv;"),
}
# GLSL Sandbox's page: a full-screen quad whose varying surfacePosition spans the visible surface
# (height 1, width the aspect ratio, centred on 0), and the previous frame as backbuffer.
_SANDBOX = {
    "time": _d("uniform float time;"),
    "resolution": _d("uniform vec2 resolution;"),
    "mouse": _d("uniform vec2 mouse;"),
    "backbuffer": _d("uniform sampler2D backbuffer;"),
    "surfacePosition": _d("in vec2 surfacePosition;"),
    "surfaceSize": _d("#define surfaceSize vec2(resolution.x / resolution.y, 1.0)", "resolution"),
}
# Shadertoy's uniforms, and its older names: for a file that is not a mainImage one (those get
# shaderlab/shadertoy_prelude.glsl, which declares the current names).
_SHADERTOY = {
    "iResolution": _d("uniform vec3 iResolution;"),
    "iTime": _d("uniform float iTime;"),
    "iGlobalTime": _d("uniform float iGlobalTime;"),
    "iTimeDelta": _d("uniform float iTimeDelta;"),
    "iFrame": _d("uniform int iFrame;"),
    "iFrameRate": _d("uniform float iFrameRate;"),
    "iMouse": _d("uniform vec4 iMouse;"),
    "iDate": _d("uniform vec4 iDate;"),
    "iSampleRate": _d("uniform float iSampleRate = 44100.0;"),
    "iChannelTime": _d("#define iChannelTime float[4](iTime, iTime, iTime, iTime)", "iTime"),
    "iChannelResolution": _d("uniform vec3 iChannelResolution[4];"),
    **{f"iChannel{i}": _d(f"uniform sampler2D iChannel{i};") for i in range(4)},
}
# SHADERed binds its system variables to uniforms a project names; these are its templates' names.
_SHADERED = {
    "matVP": _d("uniform mat4 matVP;"),
    "matGeo": _d("uniform mat4 matGeo;"),
    "matView": _d("uniform mat4 matView;"),
    "matProj": _d("uniform mat4 matProj;"),
}

HOSTS: tuple[Host, ...] = (
    Host("threejs", "three.js ShaderMaterial",
         frozenset({"modelMatrix", "modelViewMatrix", "projectionMatrix", "viewMatrix", "normalMatrix",
                    "cameraPosition", "isOrthographic"}),
         _THREE_VERTEX, dict(_THREE_COMMON),
         "an undeclared projectionMatrix, modelViewMatrix, modelMatrix, viewMatrix, normalMatrix or cameraPosition",
         "a three.js ShaderMaterial"),
    Host("sandbox", "GLSL Sandbox", frozenset({"surfacePosition", "surfaceSize", "backbuffer"}), {}, _SANDBOX,
         "an undeclared surfacePosition, surfaceSize or backbuffer", "a GLSL Sandbox shader"),
    Host("shadertoy", "Shadertoy", frozenset(n for n in _SHADERTOY if n != "iSampleRate"), {}, _SHADERTOY,
         "an undeclared iResolution, iTime, iGlobalTime, iMouse, iChannel0... (or a mainImage function)",
         "a Shadertoy shader"),
    Host("shadered", "SHADERed", frozenset(_SHADERED), _SHADERED, _SHADERED,
         "an undeclared matVP, matGeo, matView or matProj", "a SHADERed shader"),
)
_BY_KEY = {h.key: h for h in HOSTS}
_MARKS_RE = lazy_pattern(r"\b(?:" + "|".join(sorted({m for h in HOSTS for m in h.marks})) + r")\b")

# The name a prelude line declares: a macro's, or the one before the array size, initializer and ``;``.
_DECLARED_RE = lazy_pattern(r"^#define\s+(\w+)|(\w+)\s*(?:\[\d+\])?\s*(?:=[^;]*)?;\s*$")
_TOKEN_RE = lazy_pattern(r"[A-Za-z_]\w*|\d[\w.]*|\S")
_NOT_USED = frozenset(KEYWORDS) | frozenset(TYPES) | frozenset(FUNCTIONS) | frozenset(VARIABLES)


def _used(source: ShaderSource) -> set[str]:
    """Names the stage's code refers to: identifiers, a member after ``.`` excepted."""
    tokens = [m.group() for line in _code_lines(source) for m in _TOKEN_RE.finditer(line)]
    return {t for i, t in enumerate(tokens)
            if (t[0].isalpha() or t[0] == "_") and t not in _NOT_USED and (i == 0 or tokens[i - 1] != ".")}


def hosts_for(source: ShaderSource) -> dict[str, list[str]]:
    """Host key -> the names its prelude declares for ``source`` (a stage prepared without one),
    hosts in :data:`HOSTS` order; empty when the stage uses no host's mark undeclared."""
    if not _MARKS_RE.search(source.text):
        return {}  # the common case, found without reading the stage's declarations
    declared = declared_names(source)
    missing = _used(source) - declared.variables - declared.functions
    out: dict[str, list[str]] = {}
    taken: set[str] = set()
    for host in HOSTS:
        table = host.table(source.stage)
        if not missing & host.marks & set(table):
            continue
        names: list[str] = []
        wanted = [n for n in table if n in missing and n not in taken]
        while wanted:
            name = wanted.pop(0)
            if name in names or name in taken:
                continue
            names.append(name)
            wanted += [n for n in table[name][1] if n not in declared.variables and n not in names]
        # Dependencies first: a macro's body reads names declared above it.
        ordered = [n for n in table if n in names]
        taken.update(ordered)
        out[host.key] = ordered
    return out


def prelude_text(key: str, stage: str, names: list[str], *, es: bool = False) -> str:
    """The prelude of host ``key`` that declares ``names`` in ``stage``; ``es`` for GLSL ES, which
    allows no initializer on a uniform (the value is then the default, 0: false, or set)."""
    host = _BY_KEY[key]
    table = host.table(stage)
    lines = [f"// shaderlab: what {host.title} declares before a shader's code, for the names this one uses "
             "without declaring them"]
    lines += [re.sub(r"\s*=[^;]*;$", ";", table[n][0]) if es and table[n][0].startswith("uniform") else table[n][0]
              for n in names]
    return "\n".join(lines) + "\n"


def host_names(stage: str) -> dict[str, Host]:
    """Every name some host declares in ``stage`` -> the first such host."""
    out: dict[str, Host] = {}
    for host in HOSTS:
        for name in host.table(stage):
            out.setdefault(name, host)
    return out


# three.js #defines these for a ShaderMaterial with ``lights: true``, from the scene's lights, and
# code that declares its own light structs sizes its arrays with them. A count follows the scene,
# which a prelude (text from the stage alone) cannot know, so the hint says how to give it.
_THREE_LIGHT_COUNTS = {"NUM_DIR_LIGHTS": ("directional", "directionalLights"),
                       "NUM_POINT_LIGHTS": ("point", "pointLights"),
                       "NUM_SPOT_LIGHTS": ("spot", "spotLights")}


def host_hint(name: str, stage: str | None) -> str | None:
    """The words for an undeclared ``name`` that a host declares, or None."""
    if name in _THREE_LIGHT_COUNTS:
        kind, array = _THREE_LIGHT_COUNTS[name]
        return (f"three.js defines {name} for a ShaderMaterial with lights: true, as the number of {kind} lights "
                f"in its scene; shaderlab does not: give it in the program's entry of the scene, "
                f"defines = {{ {name} = N }} with N the scene's {kind} lights ([[lights]] with type = \"{kind}\"), "
                f"which then feed {array}[i]")
    stages = (stage,) if stage in ("vertex", "fragment") else ("vertex", "fragment")
    for s in stages:
        host = host_names(s).get(name)
        if host is not None:
            declaration = host.table(s)[name][0]
            return (f"{host.title} declares '{name}' for its shaders ({declaration.rstrip(';')}); shaderlab "
                    f"declares it the same way when the file is run as {host.kind}, which it recognises by "
                    f"{host.how}: use one of those, or declare '{name}' yourself")
    return None


def host_notes(sources: Sequence[ShaderSource]) -> list[Diagnostic]:
    """Notes for ``check``'s report about one program's stages: which hosts' declarations were
    added, how many locals got WebGL's zero (a warning for each that could not), and what each
    family-dependent name (``normalMatrix``) means here and why."""
    notes: list[Diagnostic] = []
    for source in sources:
        for key in source.hosts:
            number = next((n for n, f in enumerate(source.files) if f == f"shaderlab/{key}_declarations.glsl"), None)
            names = [] if number is None else [m.group(1) or m.group(2) for line in
                                                source.originals[number].splitlines()[1:]
                                                if (m := _DECLARED_RE.search(line)) is not None]
            message = (f"run as {_BY_KEY[key].kind}: shaderlab declares {', '.join(names)} as {_BY_KEY[key].title} "
                       f"does (shaderlab/{key}_declarations.glsl)")
            notes.append(Diagnostic("info", message, source.files[0], None, None, 0, message, source.stage))
    for source in sources:
        if source.webgl and source.webgl_zeroed:
            many = source.webgl_zeroed != 1
            message = (f"written for WebGL: {source.webgl_zeroed} local{'s' if many else ''} declared without a "
                       f"value {'start' if many else 'starts'} at zero, as WebGL starts them")
            notes.append(Diagnostic("info", message, source.files[0], None, None, 0, message, source.stage))
        for file, line, what in source.webgl_skipped:
            message = (f"written for WebGL, but local {what.strip()} is not given WebGL's zero (shaderlab cannot "
                       "write the zero of that type): give it a value where it is declared")
            notes.append(Diagnostic("warning", message, file, line, None, None, message, source.stage))
    declared = [d for source in sources for d in declarations(source).named("uniform")]
    names = [d.name for d in declared]
    seen: set[str] = set()
    for d in declared:
        if d.name not in FAMILY_DEPENDENT or d.name in seen:
            continue
        seen.add(d.name)
        row = uniform_convention(d.name, names)
        if row is None:
            continue
        family, _, _ = FAMILY_DEPENDENT[d.name]
        theirs = [n for n in names if n != d.name and (r := uniform_convention(n)) is not None and r.family == family]
        why = (f"the program uses {CONVENTION_FAMILIES[family]}'s {', '.join(dict.fromkeys(theirs))}" if theirs
               else f"the program uses none of {CONVENTION_FAMILIES[family]}'s names")
        message = (f"'{d.name}' is set as {CONVENTION_FAMILIES[row.family]} means it, the "
                   f"{SEMANTICS[row.semantic].meaning}: {why}")
        notes.append(Diagnostic("info", message, d.file, d.line, d.column, d.source, message, None))
    return notes

"""Which array feeds each vertex input of a program, for one mesh and one node: pure, no GL.

A program's inputs are known once it links; what can feed them depends on the mesh (its five
arrays, its colours, its named arrays) and on the node (its ``instance_attributes``). The order,
first match wins:

1. a node's per-instance array of the input's exact name (divisor 1);
2. a mesh array of that name (an inline mesh's ``attributes``; a model file's glTF ``_NAME`` or PLY
   property, matched case-insensitively and without prefixes: ``aTemperature`` reads ``_TEMPERATURE``);
3. an input named as a colour (:func:`~shaderlab.conventions.attribute_is_colour`): the mesh's
   colours, or white (1, 1, 1, 1) with a warning when it has none;
4. an input whose name says what it is (``aPos``, ``aNormal``...): that array of the five;
5. an input with ``layout(location = N)``, N in 0-4: the course's array there.

Anything else is fed nothing. Never silently: a matrix input, or one whose name looks per
instance, that only a location would feed, is a :class:`Finding` naming the input, what would feed
it and the scene key that feeds it right; so is a scene array whose numbers per element do not
fit the input's type (an error: the renderer refuses it as it refuses a uniform that does not fit).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import NamedTuple

from shaderlab._lazy import lazy_pattern
from shaderlab.conventions import (
    ATTRIBUTE_LOCATIONS,
    attribute_array,
    attribute_is_colour,
    attribute_looks_per_instance,
    attribute_word,
)

__all__ = ["Feed", "Finding", "VertexInput", "explicit_locations", "glsl_type", "resolve_feeds", "vertex_inputs"]

_LAYOUT_IN = lazy_pattern(r"layout\s*\(\s*location\s*=\s*(\d+)\s*\)\s*in\s+(?:\w+\s+)*?\w+\s+(\w+)\s*[;\[]")


def explicit_locations(vertex_text: str) -> dict[str, int]:
    """The inputs a vertex shader's text gives a ``layout(location = N)``, with N."""
    return {m.group(2): int(m.group(1)) for m in _LAYOUT_IN.finditer(vertex_text)}


def vertex_inputs(active: Iterable[tuple[str, int, int, bool]], vertex_text: str) -> dict[str, VertexInput]:
    """The program's :class:`VertexInput` by name, from the driver's active attributes as
    (name, location, numbers per element, integer) rows and the vertex shader's text; the
    driver's ``gl_`` inputs and shaderlab's own per-instance matrices are left out."""
    explicit = explicit_locations(vertex_text)
    out: dict[str, VertexInput] = {}
    # By location, then name: the same order whoever read the driver's list (its order is its own).
    for name, location, components, integer in sorted(active, key=lambda row: (row[1], row[0])):
        if name.startswith(("gl_", "shaderlab_instance_")):  # shaderlab_instance_*: fed by the renderer
            continue
        out[name] = VertexInput(name, location, components, integer, explicit.get(name))
    return out

_FLOAT_TYPES = {1: "float", 2: "vec2", 3: "vec3", 4: "vec4", 9: "mat3", 16: "mat4"}
_INT_TYPES = {1: "int", 2: "ivec2", 3: "ivec3", 4: "ivec4"}
_COLOUR = {1: "0.5", 2: "[r, g]", 3: "[r, g, b]", 4: "[r, g, b, a]"}
_EXAMPLE = {1: "1.0", 2: "[x, y]", 3: "[x, y, z]", 4: "[x, y, z, w]", 9: "[9 numbers]",
            16: "[16 numbers, column-major]"}


def glsl_type(components: int, integer: bool) -> str:
    """The GLSL type of an input of ``components`` numbers: ``vec3``, ``ivec2``, ``mat4``..."""
    found = (_INT_TYPES if integer else _FLOAT_TYPES).get(components)
    return found or f"{components} numbers"


class VertexInput(NamedTuple):
    """An active vertex input: its name, its location (a mat4 takes it and the three after it),
    its numbers per element (16 for a mat4), whether they are integers, and its own
    ``layout(location = N)`` if the source gives one."""

    name: str
    location: int
    components: int
    integer: bool = False
    explicit: int | None = None

    @property
    def glsl(self) -> str:
        return glsl_type(self.components, self.integer)

    @property
    def locations(self) -> int:
        return 4 if self.components == 16 else 3 if self.components == 9 else 1


class Feed(NamedTuple):
    """What feeds one input: ``source`` is one of the five arrays (``positions``...),
    ``colours``, ``white`` (a colour input of a mesh without colours), ``mesh`` (the mesh's array
    ``key``) or ``instance`` (the node's per-instance array ``key``); ``components`` numbers per
    element, as the buffer holds them."""

    input: str
    source: str
    key: str
    components: int
    integer: bool = False

    @property
    def per_instance(self) -> bool:
        return self.source == "instance"


class Finding(NamedTuple):
    """A problem with one input's feed: ``problem`` says what feeds it and what would feed it
    right, naming no place (the caller adds the file, program and node)."""

    input: str
    severity: str  # "warning" or "error"
    problem: str
    unfed: bool = False  # fed by nothing for want of a name or location (the caller words it)
    scene_key: bool = False  # about an array the scene gives, not a declaration in the shader


def resolve_feeds(inputs: Iterable[VertexInput], *, mesh_arrays: Mapping[str, int], has_colours: bool,
                  instance_arrays: Mapping[str, int] | None = None,
                  inline: bool = False) -> tuple[tuple[Feed, ...], tuple[Finding, ...]]:
    """Each input's feed and the findings about them. ``mesh_arrays`` and ``instance_arrays`` map
    an array's name to its numbers per element; ``inline`` says the mesh's arrays are the scene
    file's own (``shape.attributes``), whose sizes must fit the inputs' types exactly."""
    instance = instance_arrays or {}
    inputs = list(inputs)
    inputs_seen = [vin.name for vin in inputs]
    by_word = {_plain(name): name for name in mesh_arrays}
    feeds: list[Feed] = []
    findings: list[Finding] = []
    for vin in inputs:
        if vin.name in instance:
            given = instance[vin.name]
            problem = _misfit(vin, given, f"instance_attributes.{vin.name}", "instance")
            if problem is not None:
                findings.append(Finding(vin.name, "error", problem))
            else:
                feeds.append(Feed(vin.name, "instance", vin.name, given, vin.integer))
            continue
        key = vin.name if vin.name in mesh_arrays else by_word.get(_plain(vin.name))
        if key is not None:
            given = mesh_arrays[key]
            problem = _misfit(vin, given, f"shape attributes.{key}", "vertex") if inline else \
                (None if given == vin.components or (given <= 4 and vin.components <= 4) else
                 f"the model's vertex array '{key}' has {given} numbers per vertex, but the program declares "
                 f"'{vin.name}' {vin.glsl}; declare it {glsl_type(given, vin.integer)}")
            if problem is not None:
                findings.append(Finding(vin.name, "error" if inline else "warning", problem))
            else:
                feeds.append(Feed(vin.name, "mesh", key, given, vin.integer))
            continue
        if attribute_is_colour(vin.name) and vin.components <= 4:
            if has_colours:
                feeds.append(Feed(vin.name, "colours", "colours", 4, vin.integer))
            else:
                feeds.append(Feed(vin.name, "white", "white", 4, vin.integer))
                findings.append(Finding(vin.name, "warning", (
                    f"vertex input '{vin.name}' ({vin.glsl}) is named as a colour, but the mesh has no vertex "
                    f"colours, so it reads white (1, 1, 1, 1): give the shape colours (a PLY with red green blue, "
                    f"an OBJ with 'v x y z r g b' lines, a glTF with COLOR_0) or draw an inline mesh with "
                    f"shape = {{ type = \"mesh\", attributes = {{ {vin.name} = [{_COLOUR[vin.components]}, ...] }} }}")))
            continue
        slot = attribute_array(vin.name)
        by_location = slot is None
        if slot is None:
            slot = vin.explicit
        if slot is None or not 0 <= slot < len(ATTRIBUTE_LOCATIONS):
            findings.append(_unfed(vin))
            continue
        array = ATTRIBUTE_LOCATIONS[slot]
        if vin.components > 4:
            taken = ", ".join(ATTRIBUTE_LOCATIONS[s] for s in range(slot, min(slot + vin.locations, 5)))
            findings.append(Finding(vin.name, "warning", (
                f"vertex input '{vin.name}' is a {vin.glsl} (locations {vin.location} to "
                f"{vin.location + vin.locations - 1}), and the mesh's {taken} at those locations are no matrices, "
                f"so it is fed nothing and reads columns of (0, 0, 0, 1): give it per instance with the node's "
                f"instance_attributes = {{ {vin.name} = [{_EXAMPLE.get(vin.components, '[...]')}, ...] }} (or four "
                f"columns each), or per vertex with an inline mesh's attributes")))
            continue
        if by_location and attribute_looks_per_instance(vin.name):
            findings.append(Finding(vin.name, "warning", (
                f"vertex input '{vin.name}' ({vin.glsl}) looks per instance, but it is fed the mesh's {array} per "
                f"vertex (its layout(location = {slot})): give it per instance with the node's "
                f"instance_attributes = {{ {vin.name} = [{_EXAMPLE[vin.components]}, ...] }}")))
        feeds.append(Feed(vin.name, array, array, 3, vin.integer))
    findings += _unread(feeds, findings, instance, mesh_arrays if inline else {}, inputs_seen)
    return tuple(feeds), tuple(findings)


def _unread(feeds: list[Feed], findings: list[Finding], instance: Mapping[str, int], inline: Mapping[str, int],
            inputs: list[str]) -> list[Finding]:
    """A scene array that no input reads: a misspelt name (or an input the driver removed as unused).
    An inline mesh's arrays named as a position, normal, texcoord or colour count as read: the mesh's
    own arrays are made from them."""
    read = {f.key for f in feeds if f.source in ("instance", "mesh")} | {f.input for f in findings}
    shown = ", ".join(inputs) or "none"
    out = []
    for key, given in ((f"instance_attributes.{n}", n) for n in instance):
        if given not in read:
            out.append(Finding(given, "warning", _unread_text(key, shown), scene_key=True))
    for name in inline:
        if name not in read and attribute_array(name) is None and not attribute_is_colour(name):
            out.append(Finding(name, "warning", _unread_text(f"shape attributes.{name}", shown), scene_key=True))
    return out


def _unread_text(key: str, inputs: str) -> str:
    return (f"{key} feeds no active vertex input of the program (its active inputs: {inputs}): give it the name of "
            "the shader's input (check the spelling; an input the shader does not use is removed by the driver)")


def _plain(name: str) -> str:
    """A name to match a model's arrays by: ``_TEMPERATURE`` and ``aTemperature`` -> ``temperature``."""
    return attribute_word(name.strip("_")).lower()


def _misfit(vin: VertexInput, given: int, key: str, per: str) -> str | None:
    """Why a scene array of ``given`` numbers per element cannot feed ``vin``, or None."""
    if given == vin.components:
        return None
    if vin.components == 9:
        return (f"{key} has {given} numbers per {per}, but the program declares '{vin.name}' mat3, which a scene "
                f"array cannot feed: declare it mat4 and give 16 numbers (column-major) per {per}, taking mat3(m) in "
                "the shader")
    return (f"{key} has {given} number{'s' if given != 1 else ''} per {per}, but the program declares "
            f"'{vin.name}' {vin.glsl} ({vin.components}): give {_EXAMPLE.get(vin.components, vin.components)} per "
            f"{per}{' (16 numbers column-major, or four columns of 4)' if vin.components == 16 else ''}, or declare "
            f"it {glsl_type(given, vin.integer)}")


def _unfed(vin: VertexInput) -> Finding:
    if vin.components > 4 or attribute_looks_per_instance(vin.name):
        return Finding(vin.name, "warning", (
            f"vertex input '{vin.name}' ({vin.glsl}) is fed by nothing, so it reads zeros: it looks per instance; "
            f"give it with the node's instance_attributes = {{ {vin.name} = [{_EXAMPLE.get(vin.components, '...')}, "
            f"...] }}"))
    return Finding(vin.name, "warning", "", unfed=True)

"""Uniforms and samplers that nothing sets: the silent zero every student meets once.

The renderer sets the framework's names (:func:`shaderlab.conventions.renderer_uniforms`) and an
int ``has_<sampler>`` for every ``has_`` uniform; a scene sets the uniforms its nodes list under
``uniforms`` and binds textures to sampler names under ``textures``. A uniform that is active in
the linked program (drivers strip the unused ones) and set by none of them stays 0 forever; a
sampler that no node binds samples nothing. Each is reported as a warning at its declaration,
with a did-you-mean against the names that *are* set (``light_pos`` -> ``light_position``).

Not reported: a uniform with an initializer (``uniform float k = 2.0;``: its default is meant),
uniform blocks (nothing here sets them), and a sampler that has a ``has_<name>`` flag (the shader
expects it to be optional) unless a bound name is close to it (a misspelling). Without a scene
(``shaderlab check FOLDER``) only the framework's names count, and the message says so.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping, Sequence
from typing import NamedTuple

from shaderlab._close import close_matches
from shaderlab._lazy import lazy_pattern
from shaderlab.conventions import (
    SAMPLER_ALIASES,
    SAMPLER_NAMES,
    SEMANTICS,
    UNIFORM_CONVENTIONS,
    renderer_uniforms,
    sets,
    uniform_convention,
)
from shaderlab.shaders._declarations import Declaration, declarations
from shaderlab.shaders._diagnostics import Diagnostic
from shaderlab.shaders._source import ShaderSource

__all__ = ["UniformSetters", "check_uniforms", "toml_example"]


class UniformSetters(NamedTuple):
    """What sets one program's uniforms besides the renderer.

    ``scene`` is the scene's name (None: no scene, the framework's names only), ``nodes`` the nodes
    that draw with the program, ``uniforms`` the names their ``uniforms`` tables set, and
    ``textures`` the sampler names they bind, each to ``"2d"`` or ``"cube"``.
    """

    program: str
    scene: str | None = None
    nodes: tuple[str, ...] = ()
    uniforms: frozenset[str] = frozenset()
    textures: Mapping[str, str] | None = None

    @property
    def bound(self) -> dict[str, str]:
        return dict(self.textures or {})

    @property
    def by_names(self) -> bool:
        """Whether the program is judged by the framework's names alone: with no scene, or in a
        scene where no node draws it (no node's bindings to judge it by; a course exercise's next
        technique is one, and its samplers are not unbound for that)."""
        return self.scene is None or not self.nodes


_ELEMENT = lazy_pattern(r"\[\d+\]")


def _close(word: str, options: Iterable[str], first: Iterable[str] = ()) -> str | None:
    """The closest of ``first`` (the course's names and the scene's), else of ``options``."""
    for group in (first, options):
        found = close_matches(word, sorted(set(group)), n=1, cutoff=0.6)
        if found:
            return found[0]
    return None


_VECTOR = lazy_pattern(r"^(b|i|u|d)?vec([234])$")
_MATRIX = lazy_pattern(r"^d?mat([234])(?:x([234]))?$")


def toml_example(name: str, type_name: str) -> str:
    """``name = VALUE`` as a scene's ``uniforms`` table takes it, with a value of GLSL ``type_name``
    (zeros, an identity matrix), so a suggested fix is TOML that loads."""
    base, _, count = type_name.partition("[")
    value = _example_value(base.strip())
    if count.rstrip("]").isdigit():
        n = min(int(count.rstrip("]")), 4)
        value = "[" + ", ".join([value] * n) + "]"
    key = name if re.fullmatch(r"[A-Za-z0-9_-]+", name) else '"' + name + '"'
    return f"{key} = {value}"


def _example_value(type_name: str) -> str:
    if type_name in ("float", "double"):
        return "0.0"
    if type_name in ("int", "uint"):
        return "0"
    if type_name == "bool":
        return "false"
    vector = _VECTOR.match(type_name)
    if vector:
        zero = {"b": "false", "i": "0", "u": "0"}.get(vector.group(1) or "", "0.0")
        return "[" + ", ".join([zero] * int(vector.group(2))) + "]"
    matrix = _MATRIX.match(type_name)
    if matrix:
        columns = int(matrix.group(1))
        rows = int(matrix.group(2) or columns)
        return "[" + ", ".join("[" + ", ".join("1.0" if r == c else "0.0" for c in range(columns)) + "]"
                               for r in range(rows)) + "]"
    return "0.0"


def _course_names() -> list[str]:
    return [row.name for row in UNIFORM_CONVENTIONS if row.family == "course"]


def _base(name: str) -> str:
    return name.split("[", 1)[0].split(".", 1)[0]


def _is_sampler(type_name: str) -> bool:
    return "sampler" in type_name


class _Check:
    def __init__(self, sources: Sequence[ShaderSource], setters: UniformSetters,
                 active: Mapping[str, str] | None = None) -> None:
        self.setters = setters
        self.active = dict(active or {})
        self.declared: dict[str, Declaration] = {}
        self.stages: dict[str, str] = {}
        self.rank = {source.stage: i for i, source in enumerate(sources)}
        for source in sources:
            for d in declarations(source).named("uniform"):
                if d.name not in self.declared:
                    self.declared[d.name] = d
                    self.stages[d.name] = source.stage
        self.found: list[Diagnostic] = []

    def declared_type(self, name: str) -> str:
        at = self.declared.get(_base(name))
        return at.type if at is not None else ""

    def where(self) -> str:
        s = self.setters
        if s.scene is None:
            return "no scene given: compared with the framework's names only"
        if not s.nodes:
            return f"no node of scene '{s.scene}' draws with program '{s.program}': compared with the framework's names only"
        return f"nodes of scene '{s.scene}' drawing with it: {', '.join(s.nodes)}"

    def add(self, name: str, message: str, severity: str = "warning") -> None:
        at = self.declared.get(_base(name))
        if at is None:
            self.found.append(Diagnostic(severity, message, None, None, None, None, message, None))
        else:
            stage = self.stages[at.name]
            self.found.append(Diagnostic(severity, message, at.file, at.line, at.column, at.source, message, stage))

    def order(self, name: str) -> tuple[int, int, int, str]:
        """Stages in program order, then files by number, then lines."""
        at = self.declared.get(_base(name))
        if at is None:
            return (len(self.rank), 0, 0, name)
        return (self.rank.get(self.stages[at.name], 0), at.source or 0, at.line or 0, name)

    def value(self, name: str, samplers: set[str]) -> None:
        s = self.setters
        row = uniform_convention(name)
        # An array is compared by its element type (``vec3[4]`` as ``vec3``): the light lists
        # (lightPositions[4]) set its elements.
        declared_type = self.active.get(name, "").split("[", 1)[0]
        if row is not None and declared_type and declared_type not in row.types and name not in s.uniforms:
            meaning = SEMANTICS[row.semantic]
            # An error, in check and render alike: the name is the renderer's, and a value of
            # another type would be garbage, so it would stay 0 while the shader reads it as meant.
            what = meaning.meaning if meaning.meaning.startswith("the ") else f"the {meaning.meaning}"
            self.add(name, f"uniform '{name}' is declared {declared_type}, but '{name}' is shaderlab's name for "
                           f"{what}, a {' or '.join(row.types)}, so it would never be set: declare it "
                           f"{row.types[0]}, or rename it if it means something else", "error")
            return
        framework = set(renderer_uniforms())
        if sets(name) or name in s.uniforms or _base(name) in s.uniforms:
            return
        declared = self.declared.get(_base(name))
        if declared is not None and declared.has_initializer:
            return
        if name.startswith("has_"):
            sampler = name[4:]
            if sampler in samplers or sampler in s.bound or (s.by_names and sampler in SAMPLER_NAMES):
                return
            options = [f"has_{x}" for x in (*samplers, *s.bound, *SAMPLER_NAMES)]
            close = _close(name, options)
            hint = f" (did you mean '{close}'?)" if close else ""
            self.add(name, f"uniform '{name}' is always 0{hint}: the renderer sets has_<sampler> to 1 only where a "
                           f"node binds a texture to sampler '{sampler}', and this program has no such sampler "
                           f"({self.where()})")
            return
        close = _close(name, (*framework, *s.uniforms), (*_course_names(), *s.uniforms))
        element = _ELEMENT.search(name)
        if element is not None:  # pointLight[1].constant: compared with the light lists' pointLights[i].constant
            pattern = f"{name[:element.start()]}[i]{name[element.end():]}"
            listed = _close(pattern, [n for n in framework if "[i]" in n])
            if listed is not None:
                close = listed.replace("[i]", element.group(0), 1)
        hint = f" (did you mean '{close}'?)" if close else ""
        setters = "the renderer does not set it" if s.by_names else "neither the renderer nor a node's uniforms set it"
        example = toml_example(name, self.active.get(name) or self.declared_type(name))
        self.add(name, f"uniform '{name}' is never set{hint}: {setters}, so it stays 0 ({self.where()}); rename it, "
                       f"give it a value in the scene (uniforms = {{ {example} }}), or give it an initializer")

    def sampler(self, name: str, type_name: str, flags: set[str]) -> None:
        s = self.setters
        bound = s.bound
        kind = bound.get(name)
        if kind is None and name in SAMPLER_ALIASES:  # material.diffuse takes the node's diffuse_texture
            kind = bound.get(SAMPLER_ALIASES[name])
        if kind is not None:
            cube = "Cube" in type_name
            if (kind == "cube") != cube:
                texture = "a cube map" if kind == "cube" else "a 2D texture"
                wanted, other = ("a cube map", "sampler2D") if cube else ("a 2D texture", "samplerCube")
                self.add(name, f"sampler '{name}' is a {type_name}, but {texture} is bound to it "
                               f"({self.where()}); bind {wanted}, or declare the sampler {other}")
            return
        if s.by_names and (name in SAMPLER_NAMES or name in SAMPLER_ALIASES):
            return
        options = SAMPLER_NAMES if s.by_names else (*bound, *SAMPLER_NAMES)
        close = _close(name, [o for o in options if o != name])
        if f"has_{name}" in flags and (close is None or close not in bound):
            return  # an optional texture, guarded by its flag
        hint = f" (did you mean '{close}'?)" if close else ""
        if s.by_names:
            what = "it is not one of the sampler names scenes usually bind"
        else:
            what = f"no node binds a texture to it (bound: {', '.join(sorted(bound)) or 'none'})"
        self.add(name, f"sampler '{name}' samples no texture{hint}: {what} ({self.where()}); bind one in the node's "
                       f"textures = {{ {name} = \"TEXTURE\" }} or rename the sampler")


def check_uniforms(
    sources: Sequence[ShaderSource], active: Mapping[str, str], setters: UniformSetters
) -> list[Diagnostic]:
    """Warnings for the active uniforms of a linked program that nothing sets.

    ``sources`` are the program's prepared stages (for the places of declarations), ``active`` the
    program's active uniforms, name -> GLSL type (``"vec3"``, ``"sampler2D"``), as the driver lists
    them (arrays without ``[0]``).
    """
    check = _Check(sources, setters, active)
    samplers = {n for n, t in active.items() if _is_sampler(t) or _is_sampler(check.declared_type(n))}
    flags = {n for n in active if n.startswith("has_")}
    for name in sorted(active, key=check.order):
        if name in samplers:
            check.sampler(name, active[name], flags)
        else:
            check.value(name, samplers)
    return check.found

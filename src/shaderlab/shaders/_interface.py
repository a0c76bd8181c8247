"""The vertex -> fragment interface, checked where Mesa links without a word.

Mesa links a vertex ``out`` that no fragment ``in`` reads (harmless, but usually a misspelling)
and a fragment ``in`` that no vertex ``out`` writes (it reads an undefined value, and other drivers
refuse to link). Both are found here from the declarations of the prepared sources, with the
places of both sides:

* plain variables match by ``layout(location = N)`` when the fragment input has one, else by name;
  then their types must be equal;
* interface blocks (``out VS_OUT { ... } vs_out;``) match by block name, and their members by name
  and type, in the same order; a plain variable never matches a block member.

Severity: an unread vertex output is a warning, a fragment input with nothing to read an error, a
type or block mismatch an error (Mesa refuses those at link time too, without saying where).
Findings about a name the driver's own link errors already name are given severity ``info`` (the
driver's message counts, ours adds the places). Limits: see :mod:`shaderlab.shaders._declarations`.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence

from shaderlab._close import close_matches
from shaderlab._lazy import lazy_pattern
from shaderlab.shaders._declarations import Declaration, InterfaceBlock, StageDeclarations, declarations
from shaderlab.shaders._diagnostics import Diagnostic
from shaderlab.shaders._source import ShaderSource, blank_comments

__all__ = ["check_colour_output", "check_interface", "check_position"]


def _diagnostic(severity: str, message: str, at: Declaration | InterfaceBlock, stage: str) -> Diagnostic:
    return Diagnostic(severity, message, at.file, at.line, at.column, at.source, message, stage)


def _hint(name: str, options: Sequence[Declaration | InterfaceBlock], what: str) -> str:
    by_name = {o.name: o for o in options}
    close = close_matches(name, list(by_name), n=1, cutoff=0.6)
    if not close:
        return ""
    other = by_name[close[0]]
    return f" (did you mean {what} '{other.name}' at {other.where}?)"


def _is_builtin(name: str) -> bool:
    return name.startswith("gl_")


class _Checker:
    def __init__(self, vs: StageDeclarations, fs: StageDeclarations, vertex_file: str, reported: Collection[str]) -> None:
        self.vs = vs
        self.fs = fs
        self.vertex_file = vertex_file
        self.reported = set(reported)
        self.found: list[Diagnostic] = []

    def add(self, severity: str, message: str, at: Declaration | InterfaceBlock, stage: str, *names: str) -> None:
        if self.reported.intersection(names):
            severity = "info"
        self.found.append(_diagnostic(severity, message, at, stage))

    def variables(self) -> None:
        outs = [d for d in self.vs.named("out") if not _is_builtin(d.name)]
        ins = [d for d in self.fs.named("in") if not _is_builtin(d.name)]
        members = {m.name: b for b in self.vs.blocks_of("out") for m in b.members}
        used: set[int] = set()
        for fin in ins:
            if fin.location is not None:
                match = next((o for o in outs if o.location == fin.location), None)
                if match is None:
                    match = next((o for o in outs if o.name == fin.name and o.location is None), None)
            else:
                match = next((o for o in outs if o.name == fin.name), None)
            if match is None:
                unmatched = [o for o in outs if id(o) not in used and o.name not in {i.name for i in ins}]
                at = f" at location {fin.location}" if fin.location is not None else ""
                if fin.name in members:
                    hint = (f" (the vertex shader has '{fin.name}' as a member of block '{members[fin.name].name}' "
                            f"at {members[fin.name].where}; a plain variable does not match a block member)")
                else:
                    hint = _hint(fin.name, unmatched, "the vertex output")
                self.add("error", f"fragment input '{fin.name}' ({fin.type}){at} has no matching vertex output"
                         f"{hint}: Mesa links it and reads an undefined value, other drivers refuse to link; "
                         f"declare 'out {fin.type.split('[')[0]} {fin.name};' in {self.vertex_file} or fix the name",
                         fin, "fragment", fin.name)
                continue
            used.add(id(match))
            if match.type != fin.type and not _sizes_differ_only_by_macro(match.type, fin.type):
                self.add("error", f"fragment input '{fin.name}' is {fin.type} but the vertex output '{match.name}' "
                         f"({match.where}) is {match.type}; declare both with the same type",
                         fin, "fragment", fin.name, match.name)
        for out in outs:
            if id(out) in used:
                continue
            unread = [i for i in ins if i.name not in {o.name for o in outs}]
            self.add("warning", f"vertex output '{out.name}' ({out.type}) is never read: the fragment shader has "
                     f"no input of that name{_hint(out.name, unread, 'the fragment input')}, so the value is "
                     "computed for nothing (Mesa links this silently)", out, "vertex", out.name)

    def blocks(self) -> None:
        outs = {b.name: b for b in self.vs.blocks_of("out") if not _is_builtin(b.name)}
        ins = {b.name: b for b in self.fs.blocks_of("in") if not _is_builtin(b.name)}
        for name, fin in ins.items():
            out = outs.get(name)
            if out is None:
                spare = [b for n, b in outs.items() if n not in ins]
                self.add("error", f"fragment input block '{name}' has no matching vertex output block"
                         f"{_hint(name, spare, 'the vertex block')}: blocks match by block name (not instance "
                         f"name); declare 'out {name} {{ ... }}' in {self.vertex_file} with the same members",
                         fin, "fragment", name)
            else:
                self.members(out, fin)
        for name, out in outs.items():
            if name not in ins:
                spare = [b for n, b in ins.items() if n not in outs]
                self.add("warning", f"vertex output block '{name}' is never read: the fragment shader declares no "
                         f"'in {name} {{ ... }}'{_hint(name, spare, 'the fragment block')}, so its members are "
                         "computed for nothing (Mesa links this silently)", out, "vertex", name)

    def members(self, out: InterfaceBlock, fin: InterfaceBlock) -> None:
        name = out.name
        vertex = {m.name: m for m in out.members}
        fragment = {m.name: m for m in fin.members}
        for member in fin.members:
            match = vertex.get(member.name)
            if match is None:
                hint = _hint(member.name, [m for m in out.members if m.name not in fragment], "the vertex member")
                self.add("error", f"interface block '{name}': member '{member.name}' ({member.type}) is not in "
                         f"the vertex shader's block at {out.where}{hint}; both blocks need the same members "
                         "in the same order", member, "fragment", name, member.name)
            elif match.type != member.type and not _sizes_differ_only_by_macro(match.type, member.type):
                self.add("error", f"interface block '{name}': member '{member.name}' is {member.type} here but "
                         f"{match.type} in the vertex shader's block ({match.where}); declare both the same way",
                         member, "fragment", name, member.name)
        for member in out.members:
            if member.name not in fragment:
                self.add("error", f"interface block '{name}': member '{member.name}' ({member.type}) of the vertex "
                         f"shader's block ({member.where}) is missing from this block; both blocks need the "
                         "same members in the same order", fin, "fragment", name, member.name)
        common_v = [m.name for m in out.members if m.name in fragment]
        common_f = [m.name for m in fin.members if m.name in vertex]
        if common_v != common_f:
            self.add("error", f"interface block '{name}': members are in another order than in the vertex shader's "
                     f"block at {out.where} (vertex: {', '.join(common_v)}; fragment: {', '.join(common_f)}); "
                     "both blocks need the same members in the same order", fin, "fragment", name)


def _sizes_differ_only_by_macro(a: str, b: str) -> bool:
    """``vec3[N]`` against ``vec3[4]``: a size that is a name may well be the same number."""
    base_a, _, size_a = a.partition("[")
    base_b, _, size_b = b.partition("[")
    if base_a != base_b or not size_a or not size_b:
        return False
    return not (size_a.rstrip("]").isdigit() and size_b.rstrip("]").isdigit())


def check_interface(
    vertex: ShaderSource, fragment: ShaderSource, reported: Collection[str] = ()
) -> list[Diagnostic]:
    """Mismatches between the vertex shader's outputs and the fragment shader's inputs.

    ``reported`` holds names that the driver's link log already complains about: findings about
    them become ``info``. Each diagnostic is placed at one declaration and names the other's
    ``file:line``; its ``stage`` is the stage of the place.
    """
    checker = _Checker(declarations(vertex), declarations(fragment), vertex.files[0], reported)
    checker.variables()
    checker.blocks()
    return checker.found


_POSITION = lazy_pattern(r"\bgl_Position\b")
_MAIN = lazy_pattern(r"\bvoid\s+main\s*\(")


def check_position(vs: ShaderSource) -> list[Diagnostic]:
    """An error when a vertex shader never mentions ``gl_Position``: every vertex then lands at an
    undefined place and nothing, or garbage, is drawn, yet drivers compile and link it silently.

    Any mention outside comments counts (a macro, a redeclared ``gl_PerVertex``), so the check
    never refuses a shader that writes it some way; the error points at ``main``.
    """
    if vs.stage != "vertex" or _POSITION.search(blank_comments(vs.text)):
        return []
    code = blank_comments(vs.originals[0])
    found = _MAIN.search(code)
    line = code.count("\n", 0, found.start()) + 1 if found else None
    column = found.start() - (code.rfind("\n", 0, found.start()) + 1) + 1 if found else None
    message = ("the vertex shader never writes gl_Position, so where its vertices land is undefined and nothing (or "
               "garbage) is drawn; set it in main(), e.g. gl_Position = vertex_world_to_clip * "
               "vertex_model_to_world * vec4(vertex, 1.0);")
    return [Diagnostic("error", message, vs.files[0], line, column, 0, message, "vertex")]


_LEGACY_OUTPUT = lazy_pattern(r"\bgl_Frag(?:Color|Data)\b")


def check_colour_output(fs: ShaderSource) -> list[Diagnostic]:
    """A warning when a fragment shader writes no colour: it declares no ``out`` (and uses no
    ``gl_FragColor``), or names its outputs nowhere but in their declarations. The driver links it
    silently and each pixel gets whatever the framebuffer held: random colours.

    Any mention outside comments counts as a write (an assignment, a swizzle, an ``out`` argument,
    a macro), so the check never warns about a shader that writes its output some way; it points
    at the output's declaration, or at ``main`` when there is none.
    """
    if fs.stage != "fragment":
        return []
    code = blank_comments(fs.text)
    if "gl_Frag" in code and _LEGACY_OUTPUT.search(code):  # a word test first: \b tries every character
        return []
    outputs = declarations(fs).named("out")
    if not outputs:
        main = blank_comments(fs.originals[0])
        found = _MAIN.search(main)
        line = main.count("\n", 0, found.start()) + 1 if found else None
        column = found.start() - (main.rfind("\n", 0, found.start()) + 1) + 1 if found else None
        message = ("the fragment shader declares no colour output, so every pixel it draws gets an undefined "
                   "(random) colour; declare one and set it in main(), e.g. out vec4 frag_colour; ... "
                   "frag_colour = vec4(1.0);")
        return [Diagnostic("warning", message, fs.files[0], line, column, 0, message, "fragment")]
    written = [d for d in outputs if _mentions(code, d.name, 2) > 1]
    if written:
        return []
    first = outputs[0]
    names = " and ".join(f"'{d.name}'" for d in outputs)
    message = (f"the fragment shader never sets its colour output {names}, so every pixel it draws gets an "
               f"undefined (random) colour; assign it in main(), e.g. {first.name} = vec4(1.0);")
    return [_diagnostic("warning", message, first, "fragment")]


def _mentions(code: str, name: str, enough: int) -> int:
    """How many times ``name`` stands in ``code`` as a whole word, counted up to ``enough``: found
    with :meth:`str.find`, which a 10 MB shader of comments makes worth it over a ``\\b`` regex."""
    count, at = 0, code.find(name)
    while at >= 0 and count < enough:
        end = at + len(name)
        if not (at and (code[at - 1].isalnum() or code[at - 1] == "_")) and not (
                end < len(code) and (code[end].isalnum() or code[end] == "_")):
            count += 1
        at = code.find(name, end)
    return count

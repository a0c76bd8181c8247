"""Hints from the compiler's own words (issue 19): a missing ``;`` pointed at the end of the line
before, a misspelt name answered with the name meant, in every driver format the parser knows.

The Mesa lines were recorded here (Mesa 22.3.6 llvmpipe) and the glslang lines with
glslangValidator 12.0.0, from the files below; the NVIDIA, AMD and Apple lines are written in those
drivers' formats for the same places (NVIDIA's ``at token``, AMD's ``#132`` and ``#202``, Apple's
``Use of undeclared identifier`` as their logs print them). The real compiles through ``shaderlab
check`` are in tests/test_check.py (the ``missing_semicolon`` and ``misspelt_function`` cases).
"""

from __future__ import annotations

import io
from pathlib import Path

import pytest

from shaderlab._diagnostic import Hint
from shaderlab.shaders import format_diagnostics, load_source, parse_log

# Line 6 starts with a type; line 5 lacks its ';' (a comment after it, a blank line between).
SEMICOLON = """\
#version 410
out vec4 c;
void main()
{
    float x = 1.0 // one
\t
    vec3 n = vec3(x);
    c = vec4(n, 1.0);
}
"""
SEMICOLON_LINE = 7

MISSPELT = """\
#version 410
in vec3 nrm;
uniform vec3 light_position;
out vec4 c;
float lambert(vec3 n) { return max(n.z, 0.0); }
void main()
{
    vec3 n = normalise(nrm) + light_postion * lamberd(nrm);
    c = vec4(n, 1.0);
}
"""


def _source(tmp_path: Path, text: str, name: str = "a.frag"):
    (tmp_path / name).write_text(text)
    return load_source(tmp_path / name)


@pytest.mark.parametrize(
    ("log", "message"),
    [
        pytest.param("0:7(2): error: syntax error, unexpected BASIC_TYPE_TOK, expecting ',' or ';'\n",
                     "syntax error, unexpected BASIC_TYPE_TOK (a type name), expecting ',' or ';'", id="mesa"),
        pytest.param('0(7) : error C0000: syntax error, unexpected type identifier, expecting \',\' or \';\' '
                     'at token "vec3"\n',
                     'C0000: syntax error, unexpected type identifier, expecting \',\' or \';\' at token "vec3"',
                     id="nvidia"),
        pytest.param('ERROR: 0:7: error(#132) Syntax error: "vec3" parse error\n',
                     '#132: Syntax error: "vec3" parse error', id="amd"),
        pytest.param("ERROR: 0:7: '' :  syntax error, unexpected VEC3, expecting COMMA or SEMICOLON\n",
                     "'' :  syntax error, unexpected VEC3 (the type name 'vec3'), expecting COMMA (',') or "
                     "SEMICOLON (';')", id="glslang"),
        pytest.param("ERROR: 0:7: 'vec3' : syntax error: syntax error\n", "'vec3' : syntax error: syntax error",
                     id="apple"),
    ],
)
def test_a_missing_semicolon_points_at_the_end_of_the_line_before(tmp_path: Path, log: str, message: str) -> None:
    source = _source(tmp_path, SEMICOLON)
    (d,) = parse_log(log, source)
    assert (d.file, d.line, d.message) == (source.files[0], SEMICOLON_LINE, message)
    # Just past "1.0": the comment after it and the blank line between do not count.
    assert d.hint == Hint("missing ';' at the end of line 5?", source.files[0], 5, 18, 0)
    assert d.raw == log.rstrip("\n")  # the driver's words, kept


def test_the_hint_shows_under_the_message_with_its_own_line_and_caret(tmp_path: Path) -> None:
    source = _source(tmp_path, SEMICOLON)
    log = "0:7(2): error: syntax error, unexpected BASIC_TYPE_TOK, expecting ',' or ';'\n"
    assert format_diagnostics(parse_log(log, source), source).splitlines() == [
        f"{source.files[0]}:7:5: error: syntax error, unexpected BASIC_TYPE_TOK (a type name), expecting ',' or ';'",
        "    vec3 n = vec3(x);",
        "    ^",
        f"{source.files[0]}:5:18: hint: missing ';' at the end of line 5?",
        "    float x = 1.0 // one",
        "                 ^",
    ]


@pytest.mark.parametrize("ending", [";", "{", "}", ",", "("])
def test_no_semicolon_hint_after_a_line_that_ends_so(tmp_path: Path, ending: str) -> None:
    source = _source(tmp_path, SEMICOLON.replace("1.0 // one", f"1.0{ending} // one"))
    (d,) = parse_log("0:7(2): error: syntax error, unexpected BASIC_TYPE_TOK, expecting ',' or ';'\n", source)
    assert d.hint is None and "(a type name)" in d.message


def test_no_semicolon_hint_after_a_preprocessor_line(tmp_path: Path) -> None:
    text = "#version 410\nout vec4 c;\n#define K 1.0 \\\n    + 2.0\nvec3 n;\nvoid main() { c = vec4(K); }\n"
    source = _source(tmp_path, text)
    (d,) = parse_log("ERROR: 0:5: 'vec3' : syntax error: syntax error\n", source)
    assert (d.line, d.hint) == (5, None)


@pytest.mark.parametrize(
    "log",
    [
        pytest.param("0:7(8): error: syntax error, unexpected NEW_IDENTIFIER, expecting ',' or ';'\n", id="mesa-column"),
        pytest.param('0(7) : error C0000: syntax error, unexpected identifier, expecting \',\' or \';\' at token "n"\n',
                     id="nvidia-token"),
        pytest.param("ERROR: 0:7: '' :  syntax error, unexpected IDENTIFIER, expecting COMMA or SEMICOLON\n",
                     id="glslang-kind"),
        pytest.param("ERROR: 0:7: error(#132) Syntax error: parse error\n", id="no-token-named"),
    ],
)
def test_no_semicolon_hint_when_the_error_is_not_at_the_first_token(tmp_path: Path, log: str) -> None:
    source = _source(tmp_path, SEMICOLON)
    (d,) = parse_log(log, source)
    assert (d.line, d.hint) == (SEMICOLON_LINE, None)


@pytest.mark.parametrize(
    ("token", "words"),
    [("NEW_IDENTIFIER", "a name"), ("IDENTIFIER", "a name"), ("VOID_TOK", "the type name 'void'"), ("CONST_TOK", "the keyword 'const'"),
     ("RETURN", "the keyword 'return'"), ("FLOATCONSTANT", "a number"), ("INC_OP", "'++'"),
     ("TYPE_IDENTIFIER", "a struct type name")],
)
def test_mesa_token_names_get_words(token: str, words: str) -> None:
    (d,) = parse_log(f"0:3(1): error: syntax error, unexpected {token}, expecting ',' or ';'\n",
                     _text_source("#version 410\nout vec4 c\nvoid main() {}\n"))
    assert d.message == f"syntax error, unexpected {token} ({words}), expecting ',' or ';'"


def test_quoted_source_text_is_not_read_as_a_token_name() -> None:
    (d,) = parse_log('0(3) : error C0000: syntax error, unexpected identifier, expecting \',\' or \';\' '
                     'at token "RETURN"\n', _text_source("#version 410\nfloat f()\nRETURN x;\n"))
    assert d.message.endswith('at token "RETURN"')


def _text_source(text: str):
    from shaderlab.shaders import preprocess

    return preprocess(text, "t.frag", "fragment")


# -- did you mean -------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("log", "column"),
    [
        pytest.param("0:8(11): error: no function with name 'normalise'\n0:8(28): error: `light_postion' undeclared\n"
                     "0:8(44): error: no function with name 'lamberd'\n", (14, 31, 47), id="mesa"),
        pytest.param('0(8) : error C1115: unable to find compatible overloaded function "normalise(vec3)"\n'
                     '0(8) : error C1008: undefined variable "light_postion"\n'
                     '0(8) : error C1008: undefined variable "lamberd"\n', (14, 31, 47), id="nvidia"),
        pytest.param("ERROR: 0:8: error(#202) No matching overloaded function found: normalise\n"
                     "ERROR: 0:8: error(#143) Undeclared identifier: light_postion\n"
                     "ERROR: 0:8: error(#202) No matching overloaded function found lamberd\n", (14, 31, 47), id="amd"),
        pytest.param("ERROR: 0:8: 'normalise' : no matching overloaded function found \n"
                     "ERROR: 0:8: 'light_postion' : undeclared identifier \n"
                     "ERROR: 0:8: 'lamberd' : no matching overloaded function found \n", (14, 31, 47), id="glslang"),
        pytest.param("ERROR: 0:8: Use of undeclared identifier 'normalise'\n"
                     "ERROR: 0:8: Use of undeclared identifier 'light_postion'\n"
                     "ERROR: 0:8: Use of undeclared identifier 'lamberd'\n", (14, 31, 47), id="apple"),
    ],
)
def test_an_undeclared_name_gets_the_close_builtin_or_own_name(tmp_path: Path, log: str,
                                                                 column: tuple[int, ...]) -> None:
    source = _source(tmp_path, MISSPELT)
    diagnostics = parse_log(log, source)
    hints = [d.hint for d in diagnostics]
    # A built-in function, the program's own uniform, the program's own function (a call, so
    # functions are searched, whatever word the driver used).
    assert hints == [Hint(f"did you mean '{name}'?", source.files[0], 8, col, 0)
                     for name, col in zip(("normalize", "light_position", "lambert"), column, strict=True)]


def test_the_did_you_mean_shows_under_the_caret(tmp_path: Path) -> None:
    source = _source(tmp_path, MISSPELT)
    text = format_diagnostics(parse_log("0:8(11): error: no function with name 'normalise'\n", source), source)
    assert text.splitlines() == [
        f"{source.files[0]}:8:14: error: no function with name 'normalise'",
        "    vec3 n = normalise(nrm) + light_postion * lamberd(nrm);",
        "             ^",
        f"{source.files[0]}:8:14: hint: did you mean 'normalize'?",
    ]


@pytest.mark.parametrize(
    "log",
    [
        # pow exists: the arguments are wrong, and no other name is meant
        pytest.param("ERROR: 0:8: error(#202) No matching overloaded function found: pow\n", id="exists"),
        pytest.param("0:8(11): error: `quite_unlike_anything' undeclared\n", id="nothing-close"),
        # nrm is declared: an undeclared nrm is out of scope, not misspelt
        pytest.param("0:8(11): error: `nrm' undeclared\n", id="declared"),
    ],
)
def test_no_suggestion_for_a_name_that_exists_or_is_far_from_all(tmp_path: Path, log: str) -> None:
    (d,) = parse_log(log, _source(tmp_path, MISSPELT))
    assert d.hint is None


def test_a_warning_gets_no_hint_and_a_log_without_source_none(tmp_path: Path) -> None:
    log = "0:8(11): warning: `normalise' undeclared\n"
    assert parse_log(log, _source(tmp_path, MISSPELT))[0].hint is None
    assert parse_log("0:8(11): error: no function with name 'normalise'\n")[0].hint is None


def test_the_first_names_of_a_long_log_are_looked_up_each_once(tmp_path: Path) -> None:
    from shaderlab.shaders._hints import MAX_LOOKUPS

    names = [f"light_position{i}" for i in range(MAX_LOOKUPS + 2)]
    text = "#version 410\n" + "".join(f"uniform vec3 {n};\n" for n in names) + "void main()\n{\n"
    misspelt = [n.replace("position", "postion") for n in names]
    text += "".join(f"    vec3 v{i} = {m};\n" for i, m in enumerate(misspelt)) + "}\n"
    source = _source(tmp_path, text)
    first = len(names) + 4
    log = "".join(f"0:{first + i}(10): error: `{m}' undeclared\n" for i, m in enumerate(misspelt))
    hints = [d.hint.message if d.hint else None for d in parse_log(log + log, source)]
    wanted = [f"did you mean '{n}'?" for n in names[:MAX_LOOKUPS]] + [None, None]
    assert hints == wanted + wanted  # a name met again keeps its suggestion


def test_hints_name_the_included_file(tmp_path: Path) -> None:
    from shaderlab.shaders import LINE_STRIDE

    (tmp_path / "lib.glsl").write_text("float lit(vec3 n)\n{\n    float k = max(n.z, 0.0)\n    return k;\n}\n")
    source = _source(tmp_path, '#version 410\n#include "lib.glsl"\nout vec4 c;\nvoid main() { c = vec4(lit(vec3(1.0))); }\n')
    (d,) = parse_log(f"0:{LINE_STRIDE + 4}(2): error: syntax error, unexpected RETURN, expecting ',' or ';'\n", source)
    assert (d.file, d.line) == (source.files[1], 4)
    assert d.hint == Hint("missing ';' at the end of line 3?", source.files[1], 3, 28, 1)


# -- the program's own names --------------------------------------------------------------------


def test_declared_names_of_a_stage(tmp_path: Path) -> None:
    from shaderlab.shaders._names import declared_names

    source = _source(tmp_path, """\
#version 410
#define SCALE 2.0
struct Light { vec3 position; float power; };
layout(location = 0) in vec3 vertex;
uniform Light lights[2], sun;
uniform Matrices { mat4 view; } matrices;
out vec3 shade;
// float not_this_one;
vec3 tint(vec3 colour, float amount[2]) { return colour * amount[0]; }
void main()
{
    float a = 1.0, b[2] = float[2](0.0, 1.0), c;
    for (int i = 0; i < 2; ++i) a += b[i];
    shade = tint(vec3(a), b) * SCALE + vec3(float(c));
}
""", "a.vert")
    names = declared_names(source)
    assert names.functions == {"Light", "tint", "main"}
    assert names.variables == {"SCALE", "position", "power", "vertex", "lights", "sun", "view", "matrices", "shade",
                               "colour", "amount", "a", "b", "c", "i"}


def test_the_builtin_tables_hold_each_name_once() -> None:
    from shaderlab.shaders._builtins import FUNCTIONS, KEYWORDS, TYPES, VARIABLES

    everything = [*FUNCTIONS, *VARIABLES, *TYPES, *KEYWORDS]
    assert len(everything) == len(set(everything))
    assert all(name.startswith("gl_") for name in VARIABLES)
    assert {"normalize", "texture", "dFdx", "EmitVertex", "inversesqrt"} <= set(FUNCTIONS)
    assert {"gl_Position", "gl_FragCoord", "gl_MaxViewports", "gl_FragColor"} <= set(VARIABLES)


_STAGE_HEADS = {
    "vertex": "", "tess_control": "layout(vertices = 1) out;\n",
    "tess_evaluation": "layout(triangles) in;\n", "geometry": "layout(points) in;\nlayout(points, max_vertices = 1) out;\n",
    "fragment": "",
}


@pytest.mark.gpu
def test_the_builtin_tables_are_what_mesa_knows_in_version_410(ctx) -> None:
    """Each table name used in every stage of a ``#version 410`` (core) shader: the names Mesa
    reports as unknown in every stage are exactly the tables' compatibility-only names, so a
    misspelt entry, or a core name the tables file as compatibility-only, fails here."""
    from shaderlab.gl._infolog import build_logs
    from shaderlab.shaders._builtins import COMPATIBILITY_FUNCTIONS, COMPATIBILITY_VARIABLES, FUNCTIONS, VARIABLES

    def unknown_everywhere(names: tuple[str, ...], use: str) -> set[str]:
        unknown = set(names)
        body = "\n".join(use.format(name) for name in names)
        for stage, head in _STAGE_HEADS.items():
            logs = build_logs(ctx, [(stage, f"#version 410\n{head}void main()\n{{\n{body}\n}}\n")])
            assert logs is not None
            found = set()
            for d in parse_log(logs.stages[stage]):
                if d.line is not None and ("no function with name" in d.message or "undeclared" in d.message):
                    found.add(names[d.line - head.count("\n") - 4])
            unknown &= found
        return unknown

    assert unknown_everywhere(FUNCTIONS, "{}();") == set(COMPATIBILITY_FUNCTIONS)
    assert unknown_everywhere(VARIABLES, "{};") == set(COMPATIBILITY_VARIABLES)


# -- the viewer's Log ---------------------------------------------------------------------------


def test_the_log_keeps_a_hint_with_its_message() -> None:
    from shaderlab.app._log import hint_location, split_messages

    text = ("program 'p' failed to compile:\n"
            "/p/a.frag:7:5: error: syntax error, unexpected BASIC_TYPE_TOK (a type name), expecting ',' or ';'\n"
            "    vec3 n = vec3(x);\n"
            "    ^\n"
            "/p/a.frag:5:18: hint: missing ';' at the end of line 5?\n"
            "    float x = 1.0\n"
            "                 ^\n"
            "/p/a.frag:8:9: error: `n' undeclared\n"
            "(program 'p' keeps drawing its last good version)")
    blocks = split_messages(text)
    assert [len(b) for b in blocks] == [1, 6, 2]
    assert hint_location(blocks[1][3]) == ("/p/a.frag", 5)
    assert hint_location(blocks[1][0]) is None and hint_location("    hint: x") is None


@pytest.mark.gpu
def test_a_failed_compile_in_the_log_shows_its_hint_with_the_diagnostic(ctx, tmp_path: Path) -> None:
    """What the viewer logs for a failed compile (its reload path: the error's text), read back as
    the Log panel splits it: the first error's block holds the hint, at the file and line."""
    from shaderlab.app._log import LogBuffer, hint_location, line_location, split_messages
    from shaderlab.gl import Program

    vertex, fragment = tmp_path / "p.vert", tmp_path / "p.frag"
    vertex.write_text("#version 410\nvoid main() { gl_Position = vec4(0.0); }\n")
    fragment.write_text(SEMICOLON)
    program = Program(ctx, vertex, fragment, "p", strict=False)
    assert program.error is not None
    log = LogBuffer(io.StringIO())
    log.add("error", f"{program.error}\n(program 'p' draws with 'fallback' until it compiles)")
    blocks = split_messages(log.entries[-1].text)
    first = next(b for b in blocks if line_location(b[0]) is not None)
    assert line_location(first[0]) == (str(fragment), SEMICOLON_LINE)
    hints = [line for line in first if hint_location(line) is not None]
    assert hints == [f"{fragment}:5:18: hint: missing ';' at the end of line 5?"]

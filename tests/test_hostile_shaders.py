"""Hostile shader text: nothing shaderlab's own preprocessing does can blow the stack or freeze.

Each case is a file a fuzzer (or a stray paste) saved into a live view: it must end as one clear
error at the file and line, in bounded time, or be read correctly. No GL here.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from shaderlab.errors import ShaderError
from shaderlab.shaders import Diagnostic, declarations, format_diagnostics, parse_log, preprocess
from shaderlab.shaders._conditionals import MAX_EXPANDED_TOKENS, MAX_EXPRESSION_DEPTH, ConditionStack
from shaderlab.shaders._preprocess import MAX_INCLUDE_DEPTH


def _error(text: str, tmp_path: Path, name: str = "x.frag") -> str:
    with pytest.raises(ShaderError) as info:
        preprocess(text, str(tmp_path / name), "fragment")
    return str(info.value)


@pytest.mark.parametrize("expression", ["!" * 5000 + "0", "-" * 5000 + "1", "(" * 5000 + "1" + ")" * 5000,
                                        "~" * 3000 + "+" * 3000 + "1"])
def test_a_deeply_nested_if_expression_is_an_error_at_its_line(tmp_path: Path, expression: str) -> None:
    message = _error(f"#version 410\nfloat a;\n#if {expression}\n#endif\nvoid main() {{}}\n", tmp_path)
    assert message.startswith(f"{tmp_path / 'x.frag'}:3: error: this #if nests operators or parentheses "
                              f"more than {MAX_EXPRESSION_DEPTH} deep")


def test_nesting_within_the_budget_is_still_evaluated(tmp_path: Path) -> None:
    depth = MAX_EXPRESSION_DEPTH - 1
    stack = ConditionStack(410, "")
    stack.directive("if", "(" * depth + "2 - 2" + ")" * depth)
    assert stack.active is False
    stack.directive("else", "")
    assert stack.active is True


def test_an_exponentially_growing_macro_is_an_error_not_a_freeze(tmp_path: Path) -> None:
    macros = "".join(f"#define M{i} (M{i + 1} + M{i + 1})\n" for i in range(40)) + "#define M40 1\n"
    message = _error(f"#version 410\n{macros}#if M0\n#endif\nvoid main() {{}}\n", tmp_path)
    assert message.startswith(f"{tmp_path / 'x.frag'}:43: error: this #if expands to more than "
                              f"{MAX_EXPANDED_TOKENS} tokens")


def test_a_macro_that_grows_only_in_a_skipped_branch_is_not_evaluated(tmp_path: Path) -> None:
    macros = "".join(f"#define M{i} (M{i + 1} + M{i + 1})\n" for i in range(40)) + "#define M40 1\n"
    text = f"#version 410\n{macros}#if 1\n#elif M0\n#endif\n#if 0\n#if M0\n#endif\n#endif\nvoid main() {{}}\n"
    assert "void main" in preprocess(text, str(tmp_path / "x.frag"), "fragment").text


def test_long_but_flat_expressions_are_evaluated(tmp_path: Path) -> None:
    stack = ConditionStack(410, "")
    stack.directive("if", " * ".join(["1"] * 50_000) + " - 1")
    assert stack.active is False


def test_sixty_thousand_nested_ifs_are_followed_to_the_innermost(tmp_path: Path) -> None:
    n = 60_000
    (tmp_path / "deep.glsl").write_text("uniform float from_deep;\n")
    text = "#version 410\n" + "#if 1\n" * n + '#include "deep.glsl"\n' + "#endif\n" * n
    text += "#if 1\n" * 1000 + "#if 0\n" + "uniform float skipped;\n" + "#endif\n" * 1001 + "void main() {}\n"
    source = preprocess(text, str(tmp_path / "x.frag"), "fragment")
    assert "uniform float from_deep;" in source.text and len(source.files) == 2
    names = [d.name for d in declarations(source).variables]
    assert "from_deep" in names and "skipped" not in names


def test_a_deep_include_chain_is_an_error_naming_the_chain(tmp_path: Path) -> None:
    for i in range(1200):
        (tmp_path / f"f{i}.glsl").write_text(f'#include "f{i + 1}.glsl"\n' if i < 1199 else "float x;\n")
    message = _error('#version 410\n#include "f0.glsl"\nvoid main() {}\n', tmp_path)
    last = MAX_INCLUDE_DEPTH - 1
    assert message.startswith(f"{tmp_path / f'f{last}.glsl'}:1:11: error: #include nested more than "
                              f"{MAX_INCLUDE_DEPTH} deep: {tmp_path / 'x.frag'} -> f0.glsl -> f1.glsl -> f2.glsl -> ")
    assert f"f{last}.glsl -> f{last + 1}.glsl; include the files side by side" in message


def test_an_include_chain_within_the_limit_works(tmp_path: Path) -> None:
    for i in range(MAX_INCLUDE_DEPTH - 1):
        last = i == MAX_INCLUDE_DEPTH - 2
        (tmp_path / f"f{i}.glsl").write_text("float deepest;\n" if last else f'#include "f{i + 1}.glsl"\n')
    source = preprocess('#version 410\n#include "f0.glsl"\nvoid main() {}\n', str(tmp_path / "x.frag"), "fragment")
    assert "float deepest;" in source.text


def test_an_include_name_longer_than_the_file_system_allows(tmp_path: Path) -> None:
    name = "a" * 300 + ".glsl"
    message = _error(f'#version 410\n#include "{name}"\nvoid main() {{}}\n', tmp_path)
    assert message.startswith(f"{tmp_path / 'x.frag'}:2: error: malformed #include: the file name holds a part "
                              "305 bytes long, longer than file systems allow (255 bytes")


def test_a_nul_byte_is_an_error_at_its_line_and_column(tmp_path: Path) -> None:
    message = _error("#version 410\nvoid main() {\n  float a\0 = 1.0;\n}\n", tmp_path)
    assert message.startswith(f"{tmp_path / 'x.frag'}:3:10: the shader file holds a NUL byte")
    (tmp_path / "inc.glsl").write_text("float a;\n\n\0\n")
    message = _error('#version 410\n#include "inc.glsl"\nvoid main() {}\n', tmp_path)
    assert message.startswith(f"{tmp_path / 'inc.glsl'}:3:1: the shader file holds a NUL byte")


def test_a_far_line_of_a_huge_main_file_is_not_taken_for_an_included_file(tmp_path: Path) -> None:
    (tmp_path / "inc.glsl").write_text("float inc_a;\n" * 60)
    filler = "float pad;\n" * 1_000_060
    text = '#version 410\n#include "inc.glsl"\n' + filler + "void main() {}\n"
    source = preprocess(text, str(tmp_path / "x.frag"), "fragment")
    assert source.stride > 1_000_062
    # The driver counts the main file's own lines; line 1,000,051 is the main file's.
    (main_error,) = parse_log("0:1000051(7): error: `pad' redeclared\n", source)
    assert (main_error.file, main_error.line) == (str(tmp_path / "x.frag"), 1_000_051)
    # And a line of the include is still mapped to it, at the new stride.
    (inc_error,) = parse_log(f"0:{source.stride + 51}(7): error: `inc_a' redeclared\n", source)
    assert (inc_error.file, inc_error.line) == (str(tmp_path / "inc.glsl"), 51)
    assert f"#line {source.stride + 1} 1" in source.text


def test_many_compile_errors_are_mapped_and_the_shown_list_is_capped(tmp_path: Path) -> None:
    n = 20_000
    text = "#version 410\n" + "".join(f"float a{i} = b{i};\n" for i in range(n)) + "void main() {}\n"
    source = preprocess(text, str(tmp_path / "x.frag"), "fragment")
    log = "".join(f"0:{i + 2}(11): error: `b{i}' undeclared\n" for i in range(n))
    found = parse_log(log, source)
    assert len(found) == n and (found[-1].line, found[-1].column) == (n + 1, 11)
    shown = format_diagnostics(found, source)
    assert shown.count("error: `b") == 100
    assert shown.endswith(f"... and {n - 100} more ({n - 100} errors); the first 100 are shown above")
    few = [Diagnostic("warning", "w", None, None, None, None, "w")] * 3
    assert format_diagnostics(few) == "warning: w\nwarning: w\nwarning: w"

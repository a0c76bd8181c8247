"""The checks no driver makes, on strings: declarations, the vertex -> fragment interface, uniforms
nothing sets, and the preprocessor conditions both of them respect. No GL context needed."""

from __future__ import annotations

import pytest

from shaderlab.shaders import (
    UniformSetters,
    check_interface,
    check_uniforms,
    declarations,
    preprocess,
)
from shaderlab.shaders._conditionals import ConditionStack, evaluate


def vs(body: str, defines: dict[str, object] | None = None):
    return preprocess("#version 410\n" + body, "a.vert", "vertex", defines=defines)  # type: ignore[arg-type]


def fs(body: str, defines: dict[str, object] | None = None):
    return preprocess("#version 410\n" + body, "a.frag", "fragment", defines=defines)  # type: ignore[arg-type]


def found(diagnostics):
    return [(d.file, d.line, d.column, d.severity, d.message) for d in diagnostics]


# --- declarations --------------------------------------------------------------------------------


def test_declarations_with_qualifiers_arrays_blocks_and_places() -> None:
    source = vs(
        "layout (location = 0) in vec3 vertex;\n"
        "flat out int id;\n"
        "layout(location = 2) smooth out vec3 a, b[2];\n"
        "uniform float k = 2.0, j;\n"
        "out VS_OUT {\n\tvec3 n;\n\tflat int m[3];\n} vs_out;\n"
        "layout(std140) uniform Lights { vec4 colours[4]; };\n"
        "float helper(in vec3 x, out vec3 y) { vec3 inside; return 1.0; }\n"
        "void main() {}\n"
    )
    got = declarations(source)
    assert [(d.storage, d.type, d.name, d.location, d.line, d.column) for d in got.variables] == [
        ("in", "vec3", "vertex", 0, 2, 31),
        ("out", "int", "id", None, 3, 14),
        ("out", "vec3", "a", 2, 4, 38),
        ("out", "vec3[2]", "b", 2, 4, 41),
        ("uniform", "float", "k", None, 5, 15),
        ("uniform", "float", "j", None, 5, 24),
    ]
    assert [d.has_initializer for d in got.named("uniform")] == [True, False]
    (block, lights) = got.blocks
    assert (block.storage, block.name, block.instance, block.line, block.column) == ("out", "VS_OUT", "vs_out", 6, 5)
    assert [(m.type, m.name, m.line) for m in block.members] == [("vec3", "n", 7), ("int[3]", "m", 8)]
    assert (lights.storage, lights.name, lights.instance) == ("uniform", "Lights", None)


def test_declarations_in_skipped_branches_and_comments_are_not_there() -> None:
    body = "#if 0\nout vec3 never;\n#endif\n// out vec3 comment;\n/* out vec3 block; */\n#ifdef FOG\nout float fog;\n#endif\n"
    assert [d.name for d in declarations(vs(body)).variables] == []
    assert [d.name for d in declarations(vs(body, {"FOG": True})).variables] == ["fog"]


def test_declarations_in_included_files_have_their_file(tmp_path) -> None:
    (tmp_path / "io.glsl").write_text("// the interface\nout vec3 shade;\n")
    (tmp_path / "a.vert").write_text('#version 410\n#include "io.glsl"\nvoid main() {}\n')
    from shaderlab.shaders import load_source

    (d,) = declarations(load_source(tmp_path / "a.vert")).variables
    assert (d.name, d.file, d.line, d.column) == ("shade", str(tmp_path / "io.glsl"), 2, 10)


def test_varying_is_out_in_a_vertex_and_in_in_a_fragment_shader() -> None:
    assert declarations(vs("varying vec3 v;\n")).variables[0].storage == "out"
    assert declarations(fs("varying vec3 v;\n")).variables[0].storage == "in"


# --- the interface ---------------------------------------------------------------------------------


def test_matching_interface_is_clean() -> None:
    v = vs("out vec3 a;\nlayout(location = 3) out vec2 uv;\nout B { vec3 x; vec2 y; } o;\nvoid main() {}\n")
    f = fs("in vec3 a;\nlayout(location = 3) in vec2 texcoord;\nin B { vec3 x; vec2 y; } i;\nvoid main() {}\n")
    assert check_interface(v, f) == []


def test_unread_output_and_unwritten_input_name_each_other() -> None:
    v = vs("out vec3 shade;\nvoid main() {}\n")
    f = fs("in vec3 shde;\nvoid main() {}\n")
    (missing, unread) = check_interface(v, f)
    assert found([missing])[0][:4] == ("a.frag", 2, 9, "error")
    assert "fragment input 'shde' (vec3) has no matching vertex output (did you mean the vertex output 'shade' at a.vert:2?)" in missing.message
    assert "other drivers refuse to link" in missing.message
    assert found([unread])[0][:4] == ("a.vert", 2, 10, "warning")
    assert "vertex output 'shade' (vec3) is never read" in unread.message and "'shde' at a.frag:2" in unread.message


def test_type_mismatch_names_both_places() -> None:
    (d,) = check_interface(vs("out vec3 shade;\n"), fs("\nin vec2 shade;\n"))
    assert (d.file, d.line, d.severity) == ("a.frag", 3, "error")
    assert d.message == ("fragment input 'shade' is vec2 but the vertex output 'shade' (a.vert:2) is vec3; "
                         "declare both with the same type")


def test_locations_match_across_names_and_only_there() -> None:
    v = vs("layout(location = 1) out vec3 p;\n")
    assert check_interface(v, fs("layout(location = 1) in vec3 q;\n")) == []
    (missing, unread) = check_interface(v, fs("layout(location = 2) in vec3 p;\n"))
    assert "fragment input 'p' (vec3) at location 2 has no matching vertex output" in missing.message
    assert unread.severity == "warning" and "'p'" in unread.message


def test_block_checks() -> None:
    v = vs("out VS_OUT {\n\tvec3 world_position;\n\tvec3 world_normal;\n} vs_out;\n")
    (unread,) = check_interface(v, fs(""))
    assert (unread.file, unread.line, unread.severity) == ("a.vert", 2, "warning")
    assert "vertex output block 'VS_OUT' is never read" in unread.message
    (missing,) = check_interface(vs(""), fs("in VS_OUT { vec3 n; } fs_in;\n"))
    assert missing.severity == "error" and "fragment input block 'VS_OUT' has no matching vertex output block" in missing.message
    wrong = fs("in VS_OUT {\n\tvec3 world_position;\n\tvec2 world_normal;\n} fs_in;\n")
    (member,) = check_interface(v, wrong)
    assert (member.file, member.line, member.severity) == ("a.frag", 4, "error")
    assert member.message.startswith("interface block 'VS_OUT': member 'world_normal' is vec2 here but vec3 in the "
                                     "vertex shader's block (a.vert:4)")
    swapped = fs("in VS_OUT {\n\tvec3 world_normal;\n\tvec3 world_position;\n} fs_in;\n")
    (order,) = check_interface(v, swapped)
    assert "members are in another order" in order.message and "vertex: world_position, world_normal" in order.message
    renamed = fs("in VS_OUT {\n\tvec3 world_position;\n\tvec3 normal;\n} fs_in;\n")
    extra, gone = check_interface(v, renamed)
    assert "member 'normal' (vec3) is not in the vertex shader's block at a.vert:2" in extra.message
    assert "did you mean the vertex member 'world_normal' at a.vert:4?" in extra.message
    assert "member 'world_normal' (vec3) of the vertex shader's block (a.vert:4) is missing" in gone.message


def test_a_plain_input_does_not_match_a_block_member() -> None:
    (missing, unread) = check_interface(vs("out B { vec3 a; } o;\n"), fs("in vec3 a;\n"))
    assert "as a member of block 'B' at a.vert:2; a plain variable does not match a block member" in missing.message
    assert "vertex output block 'B' is never read" in unread.message


def test_builtins_are_not_part_of_the_interface() -> None:
    v = vs("out gl_PerVertex { vec4 gl_Position; };\ninvariant gl_Position;\n")
    assert check_interface(v, fs("in vec4 gl_FragCoord;\n")) == []


def test_names_the_driver_already_reported_become_notes() -> None:
    (d,) = check_interface(vs("out vec3 shade;\n"), fs("in vec2 shade;\n"), reported={"shade"})
    assert d.severity == "info"


# --- uniforms --------------------------------------------------------------------------------------

STAGES = (
    vs("uniform mat4 model_to_world;\nuniform mat4 vertex_world_to_clip;\n"),
    fs("uniform vec3 light_pos;\nuniform float exposure = 1.0;\nuniform float strength;\n"
       "uniform sampler2D diffuse_tex;\nuniform sampler2D specular_texture;\nuniform int has_specular_texture;\n"
       "uniform int has_normal_texture;\nuniform samplerCube sky;\n"),
)
ACTIVE = {
    "model_to_world": "mat4", "vertex_world_to_clip": "mat4", "light_pos": "vec3", "exposure": "float",
    "strength": "float", "diffuse_tex": "sampler2D", "specular_texture": "sampler2D",
    "has_specular_texture": "int", "has_normal_texture": "int", "sky": "samplerCube",
}


def test_uniforms_nothing_sets_in_a_scene() -> None:
    setters = UniformSetters(program="lit", scene="demo", nodes=("ball",), uniforms=frozenset({"strength"}),
                             textures={"diffuse_texture": "2d", "sky": "2d"})
    got = {d.message.split(":")[0]: d for d in check_uniforms(STAGES, ACTIVE, setters)}
    assert list(got) == [
        "uniform 'model_to_world' is never set (did you mean 'vertex_model_to_world'?)",
        "uniform 'light_pos' is never set (did you mean 'light_position'?)",
        "sampler 'diffuse_tex' samples no texture (did you mean 'diffuse_texture'?)",
        "uniform 'has_normal_texture' is always 0 (did you mean 'has_normals_texture'?)",
        "sampler 'sky' is a samplerCube, but a 2D texture is bound to it (nodes of scene 'demo' drawing with it",
    ]
    light = got["uniform 'light_pos' is never set (did you mean 'light_position'?)"]
    assert (light.file, light.line, light.column, light.severity, light.stage) == ("a.frag", 2, 14, "warning", "fragment")
    assert "neither the renderer nor a node's uniforms set it" in light.message and "ball" in light.message
    # exposure has an initializer, strength a node value, specular_texture its has_ flag: not reported.


def test_uniforms_without_a_scene_use_framework_names_and_say_so() -> None:
    got = check_uniforms(STAGES, ACTIVE, UniformSetters(program="lit"))
    messages = [d.message for d in got]
    assert all("no scene given: compared with the framework's names only" in m for m in messages)
    assert any(m.startswith("uniform 'strength' is never set: the renderer does not set it") for m in messages)
    assert any(m.startswith("sampler 'sky' samples no texture") for m in messages)
    assert not any("specular_texture" in m for m in messages)


def test_framework_names_and_flags_are_set() -> None:
    stage = fs("uniform vec3 light_position;\nuniform vec3 ambient;\nuniform int has_cube_map;\nuniform samplerCube cube_map;\n")
    active = {"light_position": "vec3", "ambient": "vec3", "has_cube_map": "int", "cube_map": "samplerCube"}
    setters = UniformSetters(program="sky", scene="s", nodes=("sky",), textures={"cube_map": "cube"})
    assert check_uniforms([stage], active, setters) == []


# --- conditions ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("expression", "value"),
    [("1", True), ("0", False), ("A", True), ("B == 2", True), ("defined(A) && !defined(C)", True),
     ("defined C", False), ("(1 + 2) * 3 == 9", True), ("010 == 8 && 0x10 == 16", True), ("-1 < 0", True),
     ("B << 2 == 8", True), ("7 / 2 == 3 && -7 / 2 == -3 && -7 % 2 == -1", True), ("__VERSION__ >= 400", True),
     ("defined(GL_core_profile)", True), ("X", None), ("GL_ARB_gpu_shader5", None),
     ("defined GL_ARB_gpu_shader5 || 1", True), ("0 && X", False), ("F(1)", None), ("1 / 0", None), ("", None),
     ("(1", None)],
)
def test_evaluate(expression: str, value: bool | None) -> None:
    stack = ConditionStack(410, "", [("A", "1"), ("B", "A + 1")])
    stack.directive("define", "F(x) x")
    assert evaluate(expression, stack.macros) is value


def test_condition_stack_elif_else_and_unknown_branches() -> None:
    stack = ConditionStack(410, "")
    states = []
    for name, rest in [("if", "0"), ("elif", "UNKNOWN"), ("else", ""), ("endif", ""), ("if", "1"), ("elif", "1"),
                       ("else", ""), ("endif", "")]:
        stack.directive(name, rest)
        states.append(stack.active)
    assert states == [False, None, None, True, True, False, False, True]

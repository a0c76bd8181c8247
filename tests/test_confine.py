"""Confined loading (``root``): a scene and its shaders read nothing outside one folder, as
``shaderlab grade`` reads a student's submission; shaderlab's own library and ``builtin:`` assets
stay readable. No GL here."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from shaderlab.errors import SceneError
from shaderlab.scene import load_scene
from shaderlab.shaders import IncludeError, load_source

_VERT = "#version 410\nlayout (location = 0) in vec3 vertex;\nvoid main() { gl_Position = vec4(vertex, 1.0); }\n"


def _submission(tmp_path: Path, scene_extra: str = "", frag: str = "") -> Path:
    sub = tmp_path / "class" / "alice"
    (sub / "shaders").mkdir(parents=True)
    (sub / "shaders" / "lit.vert").write_text(_VERT)
    (sub / "shaders" / "lit.frag").write_text(frag or "#version 410\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n")
    (sub / "scene.toml").write_text(
        '[programs.lit]\nvertex = "shaders/lit.vert"\nfragment = "shaders/lit.frag"\n'
        + scene_extra +
        '\n[[nodes]]\nname = "ball"\nshape = { type = "sphere", radius = 1.0 }\nprogram = "lit"\n')
    return sub


def test_a_submission_inside_its_folder_loads(tmp_path: Path):
    sub = _submission(tmp_path, '[textures.sky]\ncube = "builtin:cubemaps/sky"\n')
    scene = load_scene(sub / "scene.toml", root=sub)
    assert scene.programs["lit"].root == sub.resolve()
    assert scene.programs["lit"].fragment == (sub / "shaders" / "lit.frag").resolve()


@pytest.mark.parametrize("value", ["../secret.png", "{outside}/secret.png", "link.png"])
def test_a_texture_path_that_leaves_the_folder_is_an_error(tmp_path: Path, value: str):
    secret = tmp_path / "class" / "secret.png"
    secret.parent.mkdir(parents=True, exist_ok=True)
    secret.write_bytes(b"not read")
    sub = _submission(tmp_path)
    os.symlink(secret, sub / "link.png")  # a link inside that points outside is outside too
    text = (sub / "scene.toml").read_text() + f'\n[textures.t]\nfile = "{value.format(outside=secret.parent)}"\n'
    (sub / "scene.toml").write_text(text)
    with pytest.raises(SceneError) as info:
        load_scene(sub / "scene.toml", root=sub)
    message = str(info.value)
    assert f"{sub / 'scene.toml'}:" in message and "texture 't' file" in message
    assert f"outside the folder {sub.resolve()}" in message and str(secret.resolve()) in message
    load_scene(sub / "scene.toml")  # unconfined, the same scene loads


def test_confined_paths_do_not_fall_back_to_shader_dirs(tmp_path: Path):
    other = tmp_path / "teacher"
    other.mkdir()
    (other / "extra.frag").write_text("#version 410\nout vec4 c;\nvoid main() { c = vec4(0.0); }\n")
    sub = _submission(tmp_path, '[programs.extra]\nvertex = "shaders/lit.vert"\nfragment = "extra.frag"\n')
    assert load_scene(sub / "scene.toml", [other]).programs["extra"].fragment == (other / "extra.frag").resolve()
    with pytest.raises(SceneError, match=r"program 'extra' fragment: file 'extra.frag' not found; looked in: "):
        load_scene(sub / "scene.toml", [other], root=sub)


def test_an_include_that_leaves_the_folder_is_an_error_at_its_line(tmp_path: Path):
    (tmp_path / "class").mkdir()
    (tmp_path / "class" / "bob.glsl").write_text("vec3 answer() { return vec3(1.0); }\n")
    frag = '#version 410\nout vec4 c;\n#include "../../bob.glsl"\nvoid main() { c = vec4(answer(), 1.0); }\n'
    sub = _submission(tmp_path, frag=frag)
    path = sub / "shaders" / "lit.frag"
    assert "answer()" in load_source(path).text  # unconfined, it is followed
    with pytest.raises(IncludeError) as info:
        load_source(path, root=sub)
    message = str(info.value)
    assert message.startswith(f"{path}:3:11: error: #include \"../../bob.glsl\" reads {tmp_path / 'class' / 'bob.glsl'}")
    assert f"outside the folder {sub}" in message
    absolute = path.read_text().replace("../../bob.glsl", str(tmp_path / "class" / "bob.glsl"))
    path.write_text(absolute)
    with pytest.raises(IncludeError, match="outside the folder"):
        load_source(path, root=sub)


def test_the_library_and_local_includes_stay_readable_when_confined(tmp_path: Path):
    frag = ('#version 410\n#include "shaderlab/lighting.glsl"\n#include "mine.glsl"\nout vec4 c;\n'
            "void main() { c = vec4(vec3(lambert(vec3(0, 0, 1), vec3(0, 0, 1))) * mine(), 1.0); }\n")
    sub = _submission(tmp_path, frag=frag)
    (sub / "shaders" / "mine.glsl").write_text("float mine() { return 1.0; }\n")
    text = load_source(sub / "shaders" / "lit.frag", root=sub).text
    assert "float lambert" in text and "float mine" in text


def _model_scene(sub: Path, model: str) -> None:
    text = (sub / "scene.toml").read_text() + f'\n[[nodes]]\nname = "m"\nshape = {{ type = "model", file = "{model}" }}\n'
    (sub / "scene.toml").write_text(text)


_OBJ = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n"


def test_a_model_naming_a_file_outside_is_refused_before_it_is_read(tmp_path: Path):
    sub = _submission(tmp_path)
    (tmp_path / "class" / "other.mtl").write_text("newmtl m\nKd 1 0 0\n")
    (sub / "tri.obj").write_text("mtllib ../other.mtl\nusemtl m\n" + _OBJ)
    _model_scene(sub, "tri.obj")
    with pytest.raises(SceneError) as info:
        load_scene(sub / "scene.toml", root=sub)
    assert f"the model 'tri.obj' names {(tmp_path / 'class' / 'other.mtl').resolve()}, outside the folder" in str(info.value)
    load_scene(sub / "scene.toml")  # unconfined, it loads


def test_a_gltf_naming_a_buffer_outside_is_refused(tmp_path: Path):
    import json

    sub = _submission(tmp_path)
    doc = {"asset": {"version": "2.0"}, "buffers": [{"uri": "../secret%20data.bin", "byteLength": 4}],
           "images": [{"uri": "data:image/png;base64,AAAA"}]}
    (sub / "m.gltf").write_text(json.dumps(doc))
    _model_scene(sub, "m.gltf")
    with pytest.raises(SceneError, match=r"names .*/class/secret data\.bin, outside the folder"):
        load_scene(sub / "scene.toml", root=sub)


def test_a_model_with_its_files_inside_loads_confined(tmp_path: Path):
    sub = _submission(tmp_path)
    (sub / "tri.mtl").write_text("newmtl m\nKd 1 0 0\n")
    (sub / "tri.obj").write_text("mtllib tri.mtl\nusemtl m\n" + _OBJ)
    _model_scene(sub, "tri.obj")
    scene = load_scene(sub / "scene.toml", root=sub)
    assert scene.find_node("m") is not None

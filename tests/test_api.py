"""The Python API for scripts and notebooks: a Session kept for many renders, context managers,
and a clear error where no OpenGL context is current."""

from __future__ import annotations

import io
import threading

import numpy as np
import pytest
from PIL import Image

from shaderlab.errors import ContextError, ShaderlabError
from shaderlab.render import Offscreen, Renderer, RenderResult, Session, render_image
from shaderlab.scene import builtin_programs, load_scene

pytestmark = pytest.mark.gpu


@pytest.fixture(scope="module")
def session():
    with Session() as s:
        yield s


def test_a_session_renders_what_render_image_renders_and_keeps_its_renderer(session, ctx):
    scene = load_scene("default")
    first = session.render(scene, size=(64, 36))
    assert isinstance(first, RenderResult) and first.size == (64, 36)
    with pytest.raises(ContextError, match="no current OpenGL context"):  # the session's call left none current
        render_image(scene, size=(64, 36), ctx=ctx)
    with ctx:
        assert (first.pixels == render_image(scene, size=(64, 36), ctx=ctx)).all()
    kept = session.renderer(scene)
    again = session.render(scene, size=(64, 36))
    assert session.renderer(scene) is kept and (again.pixels == first.pixels).all()


def test_an_edited_scene_renders_edited(session):
    scene = load_scene("sphere")
    before = session.render(scene, size=(32, 32))
    scene.render.background = (1.0, 0.0, 0.0)
    after = session.render(scene, size=(32, 32))
    assert tuple(before.pixels[0, 0]) != (255, 0, 0) and tuple(after.pixels[0, 0]) == (255, 0, 0)


def test_the_result_shows_itself_as_a_png_and_saves(session, tmp_path):
    result = session.render("sphere", size=(24, 16))
    shown = np.asarray(Image.open(io.BytesIO(result._repr_png_())).convert("RGB"))
    assert (shown == result.pixels).all()
    path = result.save(tmp_path / "with space" / "s.png")
    assert (np.asarray(Image.open(path).convert("RGB")) == result.pixels).all()
    assert np.asarray(result).shape == (16, 24, 3)


def test_a_session_works_from_another_thread(session):
    got: list[RenderResult] = []
    worker = threading.Thread(target=lambda: got.append(session.render("sphere", size=(16, 16))))
    worker.start()
    worker.join(timeout=120)
    assert got and (got[0].pixels == session.render("sphere", size=(16, 16)).pixels).all()


def test_a_released_session_says_so():
    s = Session()
    s.release()
    with pytest.raises(ShaderlabError, match="this Session was released"):
        s.render("sphere")
    s.release()  # twice is fine


def test_no_current_context_is_a_clear_error(ctx):
    from shaderlab.gl import Program

    spec = builtin_programs()["phong"]
    errors: list[BaseException] = []

    def compile_elsewhere() -> None:
        try:
            Program(ctx, spec.vertex, spec.fragment)
        except BaseException as exc:  # noqa: BLE001 - handed to the test thread
            errors.append(exc)

    worker = threading.Thread(target=compile_elsewhere)
    worker.start()
    worker.join(timeout=120)
    assert len(errors) == 1 and isinstance(errors[0], ContextError)
    assert "no current OpenGL context in this thread" in str(errors[0]) and "with ctx:" in str(errors[0])


def test_gpu_objects_are_context_managers(ctx):
    from shaderlab import geometry
    from shaderlab.gl import Program, upload

    spec = builtin_programs()["phong"]
    with Program(ctx, spec.vertex, spec.fragment) as program:
        assert program.ok
    assert program._gl is None  # released
    with upload(ctx, geometry.sphere(1.0, 8, 8)) as mesh:
        assert mesh.vertex_count > 0
        mesh.buffer(0)  # vertex buffers are uploaded as programs need them
    assert mesh.buffers and all(type(b.mglo).__name__ == "InvalidObject" for b in mesh.buffers)
    with Offscreen(ctx, (8, 8)) as target:
        assert target.read().shape == (8, 8, 3)
    assert type(target.framebuffer.mglo).__name__ == "InvalidObject"
    with Renderer(ctx, load_scene("sphere")) as renderer:
        assert renderer.programs
    assert not renderer.programs or all(p._gl is None for p in renderer.programs.values())


# -- scenes built in code ----------------------------------------------------------------------------


def test_a_scene_built_in_code_renders_and_an_in_memory_mesh_draws_the_same(session):
    from shaderlab import geometry
    from shaderlab.scene import Node, Scene, ShapeSpec

    def scene_of(shape: ShapeSpec) -> Scene:
        scene = Scene(name="code", nodes=[Node("ball", shape)])
        scene.render.size = (48, 48)
        return scene

    built = session.render(scene_of(ShapeSpec.sphere(radius=1.5, longitude_splits=32, latitude_splits=16)))
    mesh = geometry.sphere(radius=1.5, longitude_splits=32, latitude_splits=16)
    drawn = session.render(scene_of(ShapeSpec.mesh(mesh)))
    assert (built.pixels == drawn.pixels).all()
    covered = (built.pixels != built.pixels[0, 0]).any(axis=-1)  # not the background
    assert 0.1 < covered.mean() < 0.9 and covered[24, 24], "the sphere covers the middle of the frame"


def test_a_scene_built_in_code_saves_to_a_new_file_that_loads_and_renders_the_same(session, tmp_path):
    import json

    from shaderlab import save_scene
    from shaderlab.scene import Material, Node, ProgramSpec, Scene, ShapeSpec, builtin_programs
    from shaderlab.scene._schema import schema_path

    phong = builtin_programs()["phong"]
    (tmp_path / "shaders").mkdir()
    for src in (phong.vertex, phong.fragment):
        (tmp_path / "shaders" / src.name).write_text(src.read_text())
    scene = Scene(name="code", nodes=[
        Node("ball", ShapeSpec.sphere(radius=1.2), program="mine", translate=(-1.0, 0.0, 0.0),
             material=Material(diffuse=(0.2, 0.7, 0.3)), uniforms={"tint": (1.0, 0.5, 0.25)}),
        Node("ring", ShapeSpec.torus(major_radius=0.8, minor_radius=0.2), rotate=(90.0, 0.0, 0.0),
             children=[Node("moon", ShapeSpec.sphere(radius=0.2), translate=(0.0, 1.0, 0.0))]),
    ], programs={"mine": ProgramSpec("mine", tmp_path / "shaders" / phong.vertex.name,
                                     tmp_path / "shaders" / phong.fragment.name)})
    scene.render.size = (64, 48)
    path = save_scene(scene, tmp_path / "saved" / "code.toml")
    text = path.read_text()
    assert 'vertex = "../shaders/phong.vert"' in text  # relative to the new file
    back = load_scene(path)
    assert [n.name for n in back.all_nodes()] == ["ball", "ring", "moon"]
    assert (session.render(back).pixels == session.render(scene).pixels).all()
    jsonschema = pytest.importorskip("jsonschema")
    import tomllib

    jsonschema.validate(tomllib.loads(text), json.loads(schema_path().read_text()))


def test_an_in_memory_mesh_cannot_be_saved_and_nothing_is_written(tmp_path):
    from shaderlab import geometry, save_scene
    from shaderlab.errors import SceneError
    from shaderlab.scene import Node, Scene, ShapeSpec

    scene = Scene(name="m", nodes=[Node("blob", ShapeSpec.mesh(geometry.sphere(1.0, 8, 8)))])
    with pytest.raises(SceneError, match="node 'blob' draws an in-memory mesh"):
        save_scene(scene, tmp_path / "m.toml")
    assert not (tmp_path / "m.toml").exists()


def test_a_scene_built_in_code_gets_the_scene_files_reference_checks(session):
    from shaderlab.errors import SceneError
    from shaderlab.scene import Node, Scene, ShapeSpec

    scene = Scene(name="typo", nodes=[Node("ball", ShapeSpec.sphere(radius=1.0), program="phnog")])
    with pytest.raises(SceneError, match=r"typo: node 'ball': program 'phnog' is not defined \(did you mean 'phong'\?\)"):
        session.render(scene)


@pytest.mark.parametrize(("change", "message"), [
    ({"cull": "sideways"}, "node 'ball' cull: must be one of none, back, front, got 'sideways'"),
    ({"translate": (1.0, 2.0)}, "node 'ball' translate: must be a list of 3 numbers"),
    ({"instances": 0}, "node 'ball' instances"),
])
def test_node_values_set_in_code_get_the_scene_files_checks(session, change, message):
    from dataclasses import replace

    from shaderlab.errors import SceneError
    from shaderlab.scene import Node, Scene, ShapeSpec

    node = replace(Node("ball", ShapeSpec.sphere(radius=1.0)), **change)
    with pytest.raises(SceneError, match=message.replace("(", r"\(").replace(")", r"\)")):
        session.render(Scene(name="typo", nodes=[node]))

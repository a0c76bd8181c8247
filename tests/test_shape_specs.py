"""ShapeSpec's constructors for scenes built in code: typed parameters that are the builders' own,
checked by the shape table the scene-file parser uses, with each caller's own prefix
(``ShapeSpec.sphere(): `` here, ``file:line: node 'x' shape`` in a file); and ShapeSpec.mesh() of a
trimesh.Trimesh or trimesh.Scene, flattened as load_model flattens a file's parts."""

from __future__ import annotations

import inspect
import textwrap
from pathlib import Path

import numpy as np
import pytest

from shaderlab import geometry
from shaderlab.assets import load_model
from shaderlab.errors import SceneError
from shaderlab.geometry import MeshData
from shaderlab.scene import SHAPES, Node, Scene, ShapeSpec, load_scene
from shaderlab.scene import _shapes as shapes_module

trimesh = pytest.importorskip("trimesh")


# -- typed constructors -------------------------------------------------------------------------------


def test_each_constructor_takes_its_builders_parameters_and_defaults():
    kinds = sorted(SHAPES)
    assert kinds == ["circle_ring", "fullscreen_triangle", "quad", "sphere", "torus"]
    for kind in kinds:
        made = inspect.signature(getattr(ShapeSpec, kind)).parameters
        built = inspect.signature(SHAPES[kind]).parameters
        assert [(p.name, p.default, p.annotation, p.kind) for p in made.values()] == \
               [(p.name, p.default, p.annotation, p.kind) for p in built.values()], kind


@pytest.mark.parametrize(("make", "message"), [
    (lambda: ShapeSpec.sphere(radius="big"), "ShapeSpec.sphere(): radius: must be a number, got 'big'"),
    (lambda: ShapeSpec.sphere(radius=float("nan")), "ShapeSpec.sphere(): radius: must be a number, got nan"),
    (lambda: ShapeSpec.sphere(radius=1e39),
     "ShapeSpec.sphere(): radius: must be between -3.4e38 and 3.4e38 (a 32-bit float), got 1e+39"),
    (lambda: ShapeSpec.sphere(radius=-1.0), "ShapeSpec.sphere(): sphere: radius must be > 0, got -1.0"),
    (lambda: ShapeSpec.sphere(longitude_splits=2.5),
     "ShapeSpec.sphere(): longitude_splits: must be a whole number, got 2.5"),
    (lambda: ShapeSpec.torus(major_radius=1.0, minor_radius=2.0),
     "ShapeSpec.torus(): torus: minor_radius must be < major_radius (1.0), got 2.0"),
    (lambda: ShapeSpec.quad(width_splits=True), "ShapeSpec.quad(): width_splits: must be a whole number, got true"),
])
def test_a_bad_value_in_code_names_the_constructor_and_the_parameter(make, message):
    with pytest.raises(SceneError) as info:
        make()
    assert str(info.value) == message


def test_the_same_mistakes_in_a_file_name_the_file_line_and_node(tmp_path: Path):
    for value, problem in (('"big"', "shape radius: must be a number, got 'big'"),
                           ("-1.0", "shape: sphere: radius must be > 0, got -1.0")):
        path = tmp_path / "s.toml"
        path.write_text(textwrap.dedent(f"""
            [[nodes]]
            name = "ball"
            shape = {{ type = "sphere", radius = {value} }}
        """).lstrip())
        with pytest.raises(SceneError) as info:
            load_scene(path)
        assert str(info.value) == f"{path}:3: node 'ball' {problem}"


def test_the_shape_table_raises_a_problem_with_no_place_in_it():
    with pytest.raises(shapes_module.ShapeProblem) as info:
        shapes_module.shape_params("sphere", {"radius": "big"})
    assert (info.value.key, info.value.problem) == ("radius", "must be a number, got 'big'")
    with pytest.raises(shapes_module.ShapeProblem) as info:
        shapes_module.check_builds("sphere", (("latitude_splits", 0),))
    assert info.value.key is None and info.value.problem == "sphere: latitude_splits must be an integer >= 1, got 0"


def test_the_code_api_asks_no_scene_file_parser(monkeypatch):
    from shaderlab.scene import _nodes

    def no_parser(*args, **kwargs):
        raise AssertionError("ShapeSpec's constructors went through the scene-file parser")

    monkeypatch.setattr(_nodes._NodeParser, "shape", no_parser)
    monkeypatch.setattr(_nodes._NodeParser, "__init__", no_parser)
    assert ShapeSpec.torus(major_radius=2.0) == ShapeSpec("torus", (("major_radius", 2.0),))
    with pytest.raises(SceneError, match=r"^ShapeSpec\.quad\(\): width: must be a number"):
        ShapeSpec.quad(width="wide")  # type: ignore[arg-type]


def test_a_misspelt_parameter_is_pythons_type_error():
    with pytest.raises(TypeError, match="unexpected keyword argument 'radus'"):
        ShapeSpec.sphere(radus=1.0)  # type: ignore[call-arg]


def test_defaults_are_left_out_so_code_and_file_shapes_are_equal(tmp_path: Path):
    assert ShapeSpec.sphere() == ShapeSpec("sphere") and ShapeSpec.fullscreen_triangle() == ShapeSpec("fullscreen_triangle")
    spec = ShapeSpec.sphere(radius=1.5, longitude_splits=31)
    path = tmp_path / "s.toml"
    path.write_text('[[nodes]]\nname = "ball"\nshape = { type = "sphere", radius = 1.5 }\n')
    assert spec == load_scene(path).nodes[0].shape == ShapeSpec("sphere", (("radius", 1.5),))
    # A script's numpy numbers are numbers: stored as the Python int and float they equal.
    spec = ShapeSpec.sphere(radius=np.float32(0.5), latitude_splits=np.int64(8))  # type: ignore[arg-type]
    assert spec.params == (("radius", 0.5), ("latitude_splits", 8))
    assert [type(v) for _, v in spec.params] == [float, int]


def test_a_model_in_code_is_read_where_it_is_named(tmp_path: Path, monkeypatch):
    obj = tmp_path / "tri.obj"
    obj.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    monkeypatch.chdir(tmp_path)
    assert ShapeSpec.model("tri.obj") == ShapeSpec.model(obj) == ShapeSpec("model", (("file", str(obj.resolve())),))
    with pytest.raises(SceneError) as info:
        ShapeSpec.model("nope.obj")
    assert str(info.value) == (f"ShapeSpec.model(): model file not found: {tmp_path / 'nope.obj'} "
                               "(check the file name and its folder)")
    with pytest.raises(SceneError, match=r"^ShapeSpec\.model\(\): file: must be a path string, got 3$"):
        ShapeSpec.model(3)  # type: ignore[arg-type]


def test_a_mesh_shape_needs_mesh_data():
    with pytest.raises(SceneError) as info:
        ShapeSpec.mesh([1, 2, 3])  # type: ignore[arg-type]
    assert str(info.value).startswith("ShapeSpec.mesh(): needs a shaderlab.geometry.MeshData, a trimesh.Trimesh or a "
                                      "trimesh.Scene, got list; ")


# -- trimesh objects ----------------------------------------------------------------------------------


def as_trimesh(mesh: MeshData, *, uv: bool = True):
    visual = trimesh.visual.TextureVisuals(uv=mesh.texcoords[:, :2]) if uv else None
    return trimesh.Trimesh(mesh.positions, mesh.indices, vertex_normals=mesh.normals, visual=visual, process=False)


def drawn(shape: ShapeSpec) -> MeshData:
    data = dict(shape.params)["data"].mesh
    assert shape.type == "mesh" and isinstance(data, MeshData)
    return data


def two_part_scene():
    """A turned, moved torus with texcoords and a mirrored, stretched sphere without."""
    scene = trimesh.Scene()
    turn = trimesh.transformations.rotation_matrix(0.7, [0.0, 1.0, 1.0])
    turn[:3, 3] = (0.5, -0.25, 0.0)
    scene.add_geometry(as_trimesh(geometry.torus(1.0, 0.3, 12, 8)), node_name="ring", transform=turn)
    scene.add_geometry(as_trimesh(geometry.sphere(0.5, 8, 6), uv=False), node_name="ball",
                       transform=np.diag([-1.0, 2.0, 1.0, 1.0]))
    return scene


def test_a_trimesh_is_drawn_with_its_own_arrays():
    source = geometry.sphere(1.0, 10, 6)
    mesh = drawn(ShapeSpec.mesh(as_trimesh(source)))
    assert np.array_equal(mesh.positions, source.positions) and np.array_equal(mesh.indices, source.indices)
    assert np.array_equal(mesh.texcoords, source.texcoords)
    np.testing.assert_allclose(mesh.normals, source.normals, atol=1e-7)  # made unit again: the last bit may move
    assert not mesh.tangents_ready  # generated when something reads them, as a loaded model's


def test_a_trimesh_scene_is_flattened_with_its_node_transforms():
    scene = two_part_scene()
    mesh = drawn(ShapeSpec.mesh(scene))
    expected_p, expected_n, expected_f, offset = [], [], [], 0
    for node in scene.graph.nodes_geometry:  # the graph's order, as load_model takes it
        matrix, name = scene.graph[node]
        part = scene.geometry[name]
        m3 = matrix[:3, :3]
        expected_p.append(part.vertices @ m3.T + matrix[:3, 3])
        n = part.vertex_normals @ np.linalg.inv(m3)
        expected_n.append(n / np.linalg.norm(n, axis=1)[:, None])
        faces = part.faces[:, ::-1] if np.linalg.det(m3) < 0 else part.faces  # a mirror keeps fronts outside
        expected_f.append(faces + offset)
        offset += len(part.vertices)
    np.testing.assert_allclose(mesh.positions, np.concatenate(expected_p), atol=1e-6)
    np.testing.assert_allclose(mesh.normals, np.concatenate(expected_n), atol=1e-6)
    assert np.array_equal(mesh.indices, np.concatenate(expected_f))


def test_a_trimesh_scene_gives_the_arrays_load_model_gives_for_it(tmp_path: Path):
    path = tmp_path / "pair.glb"
    two_part_scene().export(path)
    read = trimesh.load(str(path), force="scene", process=False)
    mesh, model = drawn(ShapeSpec.mesh(read)), load_model(path).mesh
    for name in ("positions", "normals", "texcoords", "indices"):
        assert np.array_equal(getattr(mesh, name), getattr(model, name)), name


def test_trimesh_objects_without_triangles_say_so():
    with pytest.raises(SceneError) as info:
        ShapeSpec.mesh(trimesh.Trimesh(np.eye(3), np.zeros((0, 3), dtype=int), process=False))
    assert str(info.value) == "ShapeSpec.mesh(): trimesh.Trimesh has 3 vertices but no faces; a mesh needs triangles"
    points = trimesh.Scene(trimesh.PointCloud(np.eye(3)))
    with pytest.raises(SceneError) as info:
        ShapeSpec.mesh(points)
    assert str(info.value) == ("ShapeSpec.mesh(): trimesh.Scene has no triangle mesh (3 vertices, only PointCloud); "
                               "a mesh needs triangles")


@pytest.mark.gpu
def test_a_trimesh_scene_renders_as_its_meshdata_and_as_the_model_file_of_it(ctx, tmp_path: Path):
    from shaderlab.render import render_image

    def picture(shape: ShapeSpec) -> np.ndarray:
        scene = Scene(name="code", nodes=[Node("thing", shape)])
        scene.camera.position = (0.0, 1.0, 3.5)
        scene.render.size = (64, 48)
        return render_image(scene, ctx=ctx)

    source = geometry.sphere(1.0, 24, 12)
    plain = picture(ShapeSpec.mesh(source))
    assert np.array_equal(picture(ShapeSpec.mesh(as_trimesh(source))), plain)
    covered = (plain != plain[0, 0]).any(axis=-1)
    assert 0.1 < covered.mean() < 0.9, "the sphere is in the picture"
    scene = trimesh.Scene()
    scene.add_geometry(as_trimesh(geometry.torus(1.0, 0.3, 24, 12)), node_name="ring",
                       transform=trimesh.transformations.rotation_matrix(1.1, [1.0, 0.0, 0.0]))
    path = tmp_path / "ring.glb"
    scene.export(path)
    turned = picture(ShapeSpec.mesh(scene))
    assert np.array_equal(turned, picture(ShapeSpec.mesh(load_model(path).mesh)))
    assert not np.array_equal(turned, picture(ShapeSpec.mesh(geometry.torus(1.0, 0.3, 24, 12)))), "the turn shows"

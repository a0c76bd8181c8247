"""A glTF file's own TANGENT attributes, which trimesh drops, read from its accessors: used as the
file gives them (no generation runs), carried through node transforms, mixed with generated ones
for primitives without, ignored where glTF says so, and refused with the file and the accessor
named when they are broken. GLB files are written by hand here (tests/helpers/gltf.py)."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

from shaderlab import geometry
from shaderlab.assets import _models as models_module
from shaderlab.assets import load_model
from shaderlab.errors import AssetError, SceneError
from shaderlab.geometry import _mesh as mesh_module
from shaderlab.scene import load_scene

from helpers.gltf import Glb, Primitive

pytest.importorskip("trimesh")

QUAD = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], dtype=np.float32)
UP = np.tile(np.float32([0.0, 0.0, 1.0]), (4, 1))
# glTF's v runs down the image: (0, 0) is its top-left corner.
UV = np.array([[0, 1], [1, 1], [1, 0], [0, 0]], dtype=np.float32)
FACES = np.array([[0, 1, 2], [0, 2, 3]])


def tangents_unlike_generated() -> np.ndarray:
    """Per vertex a different direction in the quad's plane and both handednesses, not unit length:
    generated tangents are +x with binormal +y at every vertex of this quad."""
    angles = np.radians([30.0, 75.0, 120.0, -40.0])
    return np.c_[2.0 * np.cos(angles), 2.0 * np.sin(angles), np.zeros(4), [1.0, -1.0, 1.0, -1.0]].astype(np.float32)


def quad(tangents: np.ndarray | None, *, normals: bool = True) -> Primitive:
    attributes = {"POSITION": QUAD, "TEXCOORD_0": UV}
    if normals:
        attributes["NORMAL"] = UP
    if tangents is not None:
        attributes["TANGENT"] = tangents
    return Primitive(attributes, FACES)


def unit(a: np.ndarray) -> np.ndarray:
    return a / np.linalg.norm(a, axis=1)[:, None]


@pytest.fixture
def no_generation(monkeypatch):
    def refuse(*args):
        raise AssertionError("tangents were generated")

    monkeypatch.setattr(mesh_module, "generate_tangents", refuse)
    monkeypatch.setattr(models_module, "generate_tangents", refuse)


@pytest.mark.parametrize("ext", [".glb", ".gltf"])  # the buffer in the file, or in a .bin beside it
def test_the_files_tangents_are_used_and_none_are_generated(tmp_path: Path, no_generation, ext: str):
    given = tangents_unlike_generated()
    path = Glb(meshes=[[quad(given)]], nodes=[(0, None)]).write(tmp_path / f"quad{ext}")
    mesh = load_model(path).mesh
    assert mesh.tangents_ready  # before anything read them: they came with the mesh
    assert np.array_equal(mesh.positions, QUAD)  # trimesh kept the primitive's vertices, in order and count
    t = unit(given[:, :3].astype(np.float64))
    np.testing.assert_allclose(mesh.tangents, t, atol=1e-7)
    np.testing.assert_allclose(mesh.binormals, given[:, 3:] * np.cross(UP, t), atol=1e-7)  # w * cross(n, t)
    assert mesh.tangents.dtype == np.float32 and not mesh.tangents.flags.writeable


def test_the_files_tangents_are_not_what_generation_makes(tmp_path: Path):
    path = Glb(meshes=[[quad(tangents_unlike_generated())]], nodes=[(0, None)]).write(tmp_path / "quad.glb")
    mesh = load_model(path).mesh
    made_t, made_b = geometry.generate_tangents(mesh.positions, mesh.normals, mesh.texcoords, mesh.indices)
    np.testing.assert_allclose(made_t, np.tile([1.0, 0.0, 0.0], (4, 1)), atol=1e-6)
    assert np.abs(mesh.tangents - made_t).max() > 0.3 and np.abs(mesh.binormals - made_b).max() > 0.3


def test_tangents_follow_the_node_transform(tmp_path: Path, no_generation):
    given = tangents_unlike_generated()
    matrix = np.diag([-2.0, 1.0, 3.0, 1.0])  # a mirror and a stretch
    matrix[:3, :3] = matrix[:3, :3] @ np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # after a turn
    matrix[:3, 3] = (1.0, 2.0, 3.0)
    path = Glb(meshes=[[quad(given)]], nodes=[(0, matrix)]).write(tmp_path / "moved.glb")
    mesh = load_model(path).mesh
    m3 = matrix[:3, :3]
    t = unit(given[:, :3].astype(np.float64))
    b = given[:, 3:] * np.cross(UP, t)
    np.testing.assert_allclose(mesh.positions, QUAD @ m3.T + matrix[:3, 3], atol=1e-6)
    np.testing.assert_allclose(mesh.tangents, unit(t @ m3.T), atol=1e-6)  # along the surface: through the matrix
    np.testing.assert_allclose(mesh.binormals, unit(b @ m3.T), atol=1e-6)
    assert np.abs(np.einsum("ij,ij->i", mesh.tangents, mesh.normals)).max() < 1e-6


def test_a_primitive_without_tangents_beside_one_with_gets_generated_ones(tmp_path: Path):
    given = tangents_unlike_generated()
    beside = quad(None)
    beside.attributes["POSITION"] = QUAD + np.float32([3.0, 0.0, 0.0])
    path = Glb(meshes=[[quad(given), beside]], nodes=[(0, None)]).write(tmp_path / "two.glb")
    mesh = load_model(path).mesh
    assert mesh.vertex_count == 8 and mesh.tangents_ready
    made_t, made_b = geometry.generate_tangents(mesh.positions, mesh.normals, mesh.texcoords, mesh.indices)
    with_file = mesh.positions[:, 0] < 2.0
    assert with_file.sum() == 4
    order = [int(np.flatnonzero((QUAD == p).all(axis=1))[0]) for p in mesh.positions[with_file]]
    t = unit(given[:, :3].astype(np.float64))[order]
    np.testing.assert_allclose(mesh.tangents[with_file], t, atol=1e-7)
    np.testing.assert_allclose(mesh.binormals[with_file], given[order, 3:] * np.cross(UP[:4], t), atol=1e-7)
    assert np.array_equal(mesh.tangents[~with_file], made_t[~with_file])
    assert np.array_equal(mesh.binormals[~with_file], made_b[~with_file])


def test_primitives_that_share_their_positions_are_told_apart_by_their_faces(tmp_path: Path):
    given = tangents_unlike_generated()
    halves = [quad(None), quad(given)]  # the first half has no tangents, the second has
    halves[0].indices, halves[1].indices = FACES[:1], FACES[1:]
    path = Glb(meshes=[[halves[0]], [halves[1]]], nodes=[(1, None), (0, None)]).write(tmp_path / "halves.glb")
    mesh = load_model(path).mesh
    assert mesh.vertex_count == 8 and mesh.triangle_count == 2
    made_t, _ = geometry.generate_tangents(mesh.positions, mesh.normals, mesh.texcoords, mesh.indices)
    seen = []
    for corners in mesh.indices:  # each triangle's corners carry its own primitive's tangents
        order = [int(np.flatnonzero((QUAD == mesh.positions[c]).all(axis=1))[0]) for c in corners]
        seen.append(sorted(order))
        want = unit(given[:, :3].astype(np.float64))[order] if sorted(order) == [0, 2, 3] else made_t[corners]
        np.testing.assert_allclose(mesh.tangents[corners], want, atol=1e-7)
    assert sorted(seen) == [[0, 1, 2], [0, 2, 3]]


def test_tangents_without_normals_are_ignored_as_gltf_says(tmp_path: Path):
    path = Glb(meshes=[[quad(tangents_unlike_generated(), normals=False)]], nodes=[(0, None)]).write(tmp_path / "q.glb")
    mesh = load_model(path).mesh
    assert not mesh.tangents_ready
    np.testing.assert_allclose(mesh.tangents, np.tile([1.0, 0.0, 0.0], (4, 1)), atol=1e-6)


def broken(kind: str) -> tuple[np.ndarray, dict]:
    good = tangents_unlike_generated()
    if kind == "count":
        return good[:3], {}
    if kind == "nan":
        good[2, 1] = np.nan
        return good, {}
    if kind == "zero w":
        good[1, 3] = 0.0
        return good, {}
    if kind == "type":
        return good, {"type": "VEC3"}
    return good, {"componentType": 5125}  # unsigned int


@pytest.mark.parametrize(("kind", "problem"), [
    ("count", "has 3 elements, but its POSITION accessor 0 has 4: one tangent per vertex is needed"),
    ("nan", "holds NaN or infinite values (element 2: [-1, nan, 0, 1])"),
    ("zero w", "element 1 is [0.517638, 1.93185, 0, 0]: a tangent needs a non-zero xyz and w = 1 or -1 (its "
               "handedness)"),
    ("type", "is 'VEC3' of componentType 5126, but glTF needs VEC4 of componentType 5126 (float) or 5122 "
             "(normalized short) or 5120 (normalized byte)"),
    ("component", "is 'VEC4' of componentType 5125, but glTF needs VEC4 of componentType 5126 (float) or 5122 "
                  "(normalized short) or 5120 (normalized byte)"),
])
def test_broken_tangents_name_the_file_and_the_accessor(tmp_path: Path, kind: str, problem: str):
    values, override = broken(kind)
    glb = Glb(meshes=[[quad(values)]], nodes=[(0, None)], accessor_overrides={(0, 0, "TANGENT"): override})
    path = glb.write(tmp_path / "bad.glb")
    assert glb.accessors[(0, 0, "TANGENT")] == 3
    with pytest.raises(AssetError) as info:
        load_model(path)
    assert str(info.value) == (f"model {path}: mesh 0 'mesh0' primitive 0: TANGENT accessor 3 {problem}; re-export the "
                               "model with its tangents, or without them (shaderlab then generates them from the "
                               "texture coordinates)")


def test_broken_tangents_in_a_scene_name_its_line_too(tmp_path: Path):
    Glb(meshes=[[quad(tangents_unlike_generated()[:3])]], nodes=[(0, None)]).write(tmp_path / "bad.glb")
    scene = tmp_path / "s.toml"
    scene.write_text('[[nodes]]\nname = "m"\nshape = { type = "model", file = "bad.glb" }\n')
    with pytest.raises(SceneError) as info:
        load_scene(scene)
    assert str(info.value).startswith(f"{scene}:3: node 'm' shape: model {tmp_path / 'bad.glb'}: mesh 0 'mesh0' "
                                      "primitive 0: TANGENT accessor 3 has 3 elements")


def test_quantized_tangents_are_read_as_normalized_numbers(tmp_path: Path):
    given = tangents_unlike_generated()
    shorts = np.round(np.c_[unit(given[:, :3].astype(np.float64)), given[:, 3]] * 32767).astype(np.int16)
    path = Glb(meshes=[[quad(shorts)]], nodes=[(0, None)]).write(tmp_path / "q.glb")
    mesh = load_model(path).mesh
    np.testing.assert_allclose(mesh.tangents, unit(given[:, :3].astype(np.float64)), atol=1e-4)


# -- drawn ---------------------------------------------------------------------------------------------


def write_turned_torus(path: Path) -> np.ndarray:
    """A torus whose file tangents are its analytic frame turned 90 degrees about the normal (t' = b,
    b' = -t, still right-handed): a normal map then shades it visibly otherwise. Returns them."""
    base = geometry.torus(1.0, 0.35, 40, 20)
    uv = np.c_[base.texcoords[:, 0], 1.0 - base.texcoords[:, 1]].astype(np.float32)
    turned = np.c_[base.binormals, np.ones(base.vertex_count)].astype(np.float32)
    prim = Primitive({"POSITION": base.positions, "NORMAL": base.normals, "TEXCOORD_0": uv, "TANGENT": turned}, base.indices)
    Glb(meshes=[[prim]], nodes=[(0, None)]).write(path)
    return turned


@pytest.mark.gpu
def test_a_normal_map_is_drawn_with_the_files_tangents(ctx, tmp_path: Path):
    from shaderlab.geometry import MeshData
    from shaderlab.render import render_image
    from shaderlab.scene import ShapeSpec

    write_turned_torus(tmp_path / "torus.glb")
    scene_file = tmp_path / "s.toml"
    scene_file.write_text(textwrap.dedent("""
        [camera]
        position = [0.4, 1.8, 2.4]
        [textures.n]
        file = "builtin:textures/brick_normal.png"
        [[nodes]]
        name = "m"
        program = "normal_mapping"
        textures = { normals_texture = "n" }
        shape = { type = "model", file = "torus.glb" }
    """))
    from_file = render_image(load_scene(scene_file), size=(160, 120), ctx=ctx)
    assert (from_file != from_file[0, 0]).any(axis=-1).mean() > 0.2, "the model is in the picture"
    mesh = load_model(tmp_path / "torus.glb").mesh
    arrays = dict(positions=mesh.positions, normals=mesh.normals, texcoords=mesh.texcoords, indices=mesh.indices)
    scene = load_scene(scene_file)
    scene.find_node("m").shape = ShapeSpec.mesh(MeshData(**arrays, tangents=mesh.tangents, binormals=mesh.binormals))
    assert np.array_equal(render_image(scene, size=(160, 120), ctx=ctx), from_file)
    scene.find_node("m").shape = ShapeSpec.mesh(MeshData(**arrays))  # generated tangents
    generated = render_image(scene, size=(160, 120), ctx=ctx)
    assert np.abs(generated.astype(int) - from_file.astype(int)).max() > 20, "the file's tangents change the shading"

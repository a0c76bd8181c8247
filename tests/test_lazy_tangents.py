"""Tangents generated only when something reads them: a MeshData made without them generates them
on first access (once, checked, read-only); a loaded model drawn by a program that reads no tangent
never generates them; one drawn with normal mapping does, and draws what eager tangents draw."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

from shaderlab import geometry
from shaderlab.assets import load_model
from shaderlab.errors import GeometryError
from shaderlab.geometry import MeshData
from shaderlab.geometry import _mesh as mesh_module
from shaderlab.scene import ShapeSpec, load_scene

trimesh = pytest.importorskip("trimesh")


def bare(mesh: MeshData) -> MeshData:
    """The same mesh with its tangents left out."""
    return MeshData(positions=mesh.positions, normals=mesh.normals, texcoords=mesh.texcoords, indices=mesh.indices)


def test_left_out_tangents_are_generated_once_on_first_access(monkeypatch):
    mesh = bare(geometry.torus(1.0, 0.3, 24, 12))
    calls = []
    real = mesh_module.generate_tangents
    monkeypatch.setattr(mesh_module, "generate_tangents", lambda *a: calls.append(1) or real(*a))
    assert not mesh.tangents_ready and not calls
    b = mesh.binormals  # either one generates both
    assert mesh.tangents_ready and len(calls) == 1
    t = mesh.tangents
    assert mesh.tangents is t and mesh.binormals is b and len(calls) == 1
    want_t, want_b = real(mesh.positions, mesh.normals, mesh.texcoords, mesh.indices)
    assert t.dtype == np.float32 and t.shape == mesh.positions.shape
    assert np.array_equal(t, want_t) and np.array_equal(b, want_b)
    assert not t.flags.writeable and not b.flags.writeable


def test_given_tangents_are_kept_and_checked():
    sphere = geometry.sphere(1.0, 8, 8)
    assert sphere.tangents_ready  # the parametric shapes give analytic frames
    arrays = dict(positions=sphere.positions, normals=sphere.normals, texcoords=sphere.texcoords,
                  indices=sphere.indices)
    with pytest.raises(GeometryError, match="tangents given without binormals"):
        MeshData(**arrays, tangents=sphere.tangents)
    with pytest.raises(GeometryError, match=r"binormals must be \(N, 3\) float32, got \(\d+, 3\) float64"):
        MeshData(**arrays, tangents=sphere.tangents, binormals=sphere.binormals.astype(np.float64))
    bad = np.array(sphere.tangents)
    bad[0, 0] = np.nan
    with pytest.raises(GeometryError, match="tangents holds NaN"):
        MeshData(**arrays, tangents=bad, binormals=sphere.binormals)
    with pytest.raises(AttributeError, match="immutable"):
        sphere.positions = sphere.normals  # type: ignore[misc]


def test_a_mesh_survives_copies_and_pickles_with_or_without_its_tangents():
    import copy
    import pickle

    from shaderlab.scene import Node, Scene

    mesh = bare(geometry.sphere(1.0, 8, 8))
    scene = Scene(name="m", nodes=[Node("blob", ShapeSpec.mesh(mesh))])
    assert copy.deepcopy(scene).nodes[0].shape.params[0][1].mesh is mesh  # immutable: shared
    assert copy.copy(mesh) is mesh
    again = pickle.loads(pickle.dumps(mesh))
    assert not again.tangents_ready and np.array_equal(again.positions, mesh.positions)
    assert not again.positions.flags.writeable
    mesh.tangents  # noqa: B018
    again = pickle.loads(pickle.dumps(mesh))
    assert again.tangents_ready and np.array_equal(again.binormals, mesh.binormals)


def test_generated_tangents_are_checked_like_given_ones(monkeypatch):
    mesh = bare(geometry.sphere(1.0, 8, 8))
    nan = np.full(mesh.positions.shape, np.nan, dtype=np.float32)
    monkeypatch.setattr(mesh_module, "generate_tangents", lambda *a: (nan, nan))
    with pytest.raises(GeometryError, match="tangents holds NaN"):
        _ = mesh.tangents
    assert not mesh.tangents_ready


def write_model(folder: Path) -> Path:
    """A bumpy textured torus as GLB, with its normals: trimesh writes no tangents."""
    base = geometry.torus(1.0, 0.35, 40, 20)
    mesh = trimesh.Trimesh(base.positions, base.indices, vertex_normals=base.normals,
                           visual=trimesh.visual.TextureVisuals(uv=base.texcoords[:, :2]), process=False)
    path = folder / "torus.glb"
    path.write_bytes(trimesh.exchange.gltf.export_glb(trimesh.Scene(mesh), include_normals=True))
    return path


def model_scene(folder: Path, program: str) -> Path:
    path = folder / f"{program}.toml"
    path.write_text(textwrap.dedent(f"""
        [camera]
        position = [0.4, 1.8, 2.4]
        [textures.n]
        file = "builtin:textures/brick_normal.png"
        [[nodes]]
        name = "m"
        program = "{program}"
        textures = {{ normals_texture = "n" }}
        shape = {{ type = "model", file = "torus.glb" }}
    """))
    return path


def test_a_loaded_model_leaves_its_tangents_for_later(tmp_path):
    model = load_model(write_model(tmp_path))
    assert not model.mesh.tangents_ready


@pytest.mark.gpu
def test_a_program_that_reads_no_tangent_never_generates_them(ctx, tmp_path):
    from shaderlab.render import render_image

    model_file = write_model(tmp_path)
    pixels = render_image(load_scene(model_scene(tmp_path, "phong")), size=(64, 48), ctx=ctx)
    assert (pixels != pixels[0, 0]).any(axis=-1).mean() > 0.2, "the model is in the picture"
    assert not load_model(model_file).mesh.tangents_ready  # the renderer's (cached) model


@pytest.mark.gpu
def test_normal_mapping_generates_them_and_draws_what_eager_tangents_draw(ctx, tmp_path):
    from shaderlab.render import render_image

    model_file = write_model(tmp_path)
    scene_file = model_scene(tmp_path, "normal_mapping")
    lazy = render_image(load_scene(scene_file), size=(160, 120), ctx=ctx)
    mesh = load_model(model_file).mesh
    assert mesh.tangents_ready
    t, b = geometry.generate_tangents(mesh.positions, mesh.normals, mesh.texcoords, mesh.indices)
    eager = MeshData(positions=mesh.positions, normals=mesh.normals, texcoords=mesh.texcoords,
                     indices=mesh.indices, tangents=t, binormals=b)
    scene = load_scene(scene_file)
    scene.find_node("m").shape = ShapeSpec.mesh(eager)
    drawn = render_image(scene, size=(160, 120), ctx=ctx)
    assert (lazy != lazy[0, 0]).any(axis=-1).mean() > 0.2, "the model is in the picture"
    assert np.array_equal(lazy, drawn)
    # Before tangents were deferred, the loader generated them from its float64 arrays (trimesh's,
    # the normals made unit in float64); from the float32 mesh they may differ in the last bit,
    # and on this model the picture does not change.
    scene_glb = trimesh.load(str(model_file), force="scene", process=False)
    part = next(iter(scene_glb.geometry.values()))
    n64 = np.asarray(part.vertex_normals, dtype=np.float64)
    n64 = n64 / np.linalg.norm(n64, axis=1)[:, None]
    uv64 = np.c_[np.asarray(part.visual.uv, dtype=np.float64)[:, :2], np.zeros(len(n64))]
    t_old, b_old = geometry.generate_tangents(np.asarray(part.vertices, dtype=np.float64), n64, uv64, part.faces)
    before = MeshData(positions=mesh.positions, normals=mesh.normals, texcoords=mesh.texcoords,
                      indices=mesh.indices, tangents=t_old, binormals=b_old)
    scene.find_node("m").shape = ShapeSpec.mesh(before)
    assert np.array_equal(lazy, render_image(scene, size=(160, 120), ctx=ctx))
    # And the normal map shows: without it (the phong program) the picture differs.
    plain = render_image(load_scene(model_scene(tmp_path, "phong")), size=(160, 120), ctx=ctx)
    assert np.abs(plain.astype(int) - lazy.astype(int)).max() > 20

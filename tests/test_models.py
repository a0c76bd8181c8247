"""Model files: OBJ (+ .mtl + textures), glTF/GLB, PLY and STL written by the tests themselves,
loaded into MeshData with their normals, texcoords, generated tangents and materials; the scene
loader's ``type = "model"`` shape with its overrides and errors; and small GPU renders that pin the
texture orientation of OBJ and glTF models."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from shaderlab.assets import MODEL_FORMATS, load_model
from shaderlab.errors import AssetError, SceneError
from shaderlab.scene import apply_overrides, load_scene

trimesh = pytest.importorskip("trimesh")

# The four quadrants of the test texture as the image file shows them (top row first).
TOP_LEFT, TOP_RIGHT, BOTTOM_LEFT, BOTTOM_RIGHT = (255, 0, 0), (0, 255, 0), (0, 0, 255), (255, 255, 255)


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(text).lstrip("\n"), encoding="utf-8")
    return path


def quadrant_image(size: int = 8) -> Image.Image:
    a = np.zeros((size, size, 3), dtype=np.uint8)
    h = size // 2
    a[:h, :h], a[:h, h:], a[h:, :h], a[h:, h:] = TOP_LEFT, TOP_RIGHT, BOTTOM_LEFT, BOTTOM_RIGHT
    return Image.fromarray(a)


def write_obj_quad(folder: Path, *, mtl: str | None = None, name: str = "quad.obj") -> Path:
    """A 2x2 quad in the xy plane facing +z, as one quad face (trimesh triangulates it)."""
    header = "mtllib quad.mtl\nusemtl tiles\n" if mtl is not None else ""
    if mtl is not None:
        write(folder / "quad.mtl", mtl)
    return write(folder / name, header + textwrap.dedent("""
        v -1 -1 0
        v 1 -1 0
        v 1 1 0
        v -1 1 0
        vt 0 0
        vt 1 0
        vt 1 1
        vt 0 1
        vn 0 0 1
        f 1/1/1 2/2/1 3/3/1 4/4/1
    """).lstrip("\n"))


MTL = """
    newmtl tiles
    Ka 0.05 0.1 0.15
    Kd 0.5 0.6 0.7
    Ks 0.25 0.25 0.25
    Ke 0.0 0.1 0.0
    Ns 42
    map_Kd textures/tiles.png
    map_Ks -s 1 1 1 spec.png
    map_Bump -bm 0.5 normal.png
    map_d opacity.png
"""


@pytest.fixture
def obj_folder(tmp_path: Path) -> Path:
    (tmp_path / "textures").mkdir()
    quadrant_image().save(tmp_path / "textures" / "tiles.png")
    for name in ("spec.png", "normal.png", "opacity.png"):
        Image.new("RGB", (2, 2), (128, 128, 255)).save(tmp_path / name)
    write_obj_quad(tmp_path, mtl=MTL)
    return tmp_path


def textured_trimesh_quad():
    vertices = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], dtype=float)
    faces = np.array([[0, 1, 2], [0, 2, 3]])
    uv = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    material = trimesh.visual.material.PBRMaterial(
        name="tiles", baseColorFactor=[0.2, 0.4, 0.6, 1.0], emissiveFactor=[0.1, 0.0, 0.0],
        baseColorTexture=quadrant_image(), normalTexture=Image.new("RGB", (2, 2), (128, 128, 255)))
    mesh = trimesh.Trimesh(vertices, faces, vertex_normals=np.tile([0.0, 0.0, 1.0], (4, 1)),
                           visual=trimesh.visual.TextureVisuals(uv=uv, material=material), process=False)
    return mesh


# -- OBJ -------------------------------------------------------------------------------------------


def test_obj_with_mtl_loads_mesh_material_and_textures(obj_folder: Path) -> None:
    model = load_model(obj_folder / "quad.obj")
    mesh = model.mesh
    assert model.format == "OBJ" and model.parts == 1 and model.has_texcoords
    assert mesh.vertex_count == 4 and mesh.triangle_count == 2  # the quad face was triangulated
    np.testing.assert_allclose(mesh.normals, np.tile([0.0, 0.0, 1.0], (4, 1)))
    assert set(map(tuple, mesh.texcoords.tolist())) == {(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)}
    # Texcoords follow the positions: (u, v) = ((x + 1) / 2, (y + 1) / 2).
    np.testing.assert_allclose(mesh.texcoords[:, :2], (mesh.positions[:, :2] + 1.0) / 2.0)
    np.testing.assert_allclose(mesh.tangents, np.tile([1.0, 0.0, 0.0], (4, 1)), atol=1e-6)
    np.testing.assert_allclose(mesh.binormals, np.tile([0.0, 1.0, 0.0], (4, 1)), atol=1e-6)
    # Counter-clockwise seen from the normal's side.
    p = mesh.positions[mesh.indices]
    assert (np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])[:, 2] > 0).all()

    m = model.material
    assert m.name == "tiles"
    assert m.ambient == (0.05, 0.1, 0.15) and m.diffuse == (0.5, 0.6, 0.7)
    assert m.specular == (0.25, 0.25, 0.25) and m.emissive == (0.0, 0.1, 0.0) and m.shininess == 42.0
    files = {t.sampler: t.file for t in model.textures}
    assert files == {
        "diffuse_texture": (obj_folder / "textures" / "tiles.png").resolve(),
        "specular_texture": (obj_folder / "spec.png").resolve(),  # "-s 1 1 1" skipped
        "normals_texture": (obj_folder / "normal.png").resolve(),  # "-bm 0.5" skipped
        "opacity_texture": (obj_folder / "opacity.png").resolve(),
    }
    assert all(t.error is None for t in model.textures)


def test_obj_without_mtl_or_texcoords(tmp_path: Path) -> None:
    write(tmp_path / "tri.obj", """
        v 0 0 0
        v 1 0 0
        v 0 1 0
        f 1 2 3
    """)
    model = load_model(tmp_path / "tri.obj")
    assert not model.has_texcoords and model.textures == () and model.material.diffuse is None
    np.testing.assert_allclose(model.mesh.normals, np.tile([0.0, 0.0, 1.0], (3, 1)), atol=1e-7)
    np.testing.assert_array_equal(model.mesh.texcoords, 0.0)
    t, b, n = model.mesh.tangents, model.mesh.binormals, model.mesh.normals
    assert np.isfinite(t).all() and np.abs(np.einsum("ij,ij->i", t, n)).max() < 1e-6
    np.testing.assert_allclose(np.linalg.norm(b, axis=1), 1.0, atol=1e-6)


def test_obj_missing_texture_is_kept_with_an_error_naming_the_mtl_line(tmp_path: Path) -> None:
    write_obj_quad(tmp_path, mtl="newmtl tiles\nKd 1 0 0\nmap_Kd nowhere/gone.png\n")
    model = load_model(tmp_path / "quad.obj")
    tex = model.texture("diffuse_texture")
    assert tex is not None and tex.error is not None
    assert f"{tmp_path / 'quad.mtl'}:3 map_Kd" in tex.error and "'nowhere/gone.png' not found" in tex.error
    assert "bind your own diffuse_texture" in tex.error


def test_obj_texture_with_a_foreign_absolute_path_is_found_by_its_name(tmp_path: Path) -> None:
    quadrant_image().save(tmp_path / "tiles.png")
    write_obj_quad(tmp_path, mtl="newmtl tiles\nmap_Kd C:\\Users\\someone\\tiles.png\n")
    tex = load_model(tmp_path / "quad.obj").texture("diffuse_texture")
    assert tex is not None and tex.error is None and tex.file == (tmp_path / "tiles.png").resolve()


# -- glTF / GLB ------------------------------------------------------------------------------------


@pytest.mark.parametrize("ext", [".glb", ".gltf"])
def test_gltf_parts_are_concatenated_with_their_transforms(tmp_path: Path, ext: str) -> None:
    scene = trimesh.Scene()
    scene.add_geometry(textured_trimesh_quad(), node_name="left",
                       transform=trimesh.transformations.translation_matrix([-3.0, 0.0, 0.0]))
    scene.add_geometry(trimesh.creation.box(extents=(1.0, 1.0, 1.0)), node_name="right",
                       transform=trimesh.transformations.translation_matrix([3.0, 0.0, 0.0]))
    path = tmp_path / f"pair{ext}"
    scene.export(path)
    model = load_model(path)
    assert model.format == MODEL_FORMATS[ext] and model.parts == 2
    mesh = model.mesh
    assert mesh.triangle_count == 2 + 12
    xs = mesh.positions[:, 0]
    assert xs.min() == pytest.approx(-4.0) and xs.max() == pytest.approx(3.5)
    assert not model.has_texcoords  # the box has none
    # The material comes from the part with the most triangles only when it has one: the quad's.
    assert model.material.diffuse == pytest.approx((0.2, 0.4, 0.6), abs=1 / 255)
    assert model.material.emissive == pytest.approx((0.1, 0.0, 0.0))
    assert {t.sampler for t in model.textures} == {"diffuse_texture", "normals_texture"}
    image = model.texture("diffuse_texture").image
    assert image is not None
    # Flipped like every 2D texture: row 0 is the image's bottom row (blue, white).
    assert tuple(image.pixels[0, 0, :3]) == BOTTOM_LEFT and tuple(image.pixels[-1, 0, :3]) == TOP_LEFT


def test_gltf_texcoords_survive_the_v_flip(tmp_path: Path) -> None:
    path = tmp_path / "quad.glb"
    textured_trimesh_quad().export(path)
    model = load_model(path)
    assert model.has_texcoords
    np.testing.assert_allclose(model.mesh.texcoords[:, :2], (model.mesh.positions[:, :2] + 1.0) / 2.0, atol=1e-6)
    np.testing.assert_allclose(model.mesh.tangents, np.tile([1.0, 0.0, 0.0], (4, 1)), atol=1e-6)


def test_a_mirroring_transform_flips_the_winding(tmp_path: Path) -> None:
    scene = trimesh.Scene()
    box = trimesh.creation.box()
    scene.add_geometry(box, node_name="mirrored", transform=np.diag([-1.0, 1.0, 1.0, 1.0]))
    path = tmp_path / "mirrored.glb"
    scene.export(path)
    mesh = load_model(path).mesh
    p = mesh.positions[mesh.indices]
    face_normals = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    centre = p.mean(axis=1)
    assert (np.einsum("ij,ij->i", face_normals, centre) > 0).all(), "faces turned inside out"
    vertex_n = mesh.normals[mesh.indices].mean(axis=1)
    assert (np.einsum("ij,ij->i", vertex_n, centre) > 0).all(), "normals point inward"


# -- PLY and STL -----------------------------------------------------------------------------------


def test_ply_keeps_its_normals_and_texcoords(tmp_path: Path) -> None:
    # Normals deliberately tilted away from the face normal: they must come from the file.
    tilt = np.array([0.0, 0.6, 0.8])
    write(tmp_path / "tri.ply", f"""
        ply
        format ascii 1.0
        element vertex 3
        property float x
        property float y
        property float z
        property float nx
        property float ny
        property float nz
        property float s
        property float t
        element face 1
        property list uchar int vertex_indices
        end_header
        0 0 0 {tilt[0]} {tilt[1]} {tilt[2]} 0 0
        1 0 0 {tilt[0]} {tilt[1]} {tilt[2]} 1 0
        0 1 0 {tilt[0]} {tilt[1]} {tilt[2]} 0 1
        3 0 1 2
    """)
    model = load_model(tmp_path / "tri.ply")
    assert model.format == "PLY" and model.has_texcoords
    np.testing.assert_allclose(model.mesh.normals, np.tile(tilt, (3, 1)), atol=1e-6)
    np.testing.assert_allclose(model.mesh.texcoords[:, :2], [[0, 0], [1, 0], [0, 1]])
    # Gram-Schmidt: the tangent is dp/du = +x, already perpendicular to the tilted normal.
    np.testing.assert_allclose(model.mesh.tangents, np.tile([1.0, 0.0, 0.0], (3, 1)), atol=1e-6)
    np.testing.assert_allclose(model.mesh.binormals, np.tile(np.cross(tilt, [1.0, 0.0, 0.0]), (3, 1)), atol=1e-6)


def test_binary_ply_from_trimesh(tmp_path: Path) -> None:
    box = trimesh.creation.box()
    box.visual = trimesh.visual.TextureVisuals(uv=np.random.default_rng(1).random((len(box.vertices), 2)))
    box.export(tmp_path / "box.ply")
    model = load_model(tmp_path / "box.ply")
    # The file has no normals: the cube's 8 corners split into 4 per face, each face flat.
    assert model.mesh.vertex_count == 24 and model.mesh.triangle_count == 12 and model.has_texcoords
    assert np.unique(np.round(model.mesh.normals, 6), axis=0).shape == (6, 3)


def test_missing_normals_smooth_gentle_curves_and_keep_sharp_edges(tmp_path: Path) -> None:
    ball = trimesh.creation.icosphere(subdivisions=3)
    trimesh.Trimesh(ball.vertices, ball.faces, process=False).export(tmp_path / "ball.ply")
    model = load_model(tmp_path / "ball.ply")
    mesh = model.mesh
    assert mesh.vertex_count == len(ball.vertices)  # nowhere sharper than the crease angle: no splits
    radial = mesh.positions / np.linalg.norm(mesh.positions, axis=1, keepdims=True)
    assert (mesh.normals * radial).sum(axis=1).min() > 0.999


def test_stl_is_flat_shaded_with_unit_face_normals(tmp_path: Path) -> None:
    trimesh.creation.box().export(tmp_path / "box.stl")
    model = load_model(tmp_path / "box.stl")
    mesh = model.mesh
    assert model.format == "STL" and not model.has_texcoords
    assert mesh.triangle_count == 12 and mesh.vertex_count == 36  # STL stores every corner
    axis = np.abs(mesh.normals).max(axis=1)
    np.testing.assert_allclose(axis, 1.0, atol=1e-6)  # each normal is a face's axis, not a corner average
    p = mesh.positions[mesh.indices]
    face_n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    assert (np.einsum("ij,ij->i", face_n, mesh.normals[mesh.indices[:, 0]]) > 0).all()


# -- errors ----------------------------------------------------------------------------------------


def test_missing_and_unsupported_files(tmp_path: Path) -> None:
    with pytest.raises(AssetError, match=r"model file not found: .*nope\.obj"):
        load_model(tmp_path / "nope.obj")
    write(tmp_path / "thing.fbx", "x")
    with pytest.raises(AssetError, match=r"unsupported format '\.fbx'; shaderlab reads \.obj \(OBJ\), \.gltf"):
        load_model(tmp_path / "thing.fbx")
    with pytest.raises(AssetError, match="is a folder"):
        load_model(tmp_path)


@pytest.mark.parametrize(("name", "text", "expected"), [
    ("empty.obj", "# nothing here\n", r"is empty: it has no vertices"),
    ("lines.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n", r"2 vertices but no triangles: line 3: a line with 2 corner"),
    ("edge.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", r"no triangles: line 4: a face with 2 corner"),
    ("edge.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
                 "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n2 0 1\n",
     r"its 1 face\(s\) have fewer than 3 corners"),
    ("points.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
                   "end_header\n0 0 0\n1 0 0\n", r"holds only points"),
])
def test_models_without_triangles_say_why(tmp_path: Path, name: str, text: str, expected: str) -> None:
    write(tmp_path / name, text)
    with pytest.raises(AssetError, match=expected) as info:
        load_model(tmp_path / name)
    assert str(tmp_path / name) in str(info.value)


# Ten vertices whose coordinates hold every lone "0" that is not a face index: 0, 0.5, -0, 10.
_OBJ_HEAD = "".join(f"v {x} {y} 0\n" for x, y in [(0, 0), (1, 0), (0, 1), (0.5, 10), ("-0", 1), (2, 2), (3, 0),
                                                 (0, 3), (1, 1), (10, 0)]) + "vt 0 0\nvt 1 0\nvt 0.5 1\nvn 0 0 1\n"
_PAD = "v 1.5 2.5 3.5\n" * 6000  # 84 kB: the line lies past the first 64 kB chunk of the scan


@pytest.mark.parametrize(("tail", "line"), [
    ("f 1 2 0\n", 15),
    ("f\t1\t0\t2\n", 15),
    ("f 1/0/1 2/1/1 3/1/1\n", 15),
    ("f 1/1/1 2/1/1 3/1/0\n", 15),
    ("f 0//1 2//1 3//1\n", 15),
    ("f 1//0 2//1 3//1\n", 15),
    ("f 1/0 2/1 3/1\n", 15),
    ("  f 1 0 2\n", 15),
    ("f 1 2 3\r\nf 1 2 0\r\n", 16),
    ("f 1 2 3\nf 1 2 0", 16),
    ("f 1 2 3\nf 0 2 3 # 0\nf 1 0 3\n", 16),
    (_PAD + "f 1 2 3\nf 1 0 3\n", 6016),
    (_PAD[:-1] + " 0\nf 1 2 3\n" + _PAD + "f 1 0 3", 12016),
    ("f 1 2 3 # 0 here\n", None),
    ("f 10 2 3\nf -1 -2 -3\nf 1 2 -0\nf 1 2 00\nf 1 2 0.5\n", None),
    ("l 1 0\np 0\nusemtl 0\no 0\ng 0\ns 0\n# f 1 2 0\nfo 0\nF 0 1 2\nf 1 2 3\n", None),
    (_PAD + "v 0 0 0\nf 1 2 3", None),
])
def test_obj_face_index_zero_is_refused_naming_its_line(tmp_path: Path, tail: str, line: int | None) -> None:
    from shaderlab.assets._models import _check_obj_zero_index

    path = tmp_path / "m.obj"
    path.write_bytes((_OBJ_HEAD + tail).encode())
    if line is None:
        _check_obj_zero_index(path)
    else:
        with pytest.raises(AssetError, match=rf"m\.obj:{line}: a face uses index 0"):
            _check_obj_zero_index(path)


def test_obj_index_zero_found_by_load_model_in_crlf_and_without_a_last_newline(tmp_path: Path) -> None:
    for name, text, line in (("crlf.obj", _OBJ_HEAD.replace("\n", "\r\n") + "f 1 2 3\r\nf 1 0 3\r\n", 16),
                             ("eof.obj", _OBJ_HEAD + _PAD + "f 1 2 3\nf 1 2 0", 6016)):
        (tmp_path / name).write_bytes(text.encode())
        with pytest.raises(AssetError, match=rf"{name}:{line}: a face uses index 0"):
            load_model(tmp_path / name)


def test_obj_mtllib_lines_in_any_case_anywhere_in_the_file(tmp_path: Path) -> None:
    from shaderlab.assets._materials import _mtllib_files

    (tmp_path / "with space.mtl").write_text("")
    path = tmp_path / "m.obj"
    path.write_bytes(("mtllib a.mtl\r\n" + _OBJ_HEAD + " mtllib indented.mtl\nmtl x\nMtlLib b.mtl  c.mtl\n" + _PAD
                      + "MTLLIB with space.mtl\nmtllib\nusemtl m\nf 1 2 3\nmtllib sub\\d.mtl").encode())
    assert _mtllib_files(path) == [tmp_path / n for n in ("a.mtl", "b.mtl", "c.mtl", "with space.mtl", "sub/d.mtl")]


def test_a_broken_binary_file_is_an_asset_error(tmp_path: Path) -> None:
    (tmp_path / "broken.glb").write_bytes(b"glTF\x02\x00\x00\x00garbage")
    with pytest.raises(AssetError, match=r"cannot read glTF binary model .*broken\.glb: .*re-export it"):
        load_model(tmp_path / "broken.glb")


def test_model_loading_needs_no_gl() -> None:
    code = (
        "import sys; sys.modules['moderngl'] = None\n"
        "import trimesh, tempfile, os\n"
        "from shaderlab.assets import load_model\n"
        "d = tempfile.mkdtemp(); p = os.path.join(d, 'b.stl'); trimesh.creation.box().export(p)\n"
        "print(load_model(p).mesh.triangle_count)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "12"


# -- scene files -----------------------------------------------------------------------------------


def model_scene(folder: Path, node: str, extra: str = "") -> Path:
    """``extra`` (top-level tables), then one node "tile" whose first line after its name is ``node``'s."""
    path = folder / "scene.toml"
    path.write_text(extra + '[[nodes]]\nname = "tile"\n' + textwrap.dedent(node).lstrip("\n"), encoding="utf-8")
    return path


def test_scene_model_takes_the_files_material_and_textures(obj_folder: Path) -> None:
    path = model_scene(obj_folder, 'shape = { type = "model", file = "quad.obj" }\nprogram = "normal_mapping"\n')
    scene = load_scene(path)
    node = scene.find_node("tile")
    assert node.shape.type == "model" and node.shape.kwargs() == {"file": str((obj_folder / "quad.obj").resolve())}
    assert node.material.diffuse == (0.5, 0.6, 0.7) and node.material.shininess == 42.0
    assert set(node.textures) == {"diffuse_texture", "specular_texture", "normals_texture", "opacity_texture"}
    spec = scene.textures[node.textures["diffuse_texture"]]
    assert spec.kind == "2d" and spec.file == (obj_folder / "textures" / "tiles.png").resolve()


def test_scene_material_and_textures_override_the_models(obj_folder: Path) -> None:
    path = model_scene(obj_folder, """
        shape = { type = "model", file = "quad.obj" }
        textures = { diffuse_texture = "bricks" }
        material = { diffuse = [1.0, 0.0, 0.0] }
    """, extra='[textures.bricks]\nfile = "builtin:textures/brick_diffuse.png"\n')
    scene = load_scene(path)
    node = scene.find_node("tile")
    assert node.textures["diffuse_texture"] == "bricks"
    assert node.textures["specular_texture"].endswith("#specular_texture")  # the rest stay the model's
    assert node.material.diffuse == (1.0, 0.0, 0.0)  # overridden key
    assert node.material.ambient == (0.05, 0.1, 0.15) and node.material.shininess == 42.0  # the model's


def test_a_missing_model_texture_fails_only_when_used(tmp_path: Path) -> None:
    write_obj_quad(tmp_path, mtl="newmtl tiles\nmap_Kd gone.png\n")
    used = model_scene(tmp_path, 'shape = { type = "model", file = "quad.obj" }\n')
    with pytest.raises(SceneError) as info:
        load_scene(used)
    text = str(info.value)
    assert text.startswith(f"{used}:3: node 'tile' shape: ") and "map_Kd: texture file 'gone.png' not found" in text
    overridden = model_scene(tmp_path, """
        shape = { type = "model", file = "quad.obj" }
        textures = { diffuse_texture = "bricks" }
    """, extra='[textures.bricks]\nfile = "builtin:textures/brick_diffuse.png"\n')
    assert load_scene(overridden).find_node("tile").textures == {"diffuse_texture": "bricks"}


def test_scene_model_errors_name_the_scene_line(tmp_path: Path) -> None:
    cases = [
        ('shape = { type = "model" }', "a model needs a file"),
        ('shape = { type = "model", file = "missing.obj" }', "file 'missing.obj' not found; looked in:"),
        ('shape = { type = "model", file = "quad.obj", scale = 2 }', "unknown key 'scale'"),
        ('shape = { type = "model", file = "empty.obj" }', "is empty: it has no vertices"),
        ('shape = { type = "modle", file = "quad.obj" }', "must be one of sphere, torus, quad, circle_ring, fullscreen_triangle, model"),
    ]
    write(tmp_path / "empty.obj", "# nothing\n")
    write_obj_quad(tmp_path)
    for shape, message in cases:
        path = model_scene(tmp_path, shape + "\n")
        with pytest.raises(SceneError) as info:
            load_scene(path)
        assert str(info.value).startswith(f"{path}:3: node 'tile' shape"), str(info.value)
        assert message in str(info.value)


def test_normal_map_on_a_model_without_texcoords_is_refused(tmp_path: Path) -> None:
    write(tmp_path / "tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    path = model_scene(tmp_path, """
        shape = { type = "model", file = "tri.obj" }
        program = "normal_mapping"
        textures = { normals_texture = "bumps" }
    """, extra='[textures.bumps]\nfile = "builtin:textures/brick_normal.png"\n')
    with pytest.raises(SceneError) as info:
        load_scene(path)
    text = str(info.value)
    assert text.startswith(f"{path}:5: node 'tile': model ") and "has no texture coordinates" in text
    assert "use_normal_mapping = false" in text and 'program = "phong"' in text
    # The same node drawn with phong loads; switching it to normal_mapping later is refused too.
    path.write_text(path.read_text().replace('program = "normal_mapping"', 'program = "phong"'))
    scene = load_scene(path)
    with pytest.raises(SceneError, match="has no texture coordinates"):
        apply_overrides(scene, ["tile=normal_mapping"])
    # With normal mapping switched off it is fine.
    scene = load_scene(path)
    apply_overrides(scene, ["tile=normal_mapping"], ["tile.use_normal_mapping=false"])


# -- GPU: what a model looks like --------------------------------------------------------------------


def quadrant_colours(pixels: np.ndarray) -> tuple[np.ndarray, ...]:
    """The colours at the centres of the four quadrants of the middle of the picture."""
    h, w = pixels.shape[:2]
    at = lambda fx, fy: pixels[int(h * fy), int(w * fx)].astype(int)
    return at(0.4, 0.4), at(0.6, 0.4), at(0.4, 0.6), at(0.6, 0.6)  # top-left, top-right, ...


def dominant(colour: np.ndarray) -> tuple[int, int, int]:
    return tuple(int(c > colour.max() * 0.6) for c in colour)


@pytest.mark.gpu
@pytest.mark.parametrize("fmt", ["obj", "glb"])
def test_model_texture_shows_the_right_way_up(ctx, tmp_path: Path, fmt: str) -> None:
    from shaderlab.render import render_image

    if fmt == "obj":
        quadrant_image().save(tmp_path / "tiles.png")
        write_obj_quad(tmp_path, mtl="newmtl tiles\nKa 0 0 0\nKs 0 0 0\nmap_Kd tiles.png\n")
        file = "quad.obj"
    else:
        textured_trimesh_quad().export(tmp_path / "quad.glb")
        file = "quad.glb"
    path = write(tmp_path / "scene.toml", f"""
        [camera]
        position = [0.0, 0.0, 3.0]
        [light]
        position = [0.0, 0.0, 3.0]
        [render]
        background = [0.0, 0.0, 0.0]
        [[nodes]]
        name = "tile"
        shape = {{ type = "model", file = "{file}" }}
        program = "phong"
        material = {{ ambient = [0.0, 0.0, 0.0], specular = [0.0, 0.0, 0.0], emissive = [0.0, 0.0, 0.0] }}
    """)
    pixels = render_image(load_scene(path), size=(64, 64), ctx=ctx)
    tl, tr, bl, br = quadrant_colours(pixels)
    assert dominant(tl) == (1, 0, 0) and dominant(tr) == (0, 1, 0), (tl, tr)
    assert dominant(bl) == (0, 0, 1) and dominant(br) == (1, 1, 1), (bl, br)
    assert tuple(pixels[0, 0]) == (0, 0, 0)


@pytest.mark.gpu
def test_normal_mapped_model_matches_the_same_mesh_as_a_builtin_quad(ctx, tmp_path: Path) -> None:
    # The OBJ quad with generated tangents draws exactly like the built-in quad shape, whose frames
    # are analytic, under normal mapping with the shipped normal map.
    from shaderlab.render import render_image

    write_obj_quad(tmp_path)
    common = """
        [camera]
        position = [0.5, 0.3, 3.0]
        [textures.n]
        file = "builtin:textures/brick_normal.png"
        [[nodes]]
        name = "tile"
        program = "normal_mapping"
        textures = { normals_texture = "n" }
    """
    a = write(tmp_path / "a.toml", common + 'shape = { type = "model", file = "quad.obj" }\n')
    b = write(tmp_path / "b.toml", common + 'shape = { type = "quad", width = 2.0, height = 2.0 }\n')
    pa = render_image(load_scene(a), size=(96, 96), ctx=ctx).astype(int)
    pb = render_image(load_scene(b), size=(96, 96), ctx=ctx).astype(int)
    assert np.abs(pa - pb).max() <= 1
    assert np.abs(pa[30:60, 30:60] - pa[30:60, 30:60].mean(axis=(0, 1))).max() > 20, "no bumps visible"

"""save_scene: edits written into the scene file with its comments, order and formatting kept;
the GUI-edit merge (apply_edits / scene_edits) the viewer uses when the file changes under it."""

from __future__ import annotations

import difflib
from pathlib import Path

import pytest

from shaderlab.errors import SceneError
from shaderlab.scene import apply_edits, builtin_scene_path, kept_edits, load_scene, save_scene, scene_edits

TEXT = """\
# My scene. This comment, the blank lines and the key order must survive a save.
name = "saving"

[camera]
position = [0.0, 0.5, 6.0]  # a little above
fov_y = 45.0

[render]
size = [64, 48]

[textures.brick]
file = "builtin:textures/brick_diffuse.png"

[[nodes]]
name = "ball"   # the subject
shape = { type = "sphere", radius = 1.5, longitude_splits = 16, latitude_splits = 8 }
program = "phong"
cull = "back"   # closed
material = { diffuse = [0.7, 0.2, 0.4], shininess = 10.0 }
children = [
    { name = "moon", shape = { type = "sphere", radius = 0.2 }, translate = [2.0, 0.0, 0.0] },
]

[[nodes]]
name = "floor"
shape = { type = "quad" }

[nodes.material]
ambient = [0.0, 0.0, 0.0]   # dark
"""


@pytest.fixture
def scene_file(tmp_path: Path) -> Path:
    path = tmp_path / "scene.toml"
    path.write_text(TEXT)
    return path


def _changed_lines(before: str, after: str) -> tuple[list[str], list[str]]:
    diff = list(difflib.ndiff(before.splitlines(), after.splitlines()))
    return [d[2:] for d in diff if d.startswith("- ")], [d[2:] for d in diff if d.startswith("+ ")]


def test_only_the_edited_values_change_and_comments_stay(scene_file: Path):
    scene = load_scene(scene_file)
    ball = scene.find_node("ball")
    assert ball is not None
    ball.material.diffuse = (0.1, 0.2, 0.30000001192092896)  # as a 32-bit colour widget leaves it
    ball.cull = "none"
    ball.uniforms["strength"] = 0.25
    ball.textures["diffuse_texture"] = "brick"
    moon = scene.find_node("moon")
    assert moon is not None
    moon.visible = False
    floor = scene.find_node("floor")
    assert floor is not None
    floor.program = "diffuse"
    floor.material.ambient = (0.5, 0.5, 0.5)
    scene.camera.position = (1.0, 2.0, 3.0)
    scene.light.position = (0.0, 5.0, 0.0)
    assert save_scene(scene) == scene_file
    after = scene_file.read_text()
    removed, added = _changed_lines(TEXT, after)
    assert removed == [
        "position = [0.0, 0.5, 6.0]  # a little above",
        'cull = "back"   # closed',
        "material = { diffuse = [0.7, 0.2, 0.4], shininess = 10.0 }",
        '    { name = "moon", shape = { type = "sphere", radius = 0.2 }, translate = [2.0, 0.0, 0.0] },',
        "ambient = [0.0, 0.0, 0.0]   # dark",
    ]
    assert "position = [1.0, 2.0, 3.0]  # a little above" in added
    assert 'cull = "none"   # closed' in added
    assert "material = { diffuse = [0.1, 0.2, 0.3], shininess = 10.0 }" in added
    assert "ambient = [0.5, 0.5, 0.5]   # dark" in added
    assert any("visible = false" in line and '"moon"' in line for line in added)
    assert 'program = "diffuse"' in added
    # Every comment of the original is still there, in order.
    comments = [line for line in TEXT.splitlines() if "#" in line]
    assert [line.split("#", 1)[1] for line in after.splitlines() if "#" in line] == \
        [line.split("#", 1)[1] for line in comments]
    # Loading the saved file gives the edited scene: nothing is left to save.
    again = load_scene(scene_file)
    assert scene_edits(scene, again) == {}
    assert again.find_node("ball").uniforms["strength"] == 0.25  # type: ignore[union-attr]
    assert again.light.position == (0.0, 5.0, 0.0)
    # Atomic: no temporary file is left beside it.
    assert sorted(p.name for p in scene_file.parent.iterdir()) == ["scene.toml"]


def test_saving_an_unedited_scene_leaves_the_file_byte_for_byte(scene_file: Path):
    before = scene_file.read_bytes()
    save_scene(load_scene(scene_file))
    assert scene_file.read_bytes() == before


def test_a_builtin_scene_is_saved_as_a_new_file_that_loads(tmp_path: Path):
    scene = load_scene("default")
    builtin_text = builtin_scene_path("default").read_text()  # type: ignore[union-attr]
    scene.light.position = (1.0, 1.0, 1.0)
    out = save_scene(scene, tmp_path / "default.toml", base=load_scene("default"))
    text = out.read_text()
    assert text.startswith("# The course assignment")  # the built-in's comments came along
    assert builtin_scene_path("default").read_text() == builtin_text  # type: ignore[union-attr]
    again = load_scene(out)
    assert again.light.position == (1.0, 1.0, 1.0)
    assert scene_edits(scene, again) == {}


def test_a_result_that_would_not_load_is_not_written(scene_file: Path):
    scene = load_scene(scene_file)
    scene.find_node("ball").cull = "sideways"  # type: ignore[union-attr,assignment]
    with pytest.raises(SceneError, match=r"scene\.toml.*would not load.*nothing was written.*cull"):
        save_scene(scene)
    assert scene_file.read_text() == TEXT


def test_a_node_the_file_no_longer_has_is_named(scene_file: Path):
    scene = load_scene(scene_file)
    scene.find_node("ball").name = "renamed"  # type: ignore[union-attr]
    with pytest.raises(SceneError, match="no node named renamed"):
        save_scene(scene)
    assert scene_file.read_text() == TEXT


def test_a_scene_without_a_file_needs_a_path():
    from shaderlab.scene import Scene

    with pytest.raises(SceneError, match="give save_scene a path"):
        save_scene(Scene(name="x"))


def test_gui_edits_survive_an_editor_save_of_other_keys(scene_file: Path):
    """What the viewer does on a reload: edits to keys the file did not change are kept."""
    loaded = load_scene(scene_file)
    shown = load_scene(scene_file)
    shown.find_node("ball").material.diffuse = (0.0, 1.0, 0.0)  # type: ignore[union-attr]
    shown.find_node("ball").cull = "none"  # type: ignore[union-attr]
    edits = scene_edits(shown, loaded)
    assert set(edits) == {("node", "ball", "material", "diffuse"), ("node", "ball", "cull")}
    # The user's editor changes the cull key (and something else) in the file.
    scene_file.write_text(TEXT.replace('cull = "back"', 'cull = "front"').replace("fov_y = 45.0", "fov_y = 50.0"))
    new = load_scene(scene_file)
    kept = kept_edits(edits, loaded, new)
    assert set(kept) == {("node", "ball", "material", "diffuse")}
    assert apply_edits(new, kept) == []
    ball = new.find_node("ball")
    assert ball is not None
    assert ball.material.diffuse == (0.0, 1.0, 0.0), "a GUI edit of a key the file did not change is kept"
    assert ball.cull == "front", "the file's own change of a key wins over the GUI's"
    assert new.camera.fov_y == 50.0


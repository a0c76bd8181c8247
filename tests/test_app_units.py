"""The viewer's pure parts without a window: camera, uniform widgets, the log, the file watcher."""

from __future__ import annotations

import io
import math
import time
from pathlib import Path

import numpy as np
import pytest

from shaderlab.app._camera import CameraController, MoveInput
from shaderlab.app._log import LogBuffer, line_severity
from shaderlab.app._uniform_widgets import UniformWidgets, initial_value, slider_range, widget_for
from shaderlab.scene import Camera, Node, ShapeSpec

# -- camera ----------------------------------------------------------------------------------


def test_camera_starts_at_the_scene_camera():
    home = Camera(position=(3.0, 4.0, 5.0), target=(1.0, 0.0, 0.0), fov_y=60.0)
    cam = CameraController(home).camera()
    assert np.allclose(cam.position, home.position) and np.allclose(cam.target, home.target)
    assert cam.fov_y == 60.0 and np.allclose(cam.up, (0.0, 1.0, 0.0))


def test_wasd_moves_along_the_view_with_shift_and_ctrl():
    c = CameraController(Camera(position=(0.0, 0.0, 6.0)), speed=2.0)
    c.update(0.5, MoveInput(forward=1.0))
    assert np.allclose(c.position, (0.0, 0.0, 5.0))  # 2 units/s for 0.5 s toward -z
    c.update(0.5, MoveInput(right=1.0, fast=True))
    assert np.allclose(c.position, (4.0, 0.0, 5.0))  # x4 (Ctrl)
    c.update(1.0, MoveInput(up=-1.0, slow=True))
    assert np.allclose(c.position, (4.0, -0.5, 5.0))  # x0.25 (Shift), Q is down


def test_the_course_camera_settings_and_motion_by_true_elapsed_time():
    c = CameraController(Camera(position=(0.0, 0.0, 6.0)))
    assert c.speed == 3.0 and c.sensitivity == 0.003  # CG_Labs' FPS camera as the assignments set it
    slow, fast = CameraController(Camera(position=(0.0, 0.0, 6.0))), CameraController(Camera(position=(0.0, 0.0, 6.0)))
    for _ in range(10):  # holding W for 2 s at 5 frames per second...
        slow.update(0.2, MoveInput(forward=1.0))
    for _ in range(120):  # ... and at 60
        fast.update(1.0 / 60.0, MoveInput(forward=1.0))
    assert np.allclose(slow.position, (0.0, 0.0, 0.0)) and np.allclose(fast.position, slow.position)
    # Q/E move along the view's up (as the course's camera does): looking down at 45 degrees,
    # E moves up and towards the target's side.
    tilted = CameraController(Camera(position=(0.0, 6.0, 6.0)))
    tilted.update(1.0, MoveInput(up=1.0))
    assert np.allclose(tilted.position, (0.0, 6.0 + 3.0 / math.sqrt(2), 6.0 - 3.0 / math.sqrt(2)))


def test_in_orbit_mode_the_movement_keys_orbit_and_dolly_around_the_target():
    c = CameraController(Camera(position=(0.0, 0.0, 6.0)), orbit=True)
    c.update(1.0, MoveInput(right=1.0))  # 3 units along a circle of radius 6: half a radian
    assert np.allclose(c.target, (0.0, 0.0, 0.0), atol=1e-9)
    assert np.linalg.norm(c.position) == pytest.approx(6.0)
    assert abs(math.atan2(c.position[0], c.position[2])) == pytest.approx(0.5)
    c.update(1.0, MoveInput(up=1.0))  # orbit up: the camera rises, still 6 from the target
    assert c.position[1] > 0.0 and np.linalg.norm(c.position) == pytest.approx(6.0)
    c.update(1.0, MoveInput(forward=1.0))  # dolly in by 3
    assert np.linalg.norm(c.position) == pytest.approx(3.0) and np.allclose(c.target, (0.0, 0.0, 0.0), atol=1e-9)


def test_drag_turns_the_view_and_pitch_stays_below_the_pole():
    c = CameraController(Camera(position=(0.0, 0.0, 6.0)), sensitivity=0.01)
    c.update(0.0, MoveInput(look=(math.pi / 2 / 0.01, 0.0)))  # quarter turn to the right
    assert np.allclose(c.forward, (1.0, 0.0, 0.0), atol=1e-9)
    c.update(0.0, MoveInput(look=(0.0, -1e6)))  # far up
    assert math.degrees(c.pitch) == pytest.approx(89.0)
    assert np.isfinite(c.camera().view_matrix()).all()


def test_orbit_keeps_the_target_and_distance_and_wheel_zooms():
    c = CameraController(Camera(position=(0.0, 0.0, 6.0)), orbit=True)
    c.update(0.0, MoveInput(look=(100.0, 40.0)))
    assert np.allclose(c.target, (0.0, 0.0, 0.0), atol=1e-9)
    assert np.linalg.norm(c.position) == pytest.approx(6.0)
    c.update(0.0, MoveInput(wheel=1.0))
    assert np.linalg.norm(c.position) == pytest.approx(5.4)


def test_reset_returns_home_and_other_up_axes_work():
    home = Camera(position=(0.0, -6.0, 0.0), target=(0.0, 0.0, 0.0), up=(0.0, 0.0, 1.0))
    c = CameraController(home)
    assert np.allclose(c.forward, (0.0, 1.0, 0.0))
    c.update(1.0, MoveInput(forward=1.0, look=(50.0, 20.0)))
    c.reset()
    cam = c.camera()
    assert np.allclose(cam.position, home.position) and np.allclose(cam.target, home.target, atol=1e-9)
    c.update(1.0, MoveInput(up=1.0))
    assert np.allclose(c.position, (0.0, -6.0, 3.0))  # E moves along the view's up (+z here), 3 units/s


# -- uniform widgets -------------------------------------------------------------------------


@pytest.mark.parametrize("name, type_name, kind, components", [
    ("strength", "float", "slider_float", 1),
    ("count", "int", "slider_int", 1),
    ("enabled", "bool", "checkbox", 1),
    ("offset", "vec2", "drag_float", 2),
    ("direction", "vec3", "drag_float", 3),
    ("tint_colour", "vec3", "colour", 3),
    ("baseColor", "vec4", "colour", 4),
    ("plane", "vec4", "drag_float", 4),
    ("cells", "ivec2", "drag_int", 2),
    ("custom_matrix", "mat4", "matrix", 1),
    ("noise_texture", "sampler2D", "sampler", 1),
])
def test_widget_by_glsl_type(name, type_name, kind, components):
    spec = widget_for(name, type_name)
    assert spec is not None and (spec.kind, spec.components) == (kind, components)


@pytest.mark.parametrize("name", ["vertex_model_to_world", "light_position", "camera_position", "diffuse_colour",
                                  "shininess_value", "ambient", "has_diffuse_texture", "use_normal_mapping"])
def test_renderer_set_uniforms_get_no_widget(name):
    assert widget_for(name, "vec3") is None


def test_arrays_are_read_only():
    assert widget_for("weights", "float", 4).kind == "readonly"


def test_slider_ranges_and_initial_values():
    assert slider_range("slider_float", 0.5) == (0.0, 1.0)
    assert slider_range("slider_float", 3.0) == (0.0, 6.0)
    assert slider_range("slider_float", -2.0) == (-4.0, 1.0)
    assert slider_range("slider_int", 4) == (0.0, 10.0)
    assert initial_value(widget_for("v", "vec3"), (1, 2, 3)) == [1.0, 2.0, 3.0]
    assert initial_value(widget_for("on", "bool"), 1) is True


def test_widget_values_survive_a_reload_while_name_and_type_stay():
    node = Node(name="n", shape=ShapeSpec("sphere"))
    widgets = UniformWidgets()
    spec = widget_for("strength", "float")
    widgets.set(node, "strength", spec, 0.25)
    widgets.set(node, "tint_colour", widget_for("tint_colour", "vec3"), [1.0, 0.5, 0.0])
    assert node.uniforms == {"strength": 0.25, "tint_colour": (1.0, 0.5, 0.0)}
    # Same types after a recompile: kept. A uniform the driver stripped: kept too.
    assert widgets.reconcile(node, {"strength": ("float", 1)}) == []
    assert node.uniforms["tint_colour"] == (1.0, 0.5, 0.0)
    # strength became a vec3: its old value would not fit, so it is dropped.
    assert widgets.reconcile(node, {"strength": ("vec3", 1), "tint_colour": ("vec3", 1)}) == ["strength"]
    assert "strength" not in node.uniforms and node.uniforms["tint_colour"] == (1.0, 0.5, 0.0)


# -- log ------------------------------------------------------------------------------------


def test_log_keeps_everything_mirrors_to_stderr_and_filters():
    stream = io.StringIO()
    log = LogBuffer(stream)
    text = "a.frag:7:10: error: `x' undeclared\n    vec3 n = x;\n             ^"
    log.add("error", text)
    for i in range(2000):
        log.add("info", f"message {i}")
    assert len(log.entries) == 2001  # never truncated
    assert stream.getvalue().startswith(text + "\n")
    assert [e.text for e in log.visible("undeclared")] == [text]
    assert len(log.visible(severities=["error"])) == 1
    assert log.counts() == {"error": 1, "warning": 0, "info": 2000}
    assert log.as_text(log.visible("message 1999")) == "message 1999"
    log.clear()
    assert log.entries == []


def test_line_severity_colours_message_lines_only():
    assert line_severity("a.frag:7:10: error: x") == "error"
    assert line_severity("/p/b.vert:3: warning: unused") == "warning"
    assert line_severity("error: linking failed") == "error"
    assert line_severity("    vec3 n = x;") is None


# -- file watcher ----------------------------------------------------------------------------


def _wait(watcher, timeout: float = 30.0) -> set[Path]:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        got = watcher.poll()
        if got:
            return got
        time.sleep(0.02)
    return set()


def test_watcher_sees_writes_renames_and_recreation(tmp_path):
    from shaderlab.app._watcher import FileWatcher

    a, other = tmp_path / "a.frag", tmp_path / "other.txt"
    a.write_text("1")
    # A debounce long enough that a burst of ten writes stays one burst on a busy machine.
    watcher = FileWatcher(debounce=0.3)
    try:
        watcher.watch([a])
        other.write_text("not watched")
        time.sleep(0.2)
        assert watcher.poll() == set()
        a.write_text("2")  # in place
        assert _wait(watcher) == {a.resolve()}
        swap = tmp_path / ".a.frag.tmp"  # write a new file, rename it over (vim, VS Code)
        swap.write_text("3")
        swap.replace(a)
        assert _wait(watcher) == {a.resolve()}
        a.unlink()  # deleted, then recreated
        time.sleep(0.1)
        a.write_text("4")
        assert a.resolve() in _wait(watcher)
        # A burst of writes is reported once, after it goes quiet.
        for i in range(10):
            a.write_text(str(i))
        assert _wait(watcher) == {a.resolve()}
        time.sleep(0.6)  # two debounce periods: a second report of the burst would be out by now
        assert watcher.poll() == set()
    finally:
        watcher.stop()


# -- the Log's messages and the editor (issue 10) ----------------------------------------------


def test_log_messages_split_at_each_located_line_and_name_their_place():
    from shaderlab.app._log import line_location, split_messages

    text = ("program 'mine' failed to compile:\n"
            "/p/inc.glsl:2:48: error: syntax error, unexpected '}'\n"
            "    vec3 base_colour() { return vec3(0.1) }\n"
            "                                               ^\n"
            "/p/mine.frag:9:5: error: 'base_colour' undeclared\n"
            "(program 'mine' keeps drawing its last good version)")
    blocks = split_messages(text)
    assert [b[0] for b in blocks] == ["program 'mine' failed to compile:", "/p/inc.glsl:2:48: error: syntax error, unexpected '}'",
                                      "/p/mine.frag:9:5: error: 'base_colour' undeclared"]
    assert len(blocks[1]) == 3 and blocks[2][-1].startswith("(program")
    assert line_location(blocks[1][0]) == ("/p/inc.glsl", 2)
    assert line_location("/p/scene.toml:12: node 'ball': cull: must be one of none, back, front") == ("/p/scene.toml", 12)
    assert line_location("OpenGL: llvmpipe 4.5") is None and line_location("    source line") is None


def test_scene_file_errors_show_red_like_shader_errors():
    from shaderlab.app._log import message_severity

    assert message_severity("/p/scene.toml:12: node 'ball': cull: must be one of none, back, front", "error") == "error"
    assert message_severity("/p/a.frag:3:1: warning: unused", "error") == "warning"
    assert message_severity("    float x = 1;", "info") == "info"


def test_log_groups_follow_compiles():
    log = LogBuffer(io.StringIO())
    log.add("info", "OpenGL")
    g = log.begin_group("reload: mine")
    log.add("error", "x:1: error: y")
    assert [e.group for e in log.entries] == [0, g] and log.groups[g].title == "reload: mine"
    log.clear()
    log.add("info", "after")
    assert log.entries[0].group == 0 and len(log.groups) == 1


def test_editor_command_from_the_config_visual_or_editor(tmp_path: Path):
    from shaderlab.app._editor import editor_command, read_editor_setting

    assert editor_command("/p/a.frag", 7, {"VISUAL": "gvim -f", "EDITOR": "nano"}) == ["gvim", "-f", "+7", "/p/a.frag"]
    assert editor_command("/p/a.frag", 7, {"EDITOR": "nano"}) == ["nano", "+7", "/p/a.frag"]
    assert editor_command("/p/a b.frag", 7, {"EDITOR": "nano"}, "code -g {file}:{line}") == ["code", "-g", "/p/a b.frag:7"]
    assert editor_command("/p/a.frag", 7, {}) is None
    config = tmp_path / "config.toml"
    assert read_editor_setting(config) == (None, None)
    config.write_text('editor = "subl {file}:{line}"\n')
    assert read_editor_setting(config) == ("subl {file}:{line}", None)
    config.write_text('editor = "subl"\n')
    setting, problem = read_editor_setting(config)
    assert setting is None and "config.toml: editor must be a command with {file}" in (problem or "")


# -- controls that mean what they show (issue 10) ------------------------------------------------


def test_material_controls_only_for_what_the_program_reads_and_textures_named():
    from shaderlab.app._uniform_widgets import material_controls, sampler_binding

    phong = {"ambient_colour": "vec3", "diffuse_colour": "vec3", "specular_colour": "vec3",
             "shininess_value": "float", "diffuse_texture": "sampler2D", "has_diffuse_texture": "int"}
    assert material_controls(phong, {}) == {"ambient": None, "diffuse": None, "specular": None, "shininess": None}
    assert material_controls(phong, {"diffuse_texture": "brick"})["diffuse"] == "brick"
    # A texture bound to a sampler the program does not have overrides nothing.
    assert material_controls({"diffuse_colour": "vec3"}, {"diffuse_texture": "brick"}) == {"diffuse": None}
    assert material_controls({"vertex_model_to_world": "mat4"}, {"diffuse_texture": "brick"}) == {}
    # LearnOpenGL's material struct: material.diffuse is a sampler bound through its alias.
    learn = {"material.diffuse": "sampler2D", "material.specular": "sampler2D", "material.shininess": "float"}
    assert sampler_binding("material.diffuse", {"diffuse_texture": "wood"}) == ("diffuse_texture", "wood")
    assert material_controls(learn, {"diffuse_texture": "wood"}) == {"shininess": None}
    assert sampler_binding("detail", {"pattern": "x"}) is None


# -- seeing what a shader sees (issue 10) -------------------------------------------------------


def test_overlay_segments_light_marker_basis_edges_and_depth():
    from shaderlab.app._overlays import basis_segments, edge_segments, light_marker, linear_depth
    from shaderlab.geometry import quad, sphere

    segs, colours = light_marker((1.0, 2.0, 3.0), 0.5)
    assert segs.shape == (3 + 8 + 4, 2, 3) and colours.shape == (15, 3)
    assert np.allclose(segs[:3].mean(axis=1), (1.0, 2.0, 3.0))  # the three axes cross at the light
    assert np.allclose(np.abs(segs - (1.0, 2.0, 3.0)).max(), 0.5)
    # A quad's two triangles have five distinct edges.
    assert len(edge_segments(quad(), np.eye(4))[0]) == 5
    # On a unit sphere moved to x = 5, every normal segment points away from the centre.
    world = np.eye(4)
    world[:3, 3] = (5.0, 0.0, 0.0)
    mesh = sphere(radius=1.0, longitude_splits=12, latitude_splits=6)
    segs, colours = basis_segments(mesh, world, 0.1)
    n = len(segs) // 3
    normals = segs[2 * n:]
    assert np.allclose(np.linalg.norm(normals[:, 1] - normals[:, 0], axis=1), 0.1, atol=1e-5)
    outward = (normals[:, 1] - normals[:, 0]) @ np.eye(3)
    radial = normals[:, 0] - (5.0, 0.0, 0.0)
    assert ((outward * radial).sum(axis=1) > 0).all()
    assert np.allclose(colours[:n], (1.0, 0.2, 0.2)) and np.allclose(colours[2 * n:], (0.3, 0.5, 1.0))
    cam = Camera(near=0.5, far=100.0)
    assert linear_depth(0.0, cam) == pytest.approx(0.5) and linear_depth(1.0, cam) == pytest.approx(100.0)


def test_watcher_holds_a_truncated_file_until_it_is_written(tmp_path):
    from shaderlab.app._watcher import FileWatcher

    a = tmp_path / "a.frag"
    a.write_text("1")
    # A settle time far longer than the test: the write below must come inside it on a busy machine.
    watcher = FileWatcher(debounce=0.05, settle=600.0)
    try:
        watcher.watch([a])
        a.write_text("")  # an editor's save, step one: truncate
        deadline = time.monotonic() + 30.0
        while a.resolve() not in watcher.held():
            assert watcher.poll() == set(), "the truncated, still empty file was reported"
            assert time.monotonic() < deadline, "the watcher never saw the truncated file"
            time.sleep(0.02)
        a.write_text("void main() {}\n")  # step two: the content
        assert _wait(watcher) == {a.resolve()}
        assert watcher.held() == set()
        # A file that really is left empty is reported, once it has stayed so for the settle time.
        watcher.settle = 0.2
        a.write_text("")
        started = time.monotonic()
        assert _wait(watcher) == {a.resolve()}
        assert time.monotonic() - started >= 0.2
    finally:
        watcher.stop()


# -- layout, tooltip, time range and drag fields (issue 19) ------------------------------------


def test_share_gives_the_first_panel_what_it_needs_and_keeps_a_floor_for_the_second():
    from shaderlab.app._layout import share

    assert share(700.0, 420.0, 60.0, 110.0) == (420.0, 280.0)  # room for both: the rest below
    assert share(500.0, 420.0, 300.0, 110.0) == (390.0, 110.0)  # too little: the second keeps its floor
    assert share(500.0, 420.0, 60.0, 110.0) == (420.0, 80.0)  # a floor no more than it needs
    assert share(100.0, 420.0, 0.0, 0.0) == (99.0, 1.0)  # both at least one pixel


def test_a_tooltip_lies_inside_the_view_and_off_the_help():
    from shaderlab.app._panels import tooltip_place

    view = (100.0, 0.0, 900.0, 600.0)
    assert tooltip_place((200.0, 100.0), (300.0, 80.0), view, []) == (216.0, 116.0)  # below right
    assert tooltip_place((880.0, 590.0), (300.0, 80.0), view, []) == (564.0, 494.0)  # flipped into the view
    help_rect = (150.0, 40.0, 850.0, 320.0)
    at = tooltip_place((130.0, 140.0), (300.0, 80.0), view, [help_rect])
    assert at is not None
    x, y = at
    assert view[0] <= x and x + 300 <= view[2] and view[1] <= y and y + 80 <= view[3]
    assert y >= help_rect[3] or y + 80 <= help_rect[1] or x >= help_rect[2] or x + 300 <= help_rect[0]
    # Nowhere to go in the view that covers nothing: no tooltip rather than one over the help.
    assert tooltip_place((130.0, 140.0), (300.0, 80.0), (100.0, 0.0, 900.0, 360.0), [help_rect]) is None


def test_the_scrub_range_grows_in_steps_and_never_shrinks_while_time_runs():
    from shaderlab.app._time_panel import SCRUB_STEP, scrub_range

    assert scrub_range(0.0) == SCRUB_STEP == 60.0
    assert scrub_range(445.0, 60.0) == 480.0
    end = 480.0
    for t in (446.0, 470.0, 17.0, 479.9):  # running on, or scrubbed back: the end stays
        end = scrub_range(t, end)
        assert end == 480.0
    assert scrub_range(480.5, end) == 540.0


def test_a_float_drag_field_steps_by_the_value_size():
    from shaderlab.app._uniform_widgets import drag_speed

    assert drag_speed(0.0) == drag_speed(0.5) == 0.005  # 0..1 in 200 pixels
    assert drag_speed(-100.0) == pytest.approx(0.5)
    assert drag_speed(float("nan")) == 0.005

"""Paths that run where students are (macOS, Windows), simulated on Linux: the headless context
chosen per platform in one place, Windows-style paths in scene files, CRLF and BOM sources,
folders with spaces, Cmd as well as Ctrl."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from shaderlab.errors import ContextError, SceneError
from shaderlab.gl import _context
from shaderlab.gl._context import BACKEND_ENV, create_headless_context, headless_backend, install_hint
from shaderlab.scene._paths import scene_path

# -- headless context selection --------------------------------------------------------------------


@pytest.mark.parametrize(("platform", "backend"), [("linux", "egl"), ("freebsd14", "egl"),
                                                   ("darwin", "native"), ("win32", "native")])
def test_each_platform_gets_its_headless_backend(platform, backend):
    assert headless_backend(platform, environ={}) == backend


def test_the_environment_overrides_the_backend():
    assert headless_backend("linux", environ={BACKEND_ENV: "native"}) == "native"
    assert headless_backend("darwin", environ={BACKEND_ENV: "EGL"}) == "egl"
    with pytest.raises(ContextError, match=rf"{BACKEND_ENV}='wgl' is not a headless backend; use one of: egl, native"):
        headless_backend("linux", environ={BACKEND_ENV: "wgl"})


class _Calls:
    def __init__(self) -> None:
        self.kwargs: list[dict] = []

    def __call__(self, **kwargs):
        self.kwargs.append(kwargs)
        raise Exception("no pixel format")


@pytest.mark.parametrize(("platform", "label", "hint"), [
    ("darwin", "CGL", "macOS has OpenGL 4.1 built in"),
    ("win32", "WGL", "Install your GPU vendor's driver with OpenGL 4.1"),
])
def test_macos_and_windows_use_the_platform_context_and_say_what_to_do(monkeypatch, platform, label, hint):
    import moderngl

    calls = _Calls()
    monkeypatch.setattr(moderngl, "create_context", calls)
    monkeypatch.setattr(sys, "platform", platform)
    monkeypatch.delenv(BACKEND_ENV, raising=False)
    with pytest.raises(ContextError) as info:
        create_headless_context()
    assert calls.kwargs == [{"standalone": True, "require": 410}]  # no backend: moderngl's platform one
    text = str(info.value)
    assert f"through {label}: no pixel format" in text and hint in text and "apt-get" not in text


def test_linux_uses_egl_and_the_override_glx(monkeypatch):
    import moderngl

    calls = _Calls()
    monkeypatch.setattr(moderngl, "create_context", calls)
    monkeypatch.setattr(sys, "platform", "linux")
    monkeypatch.delenv(BACKEND_ENV, raising=False)
    with pytest.raises(ContextError, match="through EGL: no pixel format.*libegl-mesa0"):
        create_headless_context()
    monkeypatch.setenv(BACKEND_ENV, "native")
    with pytest.raises(ContextError, match="through GLX: no pixel format.*needs a display"):
        create_headless_context()
    # The libraries by soname where they load (see the next test), else glcontext's own search.
    libraries = _context._egl_libraries()
    assert calls.kwargs == [{"standalone": True, "backend": "egl", "require": 410, **libraries},
                            {"standalone": True, "require": 410}]


def test_egl_libraries_are_named_where_both_load_and_left_to_glcontext_where_not(monkeypatch):
    import ctypes

    monkeypatch.setattr(sys, "platform", "linux")
    loaded: list[str] = []
    monkeypatch.setattr(ctypes, "CDLL", lambda name: loaded.append(name))
    # glvnd's libOpenGL (GL without GLX: no libX11 in a headless process) where it is.
    assert _context._egl_libraries() == {"libegl": "libEGL.so.1", "libgl": "libOpenGL.so.0"}
    assert loaded == ["libEGL.so.1", "libOpenGL.so.0"]

    def no_opengl(name: str) -> None:
        if name == "libOpenGL.so.0":
            raise OSError(f"{name}: cannot open shared object file")

    monkeypatch.setattr(ctypes, "CDLL", no_opengl)
    assert _context._egl_libraries() == {"libegl": "libEGL.so.1", "libgl": "libGL.so.1"}

    def missing(name: str) -> None:
        raise OSError(f"{name}: cannot open shared object file")

    monkeypatch.setattr(ctypes, "CDLL", missing)
    assert _context._egl_libraries() == {}  # glcontext searches (ctypes.util.find_library) as before
    monkeypatch.setattr(sys, "platform", "darwin")
    assert _context._egl_libraries() == {}


def test_install_hints_differ_per_platform():
    hints = {install_hint("egl", p) for p in ("linux", "darwin", "win32")}
    assert len(hints) == 3
    assert _context._platform_name("win32") == "windows" and _context._platform_name("darwin") == "macos"


# -- compile warnings through the context's own loader ----------------------------------------------


def test_warnings_need_no_window_system_library():
    from shaderlab.gl._infolog import build_logs, context_loader

    class NoLoader:
        mglo = object()

    assert context_loader(NoLoader()) is None
    assert build_logs(NoLoader(), [("vertex", "void main() {}")]) is None
    source = Path(__file__).resolve().parent.parent / "src" / "shaderlab" / "gl" / "_infolog.py"
    text = source.read_text()
    assert "CDLL" not in text  # no library loaded by hand: the context's loader is the one route


# -- paths in scene files ----------------------------------------------------------------------------


def test_backslashes_separate_folders_on_every_system():
    assert scene_path("shaders\\phong.frag", "linux") == Path("shaders/phong.frag")
    assert scene_path("..\\assets\\my textures\\a.png", "darwin") == Path("../assets/my textures/a.png")
    assert scene_path("plain/a b.png", "linux") == Path("plain/a b.png")


@pytest.mark.parametrize("value", ["C:\\Users\\ana\\phong.frag", "d:/course/a.png", "\\\\server\\share\\a.png"])
def test_a_windows_drive_path_is_refused_elsewhere_with_the_fix(value):
    with pytest.raises(ValueError, match="Windows drive or network path.*relative to the scene file"):
        scene_path(value, "linux")
    assert str(scene_path(value, "win32")) == value


SCENE = """\
name = "portable"
[render]
size = [48, 48]
[programs.mine]
vertex = "{vert}"
fragment = "{frag}"
[[nodes]]
name = "ball"
shape = {{ type = "sphere", radius = 1.5 }}
program = "mine"
"""
VERT = """#version 410
layout (location = 0) in vec3 vertex;
uniform mat4 vertex_model_to_world;
uniform mat4 vertex_world_to_clip;
void main() { gl_Position = vertex_world_to_clip * vertex_model_to_world * vec4(vertex, 1.0); }
"""
FRAG = """#version 410
out vec4 colour;
void main() { colour = vec4(0.2, 0.6, 0.9, 1.0); }
"""


def _folder(root: Path, *, crlf: bool, bom: bool) -> Path:
    folder = root / "my scenes" / "week 1"
    (folder / "shader files").mkdir(parents=True)

    def write(path: Path, text: str) -> None:
        data = text.replace("\n", "\r\n") if crlf else text
        path.write_bytes((b"\xef\xbb\xbf" if bom else b"") + data.encode())

    write(folder / "shader files" / "mine.vert", VERT)
    write(folder / "shader files" / "mine.frag", FRAG)
    write(folder / "scene.toml", SCENE.format(vert="shader files\\\\mine.vert", frag="shader files\\\\mine.frag"))
    return folder


def test_a_windows_written_scene_folder_loads(tmp_path):
    from shaderlab.scene import load_scene

    folder = _folder(tmp_path, crlf=True, bom=True)
    scene = load_scene(folder / "scene.toml")
    assert scene.programs["mine"].vertex == (folder / "shader files" / "mine.vert").resolve()


def test_a_drive_path_in_a_scene_file_names_the_line(tmp_path):
    from shaderlab.scene import load_scene

    (tmp_path / "scene.toml").write_text(SCENE.format(vert="C:\\\\course\\\\mine.vert", frag="mine.frag"))
    with pytest.raises(SceneError) as info:
        load_scene(tmp_path / "scene.toml")
    text = str(info.value)
    assert f"{(tmp_path / 'scene.toml').resolve()}:5:" in text and "Windows drive" in text


@pytest.mark.gpu
def test_crlf_bom_sources_in_folders_with_spaces_render_as_plain_ones(tmp_path, capsys):
    from PIL import Image

    from shaderlab.cli import main

    pictures = []
    for crlf, bom in ((False, False), (True, True)):
        folder = _folder(tmp_path / f"{crlf}{bom}", crlf=crlf, bom=bom)
        out = folder / "out dir" / "a picture.png"
        assert main(["render", str(folder / "scene.toml"), "-o", str(out)]) == 0, capsys.readouterr().err
        pictures.append(np.asarray(Image.open(out).convert("RGB")))
    assert (pictures[0] == pictures[1]).all()
    assert tuple(pictures[1][24, 24]) == (51, 153, 230)  # the ball's colour: the shaders compiled


def test_cmd_is_a_shortcut_key_on_macos_only():
    pytest.importorskip("glfw")
    pytest.importorskip("imgui_bundle")
    import glfw

    from shaderlab.app._window import is_command

    assert is_command(glfw.MOD_CONTROL, "linux") and is_command(glfw.MOD_CONTROL, "darwin")
    assert is_command(glfw.MOD_SUPER, "darwin") and not is_command(glfw.MOD_SUPER, "linux")
    assert not is_command(glfw.MOD_SHIFT, "darwin") and not is_command(glfw.MOD_SUPER, "win32")


# -- the window on macOS, and Retina displays (simulated) -----------------------------------------


def test_macos_gets_a_forward_compatible_core_context_and_a_retina_framebuffer():
    pytest.importorskip("glfw")
    from shaderlab.app._window import context_hints

    mac = dict(context_hints("darwin"))
    assert (mac["CONTEXT_VERSION_MAJOR"], mac["CONTEXT_VERSION_MINOR"], mac["OPENGL_PROFILE"]) == (
        4, 1, "OPENGL_CORE_PROFILE")
    assert mac["OPENGL_FORWARD_COMPAT"] is True and mac["COCOA_RETINA_FRAMEBUFFER"] is True
    for platform in ("linux", "win32"):
        hints = dict(context_hints(platform))
        assert "OPENGL_FORWARD_COMPAT" not in hints and hints["OPENGL_PROFILE"] == "OPENGL_CORE_PROFILE"


def test_a_retina_view_draws_twice_the_pixels_and_maps_the_cursor_into_them():
    pytest.importorskip("imgui_bundle")
    from shaderlab.app._layout import view_region

    # A view at (250, 0) of 640 x 360 window units, on a display with 2 framebuffer pixels a unit.
    retina = view_region((250.0, 0.0), (640.0, 360.0), (2.0, 2.0))
    assert (retina.x, retina.y, retina.size) == (500, 0, (1280, 720))
    plain = view_region((250.0, 0.0), (640.0, 360.0), (1.0, 1.0))
    assert plain.size == (640, 360)
    # The cursor is in window units: the view's centre is the centre pixel either way.
    assert retina.pixel((570.0, 180.0), (2.0, 2.0)) == (640.0, 360.0)
    assert plain.pixel((570.0, 180.0), (1.0, 1.0)) == (320.0, 180.0)
    assert view_region((0.0, 0.0), (10.0, 10.0), (0.0, 0.0)).size == (10, 10)  # an unknown scale is 1


# -- paths typed on the command line -----------------------------------------------------------------


@pytest.mark.gpu  # check compiles the scene's programs
def test_windows_separators_on_the_command_line_work_and_drive_paths_are_clear_errors(tmp_path, monkeypatch):
    from shaderlab.cli import main
    from shaderlab.scene._paths import command_line_path

    monkeypatch.chdir(tmp_path)
    (tmp_path / "my course").mkdir()
    scene = tmp_path / "my course" / "scene.toml"
    scene.write_text('[[nodes]]\nname = "a"\nshape = { type = "sphere" }\n')
    assert command_line_path("my course\\scene.toml", "linux") == "my course/scene.toml"
    assert command_line_path("my course\\scene.toml", "win32") == "my course\\scene.toml"  # Windows reads it natively
    assert main(["check", "my course\\scene.toml"]) == 0
    with pytest.raises(ValueError, match="Windows drive or network path"):
        command_line_path("C:\\Users\\me\\scene.toml", "linux")
    assert main(["render", "D:\\course\\scene.toml"]) == 1

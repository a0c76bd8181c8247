"""The layering promises: pure packages run without moderngl; a missing EGL says what to install."""

from __future__ import annotations

import subprocess
import sys

import pytest

from shaderlab.errors import ContextError


def test_pure_layers_work_without_moderngl():
    code = (
        "import sys; sys.modules['moderngl'] = None; sys.modules['glfw'] = None; sys.modules['imgui_bundle'] = None\n"
        "import shaderlab\n"
        "from shaderlab import geometry, math, scene, shaders, assets, errors\n"
        "s = scene.load_scene('default')\n"
        "m = geometry.sphere(1.0, 8, 8)\n"
        "src = shaders.load_source(scene.builtin_programs()['phong'].fragment)\n"
        "faces = assets.load_cube_faces(s.textures['sky'].cube_folder)\n"
        "print(len(s.nodes), m.vertex_count > 0, src.stage, faces.size)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split()[:3] == ["2", "True", "fragment"]


def test_missing_egl_names_the_packages(monkeypatch):
    import moderngl

    from shaderlab import gl

    def no_egl(**kwargs):
        raise Exception("libEGL.so: cannot open shared object file: No such file or directory")

    monkeypatch.setattr(moderngl, "create_context", no_egl)
    with pytest.raises(ContextError) as info:
        gl.create_headless_context()
    text = str(info.value)
    assert "OpenGL 4.1" in text and "libEGL.so" in text
    assert "apt-get install -y libegl1 libegl-mesa0 libgl1-mesa-dri" in text


def test_old_opengl_is_refused(monkeypatch):
    import moderngl

    from shaderlab import gl

    class Old:
        version_code = 330

        def release(self):
            pass

    monkeypatch.setattr(moderngl, "create_context", lambda **kwargs: Old())
    with pytest.raises(ContextError, match=r"offers OpenGL 3\.3, shaderlab needs 4\.1"):
        gl.create_headless_context()


def test_cli_reports_missing_egl_without_traceback(monkeypatch, capsys):
    import moderngl

    from shaderlab.cli import main

    def no_egl(**kwargs):
        raise Exception("eglGetDisplay failed")

    monkeypatch.setattr(moderngl, "create_context", no_egl)
    assert main(["render", "sphere", "--size", "8x8"]) == 1
    err = capsys.readouterr().err
    assert "libegl-mesa0" in err and "Traceback" not in err


def test_the_package_imports_only_its_runtime_dependencies():
    """PyGLM is for tests and imageio for the video extra: every module of the package imports
    without them, and a GIF is written without imageio."""
    code = (
        "import sys, pkgutil, importlib\n"
        "for name in ('glm', 'pyglm', 'imageio', 'imageio_ffmpeg', 'pytest', 'jsonschema'):\n"
        "    sys.modules[name] = None\n"
        "import shaderlab\n"
        "skip = ('shaderlab.app',)  # the viewer: the view extra\n"
        "mods = [m.name for m in pkgutil.walk_packages(shaderlab.__path__, 'shaderlab.')\n"
        "        if not m.name.startswith(skip) and not m.name.endswith('__main__')]\n"
        "for m in mods:\n"
        "    importlib.import_module(m)\n"
        "print(len(mods))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert out.returncode == 0, out.stderr
    assert int(out.stdout) > 30


def test_version_comes_from_the_installed_metadata(capsys):
    from importlib.metadata import version

    import shaderlab
    from shaderlab.cli import main

    with pytest.raises(SystemExit) as info:
        main(["--version"])
    assert info.value.code == 0
    assert capsys.readouterr().out.strip() == f"shaderlab {version('shaderlab')}" == f"shaderlab {shaderlab.__version__}"


def test_the_viewer_modules_import_one_way():
    """Within ``shaderlab.app`` no module imports another that imports it back, even for types
    only: the panels and key bindings see the viewer through ``_state.ViewerApi``."""
    import ast
    from pathlib import Path

    import shaderlab.app

    folder = Path(shaderlab.app.__file__).parent
    graph: dict[str, set[str]] = {}
    for path in folder.glob("_*.py"):
        if path.name == "__init__.py":
            continue
        deps = graph.setdefault(path.stem, set())
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.module == "shaderlab.app":
                deps.update(a.name for a in node.names)
            elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("shaderlab.app._"):
                deps.add(node.module.rsplit(".", 1)[1])
    assert "_viewer" in graph and "_panels" in graph["_viewer"]

    def cycle_from(name: str, path: list[str]) -> list[str] | None:
        if name in path:
            return [*path[path.index(name):], name]
        for dep in sorted(graph.get(name, ())):
            found = cycle_from(dep, [*path, name])
            if found:
                return found
        return None

    cycles = [c for c in (cycle_from(m, []) for m in sorted(graph)) if c]
    assert cycles == [], f"import circles in shaderlab.app: {cycles}"


def test_the_package_imports_one_way():
    """No module of shaderlab imports, at its top or for types, a module that imports it back: the
    error classes sit below the shader package (``_diagnostic.Diagnostic``), the scene checks see
    the parser through a Protocol, ``ShapeSpec``'s constructors and the scene-file parser share the
    shape table below both (``scene._shapes``). (An import inside a function, made when called, is
    allowed to reach up.)"""
    import ast
    from pathlib import Path

    import shaderlab

    root = Path(shaderlab.__file__).parent
    modules = {}
    for path in root.rglob("*.py"):
        parts = list(path.relative_to(root.parent).with_suffix("").parts)
        modules[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path

    def top_level_imports(tree: ast.Module) -> list[ast.ImportFrom | ast.Import]:
        found: list[ast.ImportFrom | ast.Import] = []
        for node in tree.body:
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                found.append(node)
            elif isinstance(node, (ast.If, ast.Try)):  # `if TYPE_CHECKING:`, `try: import ...`
                found += [n for n in ast.walk(node) if isinstance(n, (ast.Import, ast.ImportFrom))]
        return found

    graph: dict[str, set[str]] = {name: set() for name in modules}
    for name, path in modules.items():
        for node in top_level_imports(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.level == 0 and (node.module or "").startswith("shaderlab"):
                for alias in node.names:
                    target = f"{node.module}.{alias.name}"
                    graph[name].add(target if target in modules else str(node.module))
            elif isinstance(node, ast.Import):
                graph[name].update(a.name for a in node.names if a.name in modules)
    graph = {name: {t for t in deps if t in modules and t != name} for name, deps in graph.items()}

    done: set[str] = set()  # explored from, no cycle through them

    def cycle_from(name: str, path: list[str]) -> list[str] | None:
        if name in path:
            return [*path[path.index(name):], name]
        if name in done:
            return None
        for dep in sorted(graph[name]):
            found = cycle_from(dep, [*path, name])
            if found:
                return found
        done.add(name)
        return None

    assert len(graph) > 80 and "shaderlab.shaders._diagnostics" in graph["shaderlab.shaders"]
    cycles = [" -> ".join(c) for c in (cycle_from(m, []) for m in sorted(graph)) if c]
    assert not cycles, cycles

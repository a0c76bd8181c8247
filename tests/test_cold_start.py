"""Commands that draw nothing load nothing heavy: `list` and `--help` import neither numpy nor Pillow."""

from __future__ import annotations

import subprocess
import sys

import pytest


@pytest.mark.parametrize("args", [["list"], ["--help"], ["render", "--help"]])
def test_command_imports_neither_numpy_nor_pillow(args):
    code = ("import sys, runpy\n"
            f"sys.argv = ['shaderlab', *{args!r}]\n"
            "try:\n    runpy.run_module('shaderlab', run_name='__main__')\nexcept SystemExit as exc:\n"
            "    assert exc.code in (0, None), exc.code\n"
            "print('HEAVY', sorted(m for m in ('numpy', 'PIL', 'moderngl') if m in sys.modules))\n")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert run.stdout.splitlines()[-1] == "HEAVY []"
    if args == ["list"]:
        assert "programs: " in run.stdout and "diffuse" in run.stdout and "builtin:cubemaps/sky" in run.stdout


def test_lazy_package_names_still_import():
    from shaderlab import assets, scene

    assert callable(assets.load_image) and callable(scene.load_scene) and scene.Node.__name__ == "Node"
    with pytest.raises(AttributeError):
        scene.no_such_name  # noqa: B018
    with pytest.raises(AttributeError):
        assets.no_such_name  # noqa: B018

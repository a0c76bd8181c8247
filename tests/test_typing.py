"""What a user's type checker sees of shaderlab: the real names and types, never Any.

The packages import their names lazily (PEP 562 ``__getattr__``) so ``import shaderlab`` stays
cheap; that ``__getattr__`` exists only at run time, so to ``mypy --strict`` a misspelt name is an
error, pixels are ``NDArray[np.uint8]`` and shape parameters have their types. One mypy run checks
a correct user script and scripts with known mistakes, each mistake marked ``# error: CODE`` on its
line; every file must get exactly the errors its marks name.
"""

from __future__ import annotations

import ast
import importlib
import re
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

CORRECT = '''
from pathlib import Path
from typing import assert_type

import numpy as np
from numpy.typing import NDArray

import shaderlab
from shaderlab import geometry
from shaderlab.assets import load_image
from shaderlab.compare import compare_images, diff_heatmap, load_rgb
from shaderlab.scene import Node, Scene, ShapeSpec


def main() -> None:
    scene = shaderlab.load_scene("default")
    assert_type(scene, Scene)
    pixels = shaderlab.render_image(scene, size=(64, 36))
    assert_type(pixels, NDArray[np.uint8])
    with shaderlab.Session() as session:
        result = session.render(scene, size=(64, 36), at=0.5)
        assert_type(result.pixels, NDArray[np.uint8])
        assert_type(result.size, tuple[int, int])
    assert_type(shaderlab.render_to_png(scene, "out.png", size=(64, 36)), Path)
    reference = load_rgb("reference.png")
    assert_type(reference, NDArray[np.uint8])
    assert_type(diff_heatmap(pixels, reference), NDArray[np.uint8])
    assert_type(compare_images(pixels, reference).passed, bool)
    assert_type(load_image("builtin:textures/brick_diffuse.png").pixels, NDArray[np.uint8])
    mesh = geometry.sphere(radius=1.5, longitude_splits=40, latitude_splits=40)
    assert_type(mesh, geometry.MeshData)
    assert_type(mesh.positions, NDArray[np.float32])
    assert_type(mesh.indices, NDArray[np.uint32])
    assert_type(geometry.torus(major_radius=1.0, minor_radius=0.25).vertex_count, int)
    scene.nodes.append(Node(name="ball", shape=ShapeSpec.mesh(mesh)))
    assert_type(shaderlab.__version__, str)
'''

MISSPELT = '''
import shaderlab
import shaderlab.app
from shaderlab.assets import load_imag  # error: attr-defined
from shaderlab.scene import load_scen  # error: attr-defined

shaderlab.load_scen("default")  # error: attr-defined
shaderlab.typo  # error: attr-defined
shaderlab.app.Viewr  # error: attr-defined
'''

WRONG_TYPES = '''
import numpy as np
from numpy.typing import NDArray

import shaderlab
from shaderlab.geometry import MeshData, quad, sphere

scene = shaderlab.load_scene("default")
shaderlab.render_image(scene, size="big")  # error: arg-type
sphere(radius="1")  # error: arg-type
quad(width_splits=1.5)  # error: arg-type
floats: NDArray[np.float32] = shaderlab.render_image(scene)  # error: assignment
triangle = np.zeros((3, 3), dtype=np.float32)
MeshData(positions=np.zeros((3, 3)), normals=triangle, texcoords=triangle,  # error: arg-type
         indices=np.zeros((1, 3), dtype=np.uint32))
'''

# As written to disk: line 1 is the first line of code.
SCRIPTS = {name: textwrap.dedent(text).lstrip("\n") for name, text in
           (("correct", CORRECT), ("misspelt", MISSPELT), ("wrong_types", WRONG_TYPES))}

_MARK = re.compile(r"# error: ([a-z-]+)$")
# mypy's line format: "file.py:12: error: Module has no attribute "typo"  [attr-defined]".
_ERROR = re.compile(r"^(?P<file>[^:]+\.py):(?P<line>\d+): error: (?P<message>.*)  \[(?P<code>[a-z-]+)\]$")


def _expected(text: str) -> list[tuple[int, str]]:
    return [(number, m.group(1)) for number, line in enumerate(text.splitlines(), 1)
            if (m := _MARK.search(line))]


def _run_mypy(tmp_path: Path) -> tuple[dict[str, list[tuple[int, str, str]]], str]:
    """mypy --strict over every script at once: each file's (line, code, message) errors, and the output."""
    folder = tmp_path / "user"
    folder.mkdir()
    for name, text in SCRIPTS.items():
        (folder / f"{name}.py").write_text(text, encoding="utf-8")
    # A config of our own, so no mypy setting of the repository or the user changes the verdict.
    config = tmp_path / "mypy.ini"
    config.write_text("[mypy]\nstrict = True\n", encoding="utf-8")
    run = subprocess.run(
        [sys.executable, "-m", "mypy", "--config-file", str(config), "--cache-dir", str(tmp_path / "cache"),
         "--no-error-summary", *sorted(f"{name}.py" for name in SCRIPTS)],
        cwd=folder, capture_output=True, text=True, timeout=240,
    )
    assert run.returncode in (0, 1), f"mypy did not run (status {run.returncode}):\n{run.stdout}{run.stderr}"
    found: dict[str, list[tuple[int, str, str]]] = {name: [] for name in SCRIPTS}
    for line in run.stdout.splitlines():
        if ": note: " in line:
            continue
        m = _ERROR.match(line)
        assert m is not None and m.group("file")[:-3] in found, f"unexpected mypy output: {line!r}\n{run.stdout}"
        found[m.group("file")[:-3]].append((int(m.group("line")), m.group("code"), m.group("message")))
    return found, run.stdout


@pytest.fixture(scope="module")
def mypy_errors(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict[str, list[tuple[int, str, str]]], str]:
    return _run_mypy(tmp_path_factory.mktemp("typing"))


def test_a_correct_script_passes_mypy_strict_with_pixels_typed_uint8(mypy_errors):
    found, output = mypy_errors
    assert _expected(SCRIPTS["correct"]) == []
    assert found["correct"] == [], output


@pytest.mark.parametrize("script", ["misspelt", "wrong_types"])
def test_each_mistake_is_a_mypy_error_at_its_line(mypy_errors, script):
    found, output = mypy_errors
    expected = _expected(SCRIPTS[script])
    assert len(expected) >= 4, "the script marks its mistakes"
    assert [(line, code) for line, code, _ in found[script]] == expected, output


def test_a_misspelt_name_is_named_with_the_right_one(mypy_errors):
    found, _ = mypy_errors
    messages = {line: message for line, _, message in found["misspelt"]}
    lines = SCRIPTS["misspelt"].splitlines()
    at = {name: next(i for i, text in enumerate(lines, 1) if name in text)
          for name in ("load_imag", "load_scen(", "typo", "Viewr")}
    assert 'has no attribute "load_imag"; maybe "load_image"?' in messages[at["load_imag"]]
    assert 'has no attribute "load_scen"; maybe "load_scene"?' in messages[at["load_scen("]]
    assert 'has no attribute "typo"' in messages[at["typo"]]
    assert 'has no attribute "Viewr"' in messages[at["Viewr"]]


# The packages whose names are imported on first use, and so are listed twice: once for the type
# checker (under `if TYPE_CHECKING:`), once for run time (a table or a function).
LAZY_PACKAGES = ["shaderlab", "shaderlab.scene", "shaderlab.assets", "shaderlab.app"]


def _public_names(package: str) -> tuple[dict[str, str], set[str]]:
    """The names the type checker sees under ``if TYPE_CHECKING:``, each with the module it is
    imported from (``""`` for a bare annotation such as ``__version__: str``), and the names bound
    at the top level outside it (imports, definitions, assignments)."""
    module = importlib.import_module(package)
    tree = ast.parse(Path(str(module.__file__)).read_text(encoding="utf-8"))
    declared: dict[str, str] = {}
    bound: set[str] = set()
    for node in tree.body:
        if isinstance(node, ast.If) and isinstance(node.test, ast.Name) and node.test.id == "TYPE_CHECKING":
            for inner in node.body:
                if isinstance(inner, ast.ImportFrom):
                    declared.update({alias.asname or alias.name: str(inner.module) for alias in inner.names})
                elif isinstance(inner, ast.AnnAssign) and isinstance(inner.target, ast.Name):
                    declared[inner.target.id] = ""
        elif isinstance(node, ast.ImportFrom | ast.Import):
            bound.update((alias.asname or alias.name).split(".")[0] for alias in node.names)
        elif isinstance(node, ast.FunctionDef | ast.ClassDef):
            bound.add(node.name)
        elif isinstance(node, ast.Assign | ast.AnnAssign):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            bound.update(t.id for t in targets if isinstance(t, ast.Name))
    return declared, bound


@pytest.mark.parametrize("package", LAZY_PACKAGES)
def test_what_the_type_checker_sees_is_what_run_time_gives(package):
    """Every public name is bound at import or declared for the type checker, and each declared
    one resolves at run time to the very object the declaration names: the two lists of a lazy
    package cannot drift apart unnoticed."""
    module = importlib.import_module(package)
    declared, bound = _public_names(package)
    assert declared, f"{package} declares its lazy names for the type checker"
    public = set(module.__all__)
    assert public - bound == set(declared), f"{package}: the lazy names in __all__ are not those declared"
    for name, source in declared.items():
        value = getattr(module, name)
        if source:
            assert value is getattr(importlib.import_module(source), name), f"{package}.{name}"
        else:
            assert isinstance(value, str) and value, f"{package}.{name}"
    with pytest.raises(AttributeError, match="has no attribute 'typo'"):
        module.typo  # noqa: B018

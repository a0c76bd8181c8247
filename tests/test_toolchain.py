"""The toolchain is reproducible and `make run` checks the system first.

constraints.txt must pin every package that make and CI install (a new dependency without a pin
would float with the registry again), and tools/check_system.py must tell the two EGL failures
apart and name an install command for the system it runs on.
"""

from __future__ import annotations

import importlib.util
import os
import re
import subprocess
import sys
import tomllib
from pathlib import Path
from types import ModuleType

import pytest

ROOT = Path(__file__).resolve().parent.parent


def _normal(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def _pins() -> dict[str, str]:
    pins: dict[str, str] = {}
    for number, line in enumerate((ROOT / "constraints.txt").read_text().splitlines(), 1):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        name, sep, version = line.partition("==")
        assert sep and re.fullmatch(r"[0-9][0-9A-Za-z.+!-]*", version), \
            f"constraints.txt:{number}: {line!r} is not an exact pin NAME==VERSION"
        pins[_normal(name)] = version
    return pins


def _requirement_name(requirement: str) -> str:
    match = re.match(r"[A-Za-z0-9][A-Za-z0-9._-]*", requirement)
    assert match, requirement
    return _normal(match.group(0))


def test_every_package_make_installs_is_pinned() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())
    wanted = set(map(_requirement_name, project["project"]["dependencies"]))
    for extra in ("view", "video"):  # what `make run` installs
        wanted |= set(map(_requirement_name, project["project"]["optional-dependencies"][extra]))
    for group in project["dependency-groups"].values():
        wanted |= {_requirement_name(r) for r in group if isinstance(r, str)}
    pins = _pins()
    assert wanted, "no requirements read from pyproject.toml"
    assert "pip" in pins, "constraints.txt must pin pip too (make installs it first)"
    missing = sorted(wanted - pins.keys())
    assert not missing, f"constraints.txt lacks exact pins for {missing}: add NAME==VERSION lines"


def test_makefile_installs_through_the_constraints() -> None:
    makefile = (ROOT / "Makefile").read_text()
    pip = re.search(r"^PIP := (.*)$", makefile, re.M)
    assert pip and "pip install" in pip.group(1) and "--constraint constraints.txt" in pip.group(1)
    recipes = [line.strip() for line in makefile.splitlines() if line.startswith("\t")]
    assert sum("$(PIP)" in line for line in recipes) >= 4, "the setup targets install through $(PIP)"
    # Only the scratch venvs that try other versions on purpose install around the pins.
    loose = [line for line in recipes if "pip install" in line and ".venv-lowest" not in line
             and ".venv-latest" not in line]
    assert not loose, f"Makefile: installs that bypass $(PIP) and its constraints: {loose}"
    # make run's venv holds only what running needs: the test and lint groups come with their targets.
    run_stamp = makefile[makefile.index("$(VENV)/.run:"):makefile.index("$(VENV)/.test:")]
    assert "--group" not in run_stamp and "'.[view,video]'" in run_stamp


def _check_system() -> ModuleType:
    spec = importlib.util.spec_from_file_location("check_system", ROOT / "tools" / "check_system.py")
    assert spec and spec.loader
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize(("os_release", "command"), [
    ('ID=debian\nVERSION_ID="12"\n', "apt-get install -y libegl1 libegl-mesa0 libgl1-mesa-dri"),
    ('ID=pop\nID_LIKE="ubuntu debian"\n', "apt-get install -y libegl1 libegl-mesa0 libgl1-mesa-dri"),
    ('ID="fedora"\n', "dnf install -y mesa-libEGL mesa-dri-drivers"),
    ('ID=arch\n', "pacman -S --needed libglvnd mesa"),
])
def test_install_command_follows_the_distribution(os_release: str, command: str) -> None:
    check = _check_system()
    assert check.install_command("egl", os_release, root=True) == command
    assert check.install_command("egl", os_release, root=False) == f"sudo {command}"


def test_missing_libegl_is_told_apart_from_no_device(monkeypatch: pytest.MonkeyPatch) -> None:
    check = _check_system()
    monkeypatch.setattr(check, "_load", lambda name: None)
    found = check.problems("ID=debian\n", display=True, root=True)
    assert len(found) == 2, found
    assert found[0].startswith("libEGL missing:") and "apt-get install -y libegl1 libegl-mesa0" in found[0]
    assert found[1].startswith("libGL missing:") and "libglx-mesa0" in found[1]


def test_egl_with_no_vendor_says_no_device() -> None:
    # glvnd's loader is installed here; pointing it at no vendor file leaves it with no device.
    env = dict(os.environ, __EGL_VENDOR_LIBRARY_FILENAMES="/nonexistent.json")
    env.pop("DISPLAY", None)
    env.pop("WAYLAND_DISPLAY", None)
    run = subprocess.run([sys.executable, str(ROOT / "tools" / "check_system.py")], env=env,
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 1, run
    assert "EGL found no device" in run.stderr and "libEGL missing" not in run.stderr
    assert "libegl-mesa0" in run.stderr  # the package that provides Mesa's vendor library


@pytest.mark.gpu
def test_working_egl_passes_the_check() -> None:
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    run = subprocess.run([sys.executable, str(ROOT / "tools" / "check_system.py")], env=env,
                         capture_output=True, text=True, timeout=60)
    assert (run.returncode, run.stderr) == (0, "")

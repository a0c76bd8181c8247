"""Check the system's OpenGL libraries before `make` installs anything (standard library only).

shaderlab renders headless through EGL and opens its viewer through GLX (GLFW). Both are system
libraries that pip cannot install, so `make run` asks here first and, when one is missing, prints
the command that installs it on this system instead of failing a minute later inside moderngl.
Two EGL failures read alike from moderngl and need different fixes:

- libEGL is missing: the loader itself (glvnd's libEGL.so.1) is not installed.
- EGL found no device: the loader is there but no vendor library (Mesa's libEGL_mesa, or a GPU
  driver's) offers a device, so there is nothing to render with.

Exit status 0 when everything needed is present, 1 when something is missing (the message says
what and how to install it). Not Linux: nothing to check (macOS and Windows use their own OpenGL).
"""

from __future__ import annotations

import ctypes
import os
import sys
from pathlib import Path

# Debian/Ubuntu package names, then the same libraries on other families (by /etc/os-release ID).
_PACKAGES = {
    "egl": {"apt": "libegl1 libegl-mesa0 libgl1-mesa-dri", "dnf": "mesa-libEGL mesa-dri-drivers",
            "pacman": "libglvnd mesa", "zypper": "Mesa-libEGL1 Mesa-dri"},
    "glx": {"apt": "libgl1 libglx-mesa0 libgl1-mesa-dri", "dnf": "mesa-libGL mesa-dri-drivers",
            "pacman": "libglvnd mesa", "zypper": "Mesa-libGL1 Mesa-dri"},
}
_INSTALL = {"apt": "sudo apt-get install -y", "dnf": "sudo dnf install -y", "pacman": "sudo pacman -S --needed",
            "zypper": "sudo zypper install -y"}
_FAMILIES = {"debian": "apt", "ubuntu": "apt", "fedora": "dnf", "rhel": "dnf", "centos": "dnf", "arch": "pacman",
             "opensuse": "zypper", "suse": "zypper"}

_EGL_PLATFORM_DEVICE_EXT = 0x313F


def _family(os_release: str) -> str:
    """The package manager family from /etc/os-release's ID and ID_LIKE ("apt" when unknown)."""
    ids: list[str] = []
    for line in os_release.splitlines():
        key, _, value = line.partition("=")
        if key in ("ID", "ID_LIKE"):
            ids += value.strip().strip('"').split()
    for name in ids:
        if name in _FAMILIES:
            return _FAMILIES[name]
    return "apt"


def install_command(what: str, os_release: str, root: bool = False) -> str:
    family = _family(os_release)
    command = _INSTALL[family].removeprefix("sudo ") if root else _INSTALL[family]
    return f"{command} {_PACKAGES[what][family]}"


def _load(name: str) -> ctypes.CDLL | None:
    try:
        return ctypes.CDLL(name)
    except OSError:
        return None


def egl_devices(egl: ctypes.CDLL) -> int:
    """How many EGL devices the loader offers (through EGL_EXT_device_enumeration, as moderngl's
    EGL backend asks); -1 when the extension is missing and the default display must do."""
    egl.eglGetProcAddress.restype = ctypes.c_void_p
    egl.eglGetProcAddress.argtypes = [ctypes.c_char_p]
    address = egl.eglGetProcAddress(b"eglQueryDevicesEXT")
    if not address:
        return -1
    query = ctypes.CFUNCTYPE(ctypes.c_uint, ctypes.c_int, ctypes.POINTER(ctypes.c_void_p),
                             ctypes.POINTER(ctypes.c_int))(address)
    count = ctypes.c_int(0)
    if not query(0, None, ctypes.byref(count)):
        return 0
    return count.value


def _default_display_works(egl: ctypes.CDLL) -> bool:
    egl.eglGetDisplay.restype = ctypes.c_void_p
    egl.eglGetDisplay.argtypes = [ctypes.c_void_p]
    egl.eglInitialize.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p]
    display = egl.eglGetDisplay(None)
    return bool(display) and bool(egl.eglInitialize(display, None, None))


def problems(os_release: str, display: bool, root: bool = False) -> list[str]:
    found: list[str] = []
    egl = _load("libEGL.so.1")
    if egl is None:
        found.append(f"libEGL missing: shaderlab renders headless through EGL and the system has no libEGL.so.1. "
                     f"Install it with: {install_command('egl', os_release, root)}")
    else:
        devices = egl_devices(egl)
        if devices == 0 or (devices < 0 and not _default_display_works(egl)):
            found.append("EGL found no device: libEGL.so.1 is installed but no driver offers a device to render "
                         "with (Mesa's libEGL_mesa or a GPU driver's EGL vendor library is missing, or "
                         "__EGL_VENDOR_LIBRARY_FILENAMES points elsewhere). Install Mesa's software renderer "
                         f"with: {install_command('egl', os_release, root)}")
    if display and _load("libGL.so.1") is None:
        found.append(f"libGL missing: there is a display, and the viewer's window needs GLX (libGL.so.1). "
                     f"Install it with: {install_command('glx', os_release, root)}")
    return found


def main() -> int:
    if not sys.platform.startswith("linux"):
        return 0
    release = Path("/etc/os-release")
    os_release = release.read_text(errors="replace") if release.is_file() else ""
    display = bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    found = problems(os_release, display, root=os.geteuid() == 0)
    for line in found:
        print(f"check-system: {line}", file=sys.stderr)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())

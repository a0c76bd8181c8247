"""Assets shipped inside the package, named by ``builtin:`` references.

Scene files and the command line write ``builtin:cubemaps/sky`` (a cube-map folder) or
``builtin:textures/brick_diffuse.png`` (one image) instead of a path, so examples work wherever the
package is installed. The files live in ``shaderlab/assets/data/`` and are made by
``tools/make_assets.py``.
"""

from __future__ import annotations

from pathlib import Path, PurePosixPath

from shaderlab._close import close_matches
from shaderlab.errors import AssetError

__all__ = ["BUILTIN_PREFIX", "builtin_root", "list_builtin_assets", "resolve_builtin"]

#: The prefix that marks a reference to a shipped asset rather than a file path.
BUILTIN_PREFIX = "builtin:"

# Folders of data/ and what a reference names inside each: a cube map is a folder of six faces,
# a texture is one file.
_CUBEMAPS = "cubemaps"
_TEXTURES = "textures"


def builtin_root() -> Path:
    """The folder holding the shipped assets (``shaderlab/assets/data``) as a real path.

    Editable installs and wheels both unpack the package to disk, so the resource is a plain folder.
    """
    return Path(__file__).resolve().parent / "data"


def list_builtin_assets() -> list[str]:
    """Every shipped asset as a reference, sorted: cube maps as folders, textures as files.

    For example ``["builtin:cubemaps/sky", "builtin:textures/brick_diffuse.png", ...]``.
    """
    root = builtin_root()
    refs: list[str] = []
    cubemaps = root / _CUBEMAPS
    if cubemaps.is_dir():
        refs += [f"{BUILTIN_PREFIX}{_CUBEMAPS}/{p.name}" for p in cubemaps.iterdir() if p.is_dir()]
    textures = root / _TEXTURES
    if textures.is_dir():
        refs += [f"{BUILTIN_PREFIX}{_TEXTURES}/{p.name}" for p in textures.iterdir() if p.is_file()]
    return sorted(refs)


def resolve_builtin(ref: str) -> Path:
    """The absolute path a ``builtin:...`` reference names, which must exist inside the data folder.

    Any file or folder under the data folder resolves (so ``builtin:cubemaps/sky/posx.png`` names
    one face), but ``..``, absolute paths and links leading outside it are refused. Raises
    :class:`AssetError` listing the available assets when nothing matches.
    """
    if not ref.startswith(BUILTIN_PREFIX):
        raise AssetError(f"{ref!r} is not a builtin reference: those start with {BUILTIN_PREFIX!r}")
    name = ref[len(BUILTIN_PREFIX) :].strip().replace("\\", "/")
    rel = PurePosixPath(name)
    if not name or rel.is_absolute() or ".." in rel.parts or rel == PurePosixPath("."):
        raise AssetError(
            f"builtin asset {ref!r}: give a path inside the shipped data without '..' or a leading "
            f"'/'; available builtin assets: {', '.join(list_builtin_assets())}"
        )
    root = builtin_root().resolve()
    path = (root / rel).resolve()
    # resolve() follows links, so a link inside data/ pointing elsewhere is caught here too.
    if not path.is_relative_to(root):
        raise AssetError(f"builtin asset {ref!r} leads outside the shipped data folder {root}")
    if not path.exists():
        available = list_builtin_assets()
        close = close_matches(f"{BUILTIN_PREFIX}{rel}", available, n=1)
        hint = f"did you mean {close[0]}? " if close else ""
        raise AssetError(
            f"builtin asset not found: {ref!r}; {hint}available builtin assets: "
            f"{', '.join(available) or '(none: this installation lacks its data; pip install --force-reinstall shaderlab)'}"
        )
    return path

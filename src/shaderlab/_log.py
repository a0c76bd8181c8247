"""shaderlab's loggers, with :mod:`logging` imported on their first record.

Importing :mod:`logging` costs about 8 ms of CPU (its formatters compile nine regular expressions,
and it brings in ``traceback``, ``textwrap`` and ``string``), a twentieth of what ``check`` of one
shader pair costs, and that check logs nothing when nothing is wrong; nor does its compile worker,
which would otherwise import it for itself. So every module takes its logger from :func:`get`,
whose methods import logging when a record is first made.

The command line's configuration (:func:`configure`: the level, the format, shaderlab's own
level) must still hold for every record, shaderlab's or another library's. Where logging is
imported already it is applied at once; else it is applied the moment logging is imported, by
whichever module imports it (a finder on :data:`sys.meta_path` that runs it after logging's
module has run, and then leaves). No record can be made before that, so none escapes it.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from types import ModuleType
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import importlib.machinery
    import logging

__all__ = ["DEBUG", "ERROR", "INFO", "WARNING", "Logger", "configure", "get"]


#: logging's levels, by value: named here so that code need not import logging to name one.
DEBUG, INFO, WARNING, ERROR = 10, 20, 30, 40

# Until logging is imported, no handler can have been set but the command line's: a record below
# the level it gives shaderlab's loggers (logging's own default, WARNING, where it gave none)
# would be dropped, so it is dropped without importing logging.
_threshold = WARNING


class Logger:
    """A :class:`logging.Logger` by name, looked up (and logging imported) at its first record."""

    __slots__ = ("_logger", "name")

    def __init__(self, name: str) -> None:
        self.name = name
        self._logger: logging.Logger | None = None

    def real(self) -> logging.Logger:
        """The logger itself (logging imported, and the pending configuration applied)."""
        if self._logger is None:
            import logging

            self._logger = logging.getLogger(self.name)
        return self._logger

    def isEnabledFor(self, level: int) -> bool:  # noqa: N802 - logging.Logger's name
        """Whether a record of ``level`` would be handled; False without importing logging for
        one below the command line's level while logging is not imported."""
        if self._logger is None and "logging" not in sys.modules and level < _threshold:
            return False
        return self.real().isEnabledFor(level)

    def log(self, level: int, msg: object, *args: object, **kwargs: Any) -> None:
        if self.isEnabledFor(level):
            # stacklevel 2: the record names the caller of this method (or of the one below).
            self.real().log(level, msg, *args, stacklevel=kwargs.pop("stacklevel", 2), **kwargs)

    def debug(self, msg: object, *args: object, **kwargs: Any) -> None:
        self.log(DEBUG, msg, *args, stacklevel=3, **kwargs)

    def info(self, msg: object, *args: object, **kwargs: Any) -> None:
        self.log(INFO, msg, *args, stacklevel=3, **kwargs)

    def warning(self, msg: object, *args: object, **kwargs: Any) -> None:
        self.log(WARNING, msg, *args, stacklevel=3, **kwargs)

    def error(self, msg: object, *args: object, **kwargs: Any) -> None:
        self.log(ERROR, msg, *args, stacklevel=3, **kwargs)


def get(name: str) -> Logger:
    """The logger ``name`` (a module's ``__name__``), imported on its first record."""
    return Logger(name)


def configure(apply: Callable[[ModuleType], None], own_level: int) -> None:
    """Run ``apply(logging)`` now if logging is imported, else as soon as it is (see the module
    docstring); ``own_level`` is the level it gives shaderlab's loggers. A configuration still
    pending is replaced."""
    global _threshold
    _threshold = own_level
    for finder in [f for f in sys.meta_path if isinstance(f, _WhenImported)]:
        sys.meta_path.remove(finder)
    module = sys.modules.get("logging")
    if module is not None:
        apply(module)
    else:
        sys.meta_path.insert(0, _WhenImported(apply))


class _WhenImported:
    """A meta path finder for ``logging`` alone: it finds it as the path finder does, and runs the
    configuration once its module has run; the first time it is asked, it leaves ``sys.meta_path``."""

    def __init__(self, apply: Callable[[ModuleType], None]) -> None:
        self.apply = apply

    def find_spec(self, name: str, path: Any = None, target: Any = None) -> importlib.machinery.ModuleSpec | None:
        if name != "logging":
            return None
        import importlib.machinery

        spec = importlib.machinery.PathFinder.find_spec(name, path)
        if spec is None or spec.loader is None:
            return None  # the finders after this one look as they would have
        # Gone before the import goes on (the import system stops at the spec returned here).
        if self in sys.meta_path:
            sys.meta_path.remove(self)
        spec.loader = _ThenApply(spec.loader, self.apply)  # type: ignore[assignment]  # a Loader by its methods
        return spec


class _ThenApply:
    """A loader that is ``loader`` in every way, but runs ``apply`` on the module it executed."""

    def __init__(self, loader: Any, apply: Callable[[ModuleType], None]) -> None:
        self._loader = loader
        self._apply = apply

    def create_module(self, spec: Any) -> ModuleType | None:
        created: ModuleType | None = self._loader.create_module(spec)
        return created

    def exec_module(self, module: ModuleType) -> None:
        self._loader.exec_module(module)
        module.__loader__ = self._loader  # as if imported the ordinary way (tracebacks read its source)
        if module.__spec__ is not None:
            module.__spec__.loader = self._loader
        self._apply(module)

    def __getattr__(self, name: str) -> Any:  # get_source, get_filename, is_package...
        return getattr(self._loader, name)

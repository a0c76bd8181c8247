"""shaderlab._log: logging is imported on the first record, and the command line's configuration
(-q, -v, --debug, the format) holds for every record all the same: shaderlab's, and another
library's made after that library imported logging itself."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).parent.parent


def _run(code: str) -> subprocess.CompletedProcess[str]:
    prelude = ("import argparse, sys\n"
               "from shaderlab import _log\n"
               "from shaderlab.cli import _configure_logging\n"
               "assert 'logging' not in sys.modules, 'imported before the test'\n")
    return subprocess.run([sys.executable, "-c", prelude + code], capture_output=True, text=True, timeout=60,
                          env={**os.environ, "PYTHONPATH": str(ROOT / "src")})


def _flags(**given: bool) -> str:
    flags = {"quiet": False, "debug": False, "verbose": False, **given}
    return f"_configure_logging(argparse.Namespace(**{flags!r}))\n"


def test_a_library_that_imports_logging_later_gets_the_configuration() -> None:
    done = _run(_flags() + "assert 'logging' not in sys.modules\n"
                "import logging\n"
                "logging.getLogger('somelib').warning('from a library')\n"
                "logging.getLogger('somelib').info('not shown')\n"
                "logging.getLogger('shaderlab.x').info('not shown either')\n"
                "assert type(logging.__loader__).__name__ == 'SourceFileLoader', logging.__loader__\n"
                "import inspect; assert 'def getLogger' in inspect.getsource(logging)\n"
                "assert not [f for f in sys.meta_path if type(f).__name__ == '_WhenImported']\n")
    assert done.returncode == 0, done.stderr
    assert done.stderr == "WARNING: from a library\n"


def test_quiet_holds_for_a_library_imported_later() -> None:
    done = _run(_flags(quiet=True) + "import logging\n"
                "logging.getLogger('somelib').warning('hidden by -q')\n"
                "logging.getLogger('somelib').error('an error')\n")
    assert done.returncode == 0, done.stderr
    assert done.stderr == "ERROR: an error\n"


def test_shaderlabs_own_logger_imports_logging_on_its_first_record() -> None:
    done = _run(_flags(verbose=True) + "log = _log.get('shaderlab.some.module')\n"
                "assert 'logging' not in sys.modules\n"
                "log.info('loaded %s', 'x')\n"
                "assert 'logging' in sys.modules\n"
                "import logging\n"
                "logging.getLogger('somelib').info('a library stays at warnings')\n")
    assert done.returncode == 0, done.stderr
    assert done.stderr == "INFO: loaded x\n"


def test_debug_format_names_the_logger_and_a_second_configuration_replaces_the_first() -> None:
    done = _run(_flags(quiet=True) + _flags(debug=True) +
                "_log.get('shaderlab.gl').debug('a debug line')\n"
                "assert len([f for f in sys.meta_path if type(f).__name__ == '_WhenImported']) == 0\n")
    assert done.returncode == 0, done.stderr
    assert done.stderr == "DEBUG shaderlab.gl: a debug line\n"


def test_configured_at_once_where_logging_is_imported() -> None:
    done = _run("import logging\n" + _flags(quiet=True) +
                "assert not [f for f in sys.meta_path if type(f).__name__ == '_WhenImported']\n"
                "logging.getLogger('shaderlab.x').warning('hidden')\n"
                "_log.get('shaderlab.x').error('shown')\n")
    assert done.returncode == 0, done.stderr
    assert done.stderr == "ERROR: shown\n"


def test_a_record_below_the_level_imports_nothing_and_one_at_it_imports_logging() -> None:
    done = _run(_flags() + "log = _log.get('shaderlab.gl._context')\n"
                "log.debug('dropped'); log.info('dropped too')\n"
                "assert not log.isEnabledFor(20) and 'logging' not in sys.modules\n"
                "log.warning('kept %d', 1)\n"
                "assert 'logging' in sys.modules and log.isEnabledFor(30)\n")
    assert done.returncode == 0, done.stderr
    assert done.stderr == "WARNING: kept 1\n"


def test_without_a_command_line_the_defaults_are_loggings_own() -> None:
    code = ("import sys\nfrom shaderlab import _log\n"
            "log = _log.get('shaderlab.x')\nlog.info('dropped')\nassert 'logging' not in sys.modules\n"
            "import logging\nlogging.basicConfig(level=logging.INFO, format='%(name)s %(message)s')\n"
            "log.info('shown once logging is set up')\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60,
                          env={**os.environ, "PYTHONPATH": str(ROOT / "src")})
    assert done.returncode == 0, done.stderr
    assert done.stderr == "shaderlab.x shown once logging is set up\n"

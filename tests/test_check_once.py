"""``check`` of a folder of shaders builds each program once, in the compile worker alone (no
numpy, no moderngl in its own process), says what the in-process build says, still survives a
driver crash and a draw that never ends, and ``check --watch`` checks again on each save. (A pair
named as two files is also drawn on the single-file scene's sphere, in check's own context: that
path is the one of scenes.)"""

from __future__ import annotations

import os
import queue
import signal
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from shaderlab.cli import main

pytestmark = pytest.mark.gpu

ROOT = Path(__file__).parent.parent
CORPUS = Path(__file__).parent / "corpus"
VERT = ("#version 410\nlayout(location = 0) in vec3 vertex;\nout vec3 p;\n"
        "void main() { p = vertex; gl_Position = vec4(vertex, 1.0); }\n")
FRAG = "#version 410\nin vec3 p;\nout vec4 c;\nuniform float u;\nuniform vec3 tint;\nvoid main() { c = vec4(p * u, 1.0); }\n"


def _pair(tmp_path: Path, frag: str = FRAG) -> tuple[Path, Path]:
    (tmp_path / "a.vert").write_text(VERT)
    (tmp_path / "a.frag").write_text(frag)
    return tmp_path / "a.vert", tmp_path / "a.frag"


def _env(**extra: str) -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(ROOT / "src"), **extra}


# What check of one pair never needs in its own process, with the reason: each was imported once.
# (Not difflib: the unset uniform's warning looks for a set name near it, a misspelling.)
_NOT_IMPORTED = {
    "numpy": "the worker compiled, drew and reflected the program: nothing here did",
    "moderngl": "the same",
    "logging": "nothing was logged (shaderlab._log imports it on the first record)",
    "shutil": "argparse's formatter sized without it (cli._common.HelpFormatter)",
    "subprocess": "the worker was forked (shaderlab._forked), not started as a new interpreter",
}


def test_a_folder_is_checked_without_numpy_or_moderngl_in_checks_own_process(tmp_path: Path) -> None:
    _pair(tmp_path)
    code = ("import sys\nfrom shaderlab.cli import main\n"
            f"status = main(['check', {str(tmp_path)!r}])\n"
            f"print(status, [m for m in {sorted(_NOT_IMPORTED)!r} if m in sys.modules])\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=_env(), timeout=120)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[-2] == "checked 1 program: 0 errors, 1 warning"  # 'u', active in the worker's program
    imported = eval(lines[-1].split(" ", 1)[1])
    if sys.platform == "linux":  # elsewhere the worker is a new interpreter, started through subprocess
        assert lines[-1].startswith("0 ") and imported == [], {m: _NOT_IMPORTED[m] for m in imported}
    else:
        assert lines[-1].startswith("0 ") and set(imported) <= {"subprocess"}


def test_each_program_goes_to_the_worker_once_and_no_program_is_built_here(tmp_path: Path, monkeypatch,
                                                                          capsys) -> None:
    import shaderlab.gl._compile_worker as worker
    import shaderlab.gl._program as program

    asked: list[object] = []
    real = worker.isolated_build_logs

    def counted(stages, timeout=None, *, draw=False):  # type: ignore[no-untyped-def]
        asked.append(stages)
        return real(stages, timeout, draw=draw)

    def refused(*args, **kwargs):  # type: ignore[no-untyped-def]
        raise AssertionError("check built a Program in its own process")

    monkeypatch.setattr(worker, "isolated_build_logs", counted)
    monkeypatch.setattr(program.Program, "__init__", refused)
    # A text the worker has not seen (its answers are kept by text): a fresh uniform name.
    _, frag = _pair(tmp_path, FRAG.replace("tint", f"tint_{os.getpid()}_{id(tmp_path)}"))
    assert main(["check", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert len(asked) == 1
    # The uniform check ran on the worker's reflection: 'u' is active and nothing sets it.
    assert f"{frag}:4:15: warning: uniform 'u' is never set" in out
    assert "checked 1 program: 0 errors, 1 warning" in out


@pytest.mark.parametrize("case", ["unused_output", "misnamed_uniforms", "interface_mismatch", "missing_semicolon"])
def test_the_worker_path_says_exactly_what_the_in_process_build_says(case: str) -> None:
    said = []
    for worker in ("1", "0"):
        done = subprocess.run([sys.executable, "-m", "shaderlab", "check", case, "--format", "json"], cwd=CORPUS,
                              capture_output=True, text=True, env=_env(SHADERLAB_COMPILE_WORKER=worker), timeout=120)
        said.append((done.returncode, done.stdout))
    assert said[0] == said[1]
    assert '"severity"' in said[0][1]  # each case has something to say


def test_a_pair_that_crashes_the_driver_is_an_error_in_check_not_a_crash(tmp_path: Path) -> None:
    crash = ("#version 410\nout vec4 c;\nuniform float u;\nvoid main() { float x = " + " * ".join(["u"] * 50_000)
             + "; c = vec4(x); }\n")
    vert, frag = _pair(tmp_path, crash)
    done = subprocess.run([sys.executable, "-m", "shaderlab", "check", str(vert), str(frag)], capture_output=True,
                          text=True, env=_env(), timeout=120)
    assert done.returncode == 1
    assert f"the driver crashed (signal 11) compiling {vert} and {frag}" in done.stdout
    assert done.stdout.splitlines()[-1] == "checked 1 program: 1 error, 0 warnings"


def test_a_pair_whose_draw_never_ends_is_an_error_in_check_not_a_hang(tmp_path: Path) -> None:
    endless = ("#version 410\nout vec4 c;\nuniform float u;\nvoid main() {\n    float arr[100000];\n"
               "    for (int i = 0; i < 100000; i++) arr[i] = float(i) * u;\n    c = vec4(arr[int(gl_FragCoord.x)]);\n}\n")
    vert, frag = _pair(tmp_path, endless)
    done = subprocess.run([sys.executable, "-m", "shaderlab", "check", str(vert), str(frag)], capture_output=True,
                          text=True, env=_env(SHADERLAB_COMPILE_TIMEOUT_S="1.5"), timeout=120)
    assert done.returncode == 1
    assert (f"{frag}: error: drawing {vert} and {frag} took over 1.5 s (in a trial draw of one pixel, after they "
            "compiled and linked)") in done.stdout


def _lines(proc: subprocess.Popen[str]) -> queue.Queue[str]:
    lines: queue.Queue[str] = queue.Queue()

    def read() -> None:
        assert proc.stdout is not None
        for line in proc.stdout:
            lines.put(line.rstrip("\n"))
        lines.put("<end>")

    threading.Thread(target=read, daemon=True).start()
    return lines


def _until(lines: queue.Queue[str], wanted: str) -> list[str]:
    """Lines up to and including the first that contains ``wanted`` (a bound, not a timing: 60 s)."""
    seen = []
    while True:
        line = lines.get(timeout=60)
        seen.append(line)
        assert line != "<end>", "\n".join(seen)
        if wanted in line:
            return seen


def test_watch_checks_again_on_each_save_and_ctrl_c_ends_it(tmp_path: Path) -> None:
    vert, frag = _pair(tmp_path, FRAG.replace("uniform vec3 tint;\n", ""))
    proc = subprocess.Popen([sys.executable, "-m", "shaderlab", "check", "--watch", str(tmp_path)],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=_env())
    try:
        lines = _lines(proc)
        first = _until(lines, "watching")
        assert "checked 1 program: 0 errors, 1 warning" in first  # 'u' that nothing sets
        frag.write_text(FRAG.replace("c = vec4(p * u, 1.0);", "c = vec4(p * u, 1.0)"))  # a ';' gone on line 6
        second = _until(lines, "checked 1 program")
        assert any(line.startswith(f"{frag}:6:") and ": error: syntax error" in line for line in second), second
        assert second[-1] == "checked 1 program: 1 error, 0 warnings"
        frag.write_text(FRAG)  # fixed again: the next report says so
        third = _until(lines, "checked 1 program")
        assert third[-1] == "checked 1 program: 0 errors, 1 warning"
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=60) == 130
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()

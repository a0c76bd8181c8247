"""``shaderlab check`` of one shader pair against ``glslangValidator -l`` on the same files.

    .venv/bin/python bench/check_speed.py [--rounds N] [--baseline-src DIR] [--out FILE]   (in ``make bench``)

What an editor runs on every save. Each round starts ``python -m shaderlab check DIR`` (the folder
holding the pair), ``python -m shaderlab check a.vert a.frag`` (the pair named as files, which is
also drawn on the single-file scene's sphere, as ``render`` would draw it, wherever that could add
a finding: not this pair, see shaderlab/render/_sphere_screen.py) and ``glslangValidator
-l a.vert a.frag`` (compile and link, the Khronos reference compiler), one after the other,
alternating the order, on a pair of the size a course exercise has (a
lit surface, 40 lines, no includes, which glslangValidator cannot follow). CPU time (user +
system of the process and its children: check's compile worker included) and wall time, minimum
and median over the rounds; the machine is shared, so the minimum is the figure compared with
the bound. ``--baseline-src`` also times another checkout's ``src`` (an older shaderlab) the same
way. Also says which of numpy, moderngl, logging, shutil and subprocess check's own process
imported, and how long ``check --watch`` takes from a save to the new report.

Those rows check the same files every round, so Mesa's shader cache (on disk, across processes)
has their programs' machine code from the second round on, as it has for a CI job or a course's
self-check run again. ``check_edited`` is a save in an editor: a folder whose fragment shader
gets a new constant before each round, so llvmpipe generates its code again in the worker's trial
draw (what bounds a shader that would take minutes to draw); its ratio is stated beside the others.
"""

from __future__ import annotations

import argparse
import json
import os
import queue
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

BENCH = Path(__file__).resolve().parent
RESULTS = BENCH / "results" / "check_speed.json"
BOUND = 4.0  # the issue's: check of one pair at most 4x glslangValidator -l

VERT = """#version 410
layout(location = 0) in vec3 vertex;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec2 texcoord;
uniform mat4 vertex_model_to_world;
uniform mat4 normal_model_to_world;
uniform mat4 vertex_world_to_clip;
out VS_OUT {
    vec3 world_position;
    vec3 world_normal;
    vec2 texcoord;
} vs_out;
void main()
{
    vs_out.world_position = vec3(vertex_model_to_world * vec4(vertex, 1.0));
    vs_out.world_normal = normalize(mat3(normal_model_to_world) * normal);
    vs_out.texcoord = texcoord;
    gl_Position = vertex_world_to_clip * vec4(vs_out.world_position, 1.0);
}
"""
FRAG = """#version 410
uniform vec3 light_position;
uniform vec3 camera_position;
uniform vec3 diffuse_colour;
uniform vec3 specular_colour;
uniform float shininess_value;
uniform sampler2D diffuse_texture;
in VS_OUT {
    vec3 world_position;
    vec3 world_normal;
    vec2 texcoord;
} fs_in;
out vec4 frag_color;
void main()
{
    vec3 n = normalize(fs_in.world_normal);
    vec3 L = normalize(light_position - fs_in.world_position);
    vec3 V = normalize(camera_position - fs_in.world_position);
    vec3 kd = diffuse_colour * texture(diffuse_texture, fs_in.texcoord).rgb;
    float s = pow(max(dot(reflect(-L, n), V), 0.0), shininess_value);
    frag_color = vec4(kd * max(dot(n, L), 0.0) + specular_colour * s, 1.0);
}
"""


def _run(cmd: list[str], env: dict[str, str]) -> tuple[float, float]:
    """CPU seconds (user + system, children included) and wall seconds of one process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, text=True, env=env)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed ({done.returncode}):\n{done.stdout}{done.stderr}")
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime), wall


_PROBED = ("numpy", "moderngl", "logging", "shutil", "subprocess")


def _imports(files: list[str], env: dict[str, str]) -> dict[str, bool]:
    code = ("import sys\nfrom shaderlab.cli import main\n"
            f"main(['check', *{files!r}])\n"
            f"print(*(int(m in sys.modules) for m in {_PROBED!r}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    words = out.stdout.split()[-len(_PROBED):]
    return {name: word == "1" for name, word in zip(_PROBED, words)}


def _edit(folder: Path, round_: int) -> None:
    """A save: the fragment shader with a constant no earlier round (nor run) has compiled."""
    fresh = f"{0.5 + (time.time_ns() % 10**9) * 1e-10 + round_ * 1e-12:.12f}"
    (folder / "a.frag").write_text(FRAG.replace("1.0);\n}", f"{fresh});\n}}"))


def _watch_latency(folder: Path, env: dict[str, str], saves: int) -> list[float]:
    """Seconds from each save (a new error, then the fix) to ``check --watch``'s new report."""
    frag = folder / "a.frag"
    proc = subprocess.Popen([sys.executable, "-m", "shaderlab", "check", "--watch", str(folder)], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    lines: queue.Queue[str] = queue.Queue()

    def read() -> None:
        assert proc.stdout is not None
        for line in proc.stdout:
            lines.put(line)
        lines.put("")

    def until(word: str) -> None:
        while True:
            line = lines.get(timeout=120)
            if not line:
                raise SystemExit("check --watch ended early")
            if word in line:
                return

    threading.Thread(target=read, daemon=True).start()
    took = []
    try:
        until("watching")
        for i in range(saves):
            text = FRAG.replace("1.0);\n}", "1.0)\n}") if i % 2 == 0 else FRAG
            start = time.perf_counter()
            frag.write_text(text)
            until("checked 1 program")
            took.append(time.perf_counter() - start)
    finally:
        proc.terminate()
        proc.wait(timeout=30)
        frag.write_text(FRAG)
    return took


def _stats(times: list[tuple[float, float]]) -> dict[str, float]:
    return {"cpu_min_s": round(min(t[0] for t in times), 4), "cpu_median_s": round(statistics.median(t[0] for t in times), 4),
            "wall_min_s": round(min(t[1] for t in times), 4),
            "wall_median_s": round(statistics.median(t[1] for t in times), 4)}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rounds", type=int, default=15)
    parser.add_argument("--saves", type=int, default=6, help="saves timed in check --watch")
    parser.add_argument("--baseline-src", type=Path, help="another checkout's src folder, timed the same way")
    parser.add_argument("--out", type=Path, default=RESULTS)
    args = parser.parse_args(argv)
    glslang = shutil.which("glslangValidator")
    if glslang is None:
        raise SystemExit("glslangValidator is not installed (apt-get install glslang-tools): nothing to compare with")
    src = BENCH.parent / "src"
    env = {**os.environ, "PYTHONPATH": str(src)}
    # Bytecode compiled first, as an installed package has it (see bench/cold_start.py).
    sources = [src] + ([args.baseline_src] if args.baseline_src else [])
    subprocess.run([sys.executable, "-m", "compileall", "-q", *map(str, sources)], check=True)
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "a.vert").write_text(VERT)
        (folder / "a.frag").write_text(FRAG)
        files = [str(folder / "a.vert"), str(folder / "a.frag")]
        base_env = {**os.environ, "PYTHONPATH": str(args.baseline_src.resolve())} if args.baseline_src else None
        commands: dict[str, tuple[list[str], dict[str, str]]] = {"glslang": ([glslang, "-l", *files], env)}
        edited = folder / "edited"
        edited.mkdir()
        (edited / "a.vert").write_text(VERT)
        for label, target in (("check", [str(folder)]), ("check_files", files)):
            commands[label] = ([sys.executable, "-m", "shaderlab", "check", *target], env)
            if base_env is not None:
                commands[f"baseline_{label}"] = ([sys.executable, "-m", "shaderlab", "check", *target], base_env)
        commands["check_edited"] = ([sys.executable, "-m", "shaderlab", "check", str(edited)], env)
        _edit(edited, -1)
        for cmd, cmd_env in commands.values():  # warm the file cache
            _run(cmd, cmd_env)
        names = list(commands)
        times: dict[str, list[tuple[float, float]]] = {name: [] for name in names}
        for i in range(args.rounds):
            for name in (names if i % 2 == 0 else names[::-1]):
                if name == "check_edited":
                    _edit(edited, i)
                times[name].append(_run(*commands[name]))
        imports = _imports([str(folder)], env)
        watch = _watch_latency(folder, env, args.saves) if args.saves else []
    stats = {name: _stats(ts) for name, ts in times.items()}
    ratio = stats["check"]["cpu_min_s"] / stats["glslang"]["cpu_min_s"]
    wall_ratio = stats["check"]["wall_min_s"] / stats["glslang"]["wall_min_s"]
    ratios = {name: round(stats[name]["cpu_min_s"] / stats["glslang"]["cpu_min_s"], 2) for name in names}
    result: dict[str, object] = {
        "rounds": args.rounds, "load_average": os.getloadavg()[0], **stats,
        "cpu_ratio": round(ratio, 2), "wall_ratio": round(wall_ratio, 2), "cpu_ratios": ratios, "bound": BOUND,
        "check_imports": imports,
        "watch_save_to_report_s": {"min": round(min(watch), 4), "median": round(statistics.median(watch), 4)}
        if watch else None,
    }
    for name in names:
        s = stats[name]
        print(f"{name:22s} CPU min {s['cpu_min_s'] * 1000:6.0f} ms (median {s['cpu_median_s'] * 1000:4.0f}), "
              f"wall min {s['wall_min_s'] * 1000:6.0f} ms (median {s['wall_median_s'] * 1000:4.0f})")
    print(f"check DIR / glslangValidator -l: {ratio:.2f}x CPU, {wall_ratio:.2f}x wall (bound <= {BOUND}); "
          f"check DIR's own process imported {imports}")
    print("each / glslangValidator -l (CPU): " + ", ".join(f"{k} {v:.2f}x" for k, v in ratios.items()))
    if watch:
        print(f"check --watch: save to new report {min(watch) * 1000:.0f} ms min, "
              f"{statistics.median(watch) * 1000:.0f} ms median over {len(watch)} saves")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=2) + "\n")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

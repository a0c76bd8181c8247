"""``shaderlab init``: the starter folder's files, never overwriting, and that it renders (and
checks) clean as written, drawing exactly what the built-in programs draw."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from shaderlab.cli import build_parser, main
from shaderlab.errors import ShaderlabError
from shaderlab.scene import glsl_dir, load_scene
from shaderlab.starter import STARTER_PROGRAMS, init_folder, starter_files


def test_init_writes_the_scene_shaders_and_readme(tmp_path: Path, capsys):
    folder = tmp_path / "lab"
    assert main(["init", str(folder)]) == 0
    out = capsys.readouterr().out
    expected = set(starter_files())
    written = {p.relative_to(folder).as_posix() for p in folder.rglob("*") if p.is_file()}
    assert written == expected
    for program in STARTER_PROGRAMS:
        for stage in ("vert", "frag"):
            copy = folder / "shaders" / f"{program}.{stage}"
            assert copy.read_text() == (glsl_dir() / f"{program}.{stage}").read_text()
            assert f"wrote   {copy}" in out
    readme = (folder / "README.md").read_text()
    for command in ("shaderlab view scene.toml", "shaderlab render scene.toml", "shaderlab check scene.toml"):
        assert command in readme
    scene = load_scene(folder / "scene.toml")  # loads clean: every path resolves
    assert {scene.programs[p].fragment for p in STARTER_PROGRAMS} == {
        (folder / "shaders" / f"{p}.frag").resolve() for p in STARTER_PROGRAMS}
    assert {n.program for n in scene.all_nodes()} == set(STARTER_PROGRAMS)
    assert all(t.file is None or "assets/data" in t.file.as_posix() for t in scene.textures.values())


def test_included_library_files_are_copied_beside_the_shaders():
    files = starter_files()
    for rel, text in files.items():
        for name in re.findall(r'^\s*#\s*include\s*"([^"]+)"', text, flags=re.MULTILINE):
            assert f"{Path(rel).parent.as_posix()}/{name}" in files, f"{rel} includes {name}, not copied"
    library = [rel for rel in files if rel.endswith(".glsl")]
    for rel in library:
        assert files[rel] == (glsl_dir() / rel.removeprefix("shaders/")).read_text()
        assert f"`{rel}`" in files["README.md"]


def test_init_never_overwrites(tmp_path: Path, capsys):
    folder = tmp_path / "lab"
    (folder / "shaders").mkdir(parents=True)
    (folder / "shaders" / "phong.frag").write_text("// my own work\n")
    result = init_folder(folder)
    assert folder / "shaders" / "phong.frag" in result.skipped
    assert (folder / "shaders" / "phong.frag").read_text() == "// my own work\n"
    assert len(result.written) == len(starter_files()) - 1
    assert main(["init", str(folder)]) == 0
    out = capsys.readouterr().out
    assert out.count("skipped ") == len(starter_files()) and "never overwrites" in out
    assert "nothing written" in out


def test_init_into_a_file_is_an_error(tmp_path: Path):
    (tmp_path / "taken").write_text("x")
    with pytest.raises(ShaderlabError, match="is a file, not a folder; give a folder"):
        init_folder(tmp_path / "taken")


@pytest.mark.gpu
def test_the_starter_folder_renders_as_the_builtin_programs_draw(tmp_path: Path, ctx, capsys):
    from shaderlab.render import render_image

    folder = tmp_path / "lab"
    init_folder(folder)
    out = tmp_path / "starter.png"
    assert main(["render", str(folder / "scene.toml"), "--size", "96x54", "-o", str(out)]) == 0
    assert capsys.readouterr().out.strip() == str(out)
    ours = np.asarray(Image.open(out).convert("RGB"))
    assert ours.std() > 10, "the starter scene rendered flat"
    # The same scene with the built-in programs (the [programs] tables taken out) is identical.
    text = (folder / "scene.toml").read_text()
    builtin_text = re.sub(r"\[programs\.\w+\]\nvertex = .*\nfragment = .*\n\n", "", text)
    assert "[programs." not in builtin_text
    (folder / "builtin.toml").write_text(builtin_text)
    theirs = render_image(load_scene(folder / "builtin.toml"), size=(96, 54), ctx=ctx)
    assert np.array_equal(ours, theirs)


@pytest.mark.gpu
def test_the_starter_folder_checks_clean(tmp_path: Path, capsys):
    commands = build_parser()._subparsers._group_actions[0].choices  # type: ignore[union-attr]
    if "check" not in commands:
        pytest.skip("`shaderlab check` is not part of this build yet")
    init_folder(tmp_path / "lab")
    status = main(["check", str(tmp_path / "lab" / "scene.toml")])
    captured = capsys.readouterr()
    assert status == 0, captured.out + captured.err
    assert "error" not in captured.err.lower()


def test_the_exercise_folder_names_its_schema_as_plain_init_does(tmp_path: Path):
    from shaderlab.course import write_exercise_files
    from shaderlab.scene._schema import schema_text
    from shaderlab.starter import SCHEMA_FILE

    plain, exercise = tmp_path / "plain", tmp_path / "exercise"
    init_folder(plain)
    result = write_exercise_files(exercise)
    assert exercise / SCHEMA_FILE in result.written
    for folder in (plain, exercise):
        scene = (folder / "scene.toml").read_text(encoding="utf-8")
        assert scene.splitlines()[0] == f"#:schema ./{SCHEMA_FILE}", folder
        assert (folder / SCHEMA_FILE).read_text(encoding="utf-8") == schema_text()
    assert load_scene(exercise / "scene.toml").name == "assignment"  # the line is a comment to the loader


@pytest.mark.gpu
def test_init_exercise_on_the_command_line_writes_the_schema(tmp_path: Path, capsys):
    folder = tmp_path / "lab"
    assert main(["init", str(folder), "--exercise", "--reference-size", "16x12"]) == 0
    out = capsys.readouterr().out
    assert f"wrote   {folder / 'scene.schema.json'}" in out
    assert (folder / "scene.toml").read_text(encoding="utf-8").startswith("#:schema ./scene.schema.json\n")
    assert (folder / "references").is_dir()

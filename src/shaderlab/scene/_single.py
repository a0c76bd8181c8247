"""One shader, no scene: a :class:`Scene` built around a lone fragment file (and its vertex file).

``shaderlab render toy.frag`` needs no scene file. What the fragment file was written for picks
how it is drawn (:mod:`shaderlab.shaders._styles`):

- a Shadertoy shader (``mainImage``), or a 2D one (The Book of Shaders' ``gl_FragColor`` files,
  or any fragment shader that reads no vertex outputs but a texture coordinate): over the whole
  frame, on the full-screen triangle, with a vertex shader written for it;
- a surface shader (one that reads vertex outputs such as ``v_normal`` or ``FragPos``, or a vertex +
  fragment pair): on a shape (``sphere``, ``torus``, ``quad`` or a model file) with the default
  scene's camera and light, inside its sky; its cube-map samplers get the sky.

The drawn node is called :data:`NODE`; ``--set NAME=VALUE`` sets a uniform on it. Textures are
bound by sampler name (``iChannel0=noise.png``, ``u_tex0=photo.jpg``); a Shadertoy shader also gets
``iChannelResolution`` from the images it is given, a glslViewer one ``u_tex0Resolution``.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

from shaderlab._close import close_matches
from shaderlab.assets._formats import MODEL_FORMATS
from shaderlab.errors import AssetError, SceneError, ShaderError, what_is
from shaderlab.scene._loader import load_scene
from shaderlab.scene._model import (
    TEXTURE_FILTERS,
    TEXTURE_WRAPS,
    Material,
    Node,
    ProgramSpec,
    Scene,
    ShapeSpec,
    TextureSpec,
)
from shaderlab.scene._single_passes import add_backbuffer, add_glslviewer_passes, add_shadertoy_buffers
from shaderlab.shaders import declarations, load_source, shader_stage, stage_for_path
from shaderlab.shaders._source import read_shader_text
from shaderlab.shaders._styles import detect_style, is_fullscreen

__all__ = ["NODE", "SHAPE_CHOICES", "SingleFile", "single_file_scene"]

#: The node a single-file scene draws the user's shader on.
NODE = "shader"
#: ``--shape`` values besides a model file.
SHAPE_CHOICES = ("sphere", "torus", "quad")
#: GLSL Sandbox's sampler of the previous frame.
BACKBUFFER = "backbuffer"

_SHAPES = {
    "sphere": ShapeSpec("sphere", (("radius", 1.5), ("longitude_splits", 100), ("latitude_splits", 100))),
    "torus": ShapeSpec("torus", (("major_radius", 1.2), ("minor_radius", 0.45), ("major_splits", 96),
                                 ("minor_splits", 48))),
    "quad": ShapeSpec("quad", (("width", 3.0), ("height", 3.0))),
}
# What --shape takes for a model file: exactly what the model loader reads (one list, its own).
_MODEL_SUFFIXES = tuple(MODEL_FORMATS)


@dataclass(frozen=True)
class SingleFile:
    """What was decided about the files: their ``style``, ``fullscreen`` or not, the sampler names
    the fragment shader declares (name -> GLSL type; empty when it could not be read)."""

    fragment: Path
    vertex: Path | None
    style: str
    fullscreen: bool
    samplers: dict[str, str] = field(default_factory=dict)
    uniforms: dict[str, str] = field(default_factory=dict)  # every uniform declared: name -> type
    notes: tuple[str, ...] = ()  # what is drawn otherwise than the file's host would draw it

    def describe(self) -> str:
        what = {"shadertoy": "a Shadertoy shader", "legacy": "a Book of Shaders / glslViewer shader",
                "": "a GLSL shader"}[self.style]
        files = ", ".join(str(p) for p in (self.fragment, self.vertex) if p is not None)
        return f"{files}: {what}, drawn {'full-screen' if self.fullscreen else 'on a shape'}"


def _split_files(files: Sequence[Path]) -> tuple[Path, Path | None]:
    stages: dict[str, Path] = {}
    for path in files:
        stage = shader_stage(path)
        if stage is None and os.path.isfile(path):
            # No main: an include file, unless it is a Shadertoy shader (mainImage, saved as .glsl).
            if detect_style(read_shader_text(path)) == "shadertoy":
                stage = "fragment"
        if stage is None:
            stage = stage_for_path(path)  # raises, saying how to name the file
        if stage not in ("vertex", "fragment"):
            raise SceneError(f"{path}: a {stage} shader; give a fragment shader (.frag), optionally with a vertex "
                             "shader (.vert)")
        if stage in stages:
            raise SceneError(f"{path}: a second {stage} shader (after {stages[stage]}); give one fragment shader "
                             "and at most one vertex shader")
        stages[stage] = path
    if "fragment" not in stages:
        raise SceneError(f"{files[0]}: a vertex shader alone draws nothing; give its fragment shader too "
                         f"(shaderlab render FILE.frag {files[0]})")
    return stages["fragment"], stages.get("vertex")


def classify(files: Sequence[Path], *, shape: str | None = None, include_dirs: Sequence[Path] = (),
             defines: Sequence[tuple[str, str]] = ()) -> SingleFile:
    """Read the files and decide their style and framing (raises ShaderError for an unreadable file)."""
    fragment, vertex = _split_files(files)
    text = read_shader_text(fragment)
    style = detect_style(text)
    if vertex is not None and style != "shadertoy" and detect_style(read_shader_text(vertex)) == "legacy":
        style = "legacy"
    if style == "shadertoy" and vertex is not None:
        raise SceneError(f"{vertex}: {fragment} is a Shadertoy shader (it defines mainImage), drawn over the whole "
                         "frame; it takes no vertex shader: leave the vertex file out")
    if style == "shadertoy" and shape is not None:
        raise SceneError(f"--shape {shape}: {fragment} is a Shadertoy shader (it defines mainImage), drawn over the "
                         "whole frame; leave --shape out")
    samplers: dict[str, str] = {}
    uniforms: dict[str, str] = {}
    fullscreen = vertex is None and shape is None
    try:
        source = load_source(fragment, "fragment", include_dirs=include_dirs, defines=dict(defines), style=style)
    except ShaderError:
        pass  # the compile says what is wrong, at its line; the framing follows what could be read
    else:
        found = declarations(source)
        uniforms = {d.name: d.type for d in found.named("uniform")}
        samplers = {d.name: d.type for d in found.named("uniform") if d.type.startswith(("sampler", "isampler",
                                                                                          "usampler"))}
        fullscreen = fullscreen and is_fullscreen(style, found)
    return SingleFile(fragment, vertex, style, fullscreen, samplers, uniforms)


def _shape(shape: str | None) -> ShapeSpec:
    if shape is None:
        return _SHAPES["sphere"]
    if shape in _SHAPES:
        return _SHAPES[shape]
    path = Path(shape)
    if path.suffix.lower() in _MODEL_SUFFIXES or os.path.isfile(path):
        if not os.path.isfile(path):
            found = what_is(path)
            what = "no such model file" if found in ("nothing", "a broken link") else f"is {found}, not a model file"
            raise SceneError(f"--shape {shape}: {what} (from {Path.cwd()})")
        return ShapeSpec("model", (("file", str(path.resolve())),))
    raise SceneError(f"--shape {shape}: not a shape; give one of {', '.join(SHAPE_CHOICES)} or a model file "
                     f"({', '.join(_MODEL_SUFFIXES)})")


_TEXTURE_OPTIONS = {"wrap": TEXTURE_WRAPS, "filter": TEXTURE_FILTERS}


def _texture_options(name: str, given: str) -> tuple[Path, dict[str, str]]:
    """``FILE[,wrap=W][,filter=F]`` (a channel's options, as a scene's [textures.X] keys) split
    into the file and the options; a ``,`` that starts no known ``key=`` stays part of the name."""
    file, options = given, dict[str, str]()
    while True:
        head, sep, tail = file.rpartition(",")
        key, eq, value = tail.partition("=")
        if not sep or not eq or not head:
            break
        key = key.strip()
        if key not in _TEXTURE_OPTIONS:
            close = close_matches(key, list(_TEXTURE_OPTIONS), n=1, cutoff=0.6)
            if not close:
                break
            raise SceneError(f"--texture {name}={given}: unknown option '{key}' (did you mean '{close[0]}'?); "
                             f"options: wrap={'|'.join(TEXTURE_WRAPS)}, filter={'|'.join(TEXTURE_FILTERS)}")
        value = value.strip()
        if value not in _TEXTURE_OPTIONS[key]:
            close = close_matches(value, list(_TEXTURE_OPTIONS[key]), n=1, cutoff=0.6)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise SceneError(f"--texture {name}={given}: {key} must be one of {', '.join(_TEXTURE_OPTIONS[key])}, "
                             f"got '{value}'{hint}")
        options.setdefault(key, value)
        file = head
    return Path(file), options


def _texture_spec(name: str, given: str) -> tuple[TextureSpec, tuple[float, float, float]]:
    path, options = _texture_options(name, given)
    if os.path.isdir(path):
        if "wrap" in options:
            raise SceneError(f"--texture {name}={given}: a cube map has no edges to wrap (its faces join "
                             "seamlessly); leave wrap out")
        try:
            from shaderlab.assets import load_cube_faces  # numpy and Pillow only for a texture given

            faces = load_cube_faces(path)
        except AssetError as exc:
            raise SceneError(f"--texture {name}={path}: {exc}") from None
        size = float(faces.size)
        return TextureSpec(f"texture:{name}", "cube", cube_folder=path.resolve(),
                           filter=options.get("filter", "mipmap")), (size, size, 1.0)
    try:
        from shaderlab.assets import load_image

        image = load_image(path)
    except AssetError as exc:
        raise SceneError(f"--texture {name}={path}: {exc}") from None
    return (TextureSpec(f"texture:{name}", "2d", file=path.resolve(), image=image,
                         wrap=options.get("wrap", "repeat"), filter=options.get("filter", "mipmap")),
            (float(image.width), float(image.height), 1.0))


def single_file_scene(
    files: Sequence[str | os.PathLike[str]],
    *,
    shape: str | None = None,
    textures: Sequence[tuple[str | None, str | os.PathLike[str]]] = (),
    defines: Sequence[tuple[str, str]] = (),
    include_dirs: Sequence[str | os.PathLike[str]] = (),
    buffers: Sequence[tuple[str, str | os.PathLike[str]]] = (),
    channels: Sequence[tuple[str, int, str]] = (),
) -> tuple[Scene, SingleFile]:
    """A scene that draws ``files`` (a fragment file, optionally its vertex file) on their own.

    Passes (:mod:`shaderlab.scene._single_passes`): a glslViewer file's ``BUFFER_N``,
    ``DOUBLE_BUFFER_N`` and ``POSTPROCESSING`` blocks, GLSL Sandbox's ``backbuffer``, and for a
    Shadertoy shader ``buffers`` (letter A-D, file) with ``channels`` (pass, channel, source).

    ``textures`` are (sampler name, file) pairs; a name of None takes the next of ``iChannel0``..
    (Shadertoy) or ``u_tex0``.. (glslViewer) that the shader declares. A folder is a cube map.
    ``defines`` are ``#define`` pairs (GLSL text values) and ``include_dirs`` folders for
    ``#include``, for both stages. Raises SceneError or ShaderError naming the file or flag.
    """
    paths = [Path(f) for f in files]
    dirs = tuple(Path(d) for d in include_dirs)
    found = classify(paths, shape=shape, include_dirs=dirs, defines=defines)
    name = found.fragment.name.split(".")[0] or "shader"
    program = ProgramSpec(
        name, found.vertex or found.fragment, found.fragment, defines=tuple(defines), include_dirs=dirs,
        style=found.style, vertex_mode="" if found.vertex is not None else ("fullscreen" if found.fullscreen else "surface"),
    )
    if found.fullscreen:
        scene = Scene(name=name, programs={name: program})
        node = Node(NODE, ShapeSpec("fullscreen_triangle"), program=name)
        scene.nodes.append(node)
    else:
        base = load_scene("default")
        demo = base.find_node("demo")
        sky = base.find_node("skybox")
        node = Node(NODE, _shape(shape), program=name, material=demo.material if demo else Material(),
                    cull="none", rotate=(40.0, 0.0, 0.0) if shape == "torus" else (0.0, 0.0, 0.0))
        scene = replace(base, name=name, programs={name: program}, textures=dict(base.textures),
                        nodes=[n for n in (sky, node) if n is not None], path=None)
        for sampler, kind in found.samplers.items():
            if kind == "samplerCube" and "sky" in scene.textures:
                node.textures[sampler] = "sky"
        if demo is not None:  # the default sphere's textures, for the course's sampler names
            for sampler, texture in demo.textures.items():
                if sampler in found.samplers:
                    node.textures[sampler] = texture
    resolutions: dict[int, tuple[float, float, float]] = {}
    for given, file in textures:
        sampler = given or _next_sampler(found, node)
        if found.samplers and sampler not in found.samplers:
            known = ", ".join(sorted(found.samplers)) or "none"
            raise SceneError(f"--texture {sampler}={file}: {found.fragment} has no sampler '{sampler}'; "
                             f"its samplers: {known}")
        spec, size = _texture_spec(sampler, str(file))
        scene.textures[spec.name] = spec
        node.textures[sampler] = spec.name
        if sampler.startswith("iChannel") and sampler[8:].isdigit() and int(sampler[8:]) < 4:
            resolutions[int(sampler[8:])] = size
            if spec.kind == "cube" and found.style == "shadertoy":  # the prelude declares it samplerCube
                program = replace(program, defines=(*program.defines, (f"SHADERLAB_CUBE_CHANNEL{sampler[8:]}", "1")))
                scene.programs[name] = program
        if found.uniforms.get(f"{sampler}Resolution") == "vec2":  # glslViewer's u_tex0Resolution
            node.uniforms[f"{sampler}Resolution"] = size[:2]
    if found.style == "shadertoy" or found.uniforms.get("iChannelResolution") == "vec3[4]":
        node.uniforms["iChannelResolution"] = tuple(resolutions.get(i, (0.0, 0.0, 0.0)) for i in range(4))
    if found.style == "shadertoy":
        node.uniforms["iSampleRate"] = 44100.0
    if (buffers or channels) and found.style != "shadertoy":
        flag = f"--buffer {buffers[0][0]}={buffers[0][1]}" if buffers else "--channel"
        raise SceneError(f"{flag}: {found.fragment} is not a Shadertoy shader (it defines no mainImage); Buffer A-D "
                         "and --channel are Shadertoy's passes (a glslViewer file's BUFFER_N blocks run as passes "
                         "by themselves)")
    if buffers or channels:
        add_shadertoy_buffers(scene, node, scene.programs[name], [(k, Path(f)) for k, f in buffers], channels,
                              _texture_spec)
    elif found.style == "shadertoy" or not add_glslviewer_passes(scene, node, scene.programs[name],
                                                                 read_shader_text(found.fragment)):
        if found.samplers.get(BACKBUFFER) == "sampler2D" and BACKBUFFER not in node.textures:
            add_backbuffer(scene)  # GLSL Sandbox's previous frame
    return scene, found


def _next_sampler(found: SingleFile, node: Node) -> str:
    prefix = "iChannel" if found.style == "shadertoy" else "u_tex"
    for i in range(16):
        if f"{prefix}{i}" not in node.textures and (not found.samplers or f"{prefix}{i}" in found.samplers):
            return f"{prefix}{i}"
    raise SceneError(f"--texture: every {prefix}N sampler of {found.fragment} has a texture already; name the "
                     "sampler: --texture NAME=FILE")

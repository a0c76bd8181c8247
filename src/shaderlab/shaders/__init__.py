"""Shader text: reading GLSL files, preparing them for the driver, and reading the driver's logs.

Pure text, no GL: nothing here imports moderngl, so it runs and is tested without a context.

Read and prepare a file (a file without ``#version`` gets ``#version 410`` and a ``#line`` that
keeps the driver's line numbers equal to the file's)::

    source = load_source("shaders/phong.frag")          # stage from the extension
    source.text                                          # what goes to the driver

Turn a compile log into messages at the right file and line, with the line and a caret (Mesa
said ``0:7(11)``: it counts the indentation as one column, and parse_log maps that back)::

    diagnostics = parse_log(log, source)
    print(format_diagnostics(diagnostics, source))
    # shaders/phong.frag:7:14: error: `x' undeclared
    #     vec3 n = x;
    #              ^

Every source-string number the driver reports maps to ``source.files[number]``; ``files[0]`` is the
main file, and ``#include`` will number the files it adds after it.
"""

from __future__ import annotations

from shaderlab.shaders._diagnostics import (
    Diagnostic,
    format_diagnostic,
    format_diagnostics,
    parse_log,
)
from shaderlab.shaders._source import (
    STAGES,
    ShaderSource,
    load_source,
    preprocess,
    stage_for_path,
)

__all__ = [
    "STAGES",
    "Diagnostic",
    "ShaderSource",
    "format_diagnostic",
    "format_diagnostics",
    "load_source",
    "parse_log",
    "preprocess",
    "stage_for_path",
]

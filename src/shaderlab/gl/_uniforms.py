"""Uniform values to bytes, by the uniform's GLSL type as the driver reports it."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import moderngl
import numpy as np

from shaderlab.errors import UniformError

__all__ = ["SAMPLER_TYPES", "UniformInfo", "glsl_type_name", "pack_uniform"]

# GL enums of the sampler types shaderlab binds: sampler2D and samplerCube (and their shadow forms).
_SAMPLER_2D = {0x8B5E, 0x8B62}
_SAMPLER_CUBE = {0x8B60, 0x8DC5}
# Every other sampler kind GLSL 4.1 has, by name: shaderlab binds none of them (see Renderer).
_OTHER_SAMPLERS = {
    0x8B5D: "sampler1D", 0x8B5F: "sampler3D", 0x8B61: "sampler1DShadow", 0x8B63: "sampler2DRect",
    0x8B64: "sampler2DRectShadow", 0x8DC0: "sampler1DArray", 0x8DC1: "sampler2DArray", 0x8DC2: "samplerBuffer",
    0x8DC3: "sampler1DArrayShadow", 0x8DC4: "sampler2DArrayShadow", 0x8DC9: "isampler1D", 0x8DCA: "isampler2D",
    0x8DCB: "isampler3D", 0x8DCC: "isamplerCube", 0x8DCD: "isampler2DRect", 0x8DCE: "isampler1DArray",
    0x8DCF: "isampler2DArray", 0x8DD0: "isamplerBuffer", 0x8DD1: "usampler1D", 0x8DD2: "usampler2D",
    0x8DD3: "usampler3D", 0x8DD4: "usamplerCube", 0x8DD5: "usampler2DRect", 0x8DD6: "usampler1DArray",
    0x8DD7: "usampler2DArray", 0x8DD8: "usamplerBuffer", 0x9108: "sampler2DMS", 0x9109: "isampler2DMS",
    0x910A: "usampler2DMS", 0x910B: "sampler2DMSArray", 0x910C: "isampler2DMSArray", 0x910D: "usampler2DMSArray",
    0x900C: "samplerCubeArray", 0x900D: "samplerCubeArrayShadow", 0x900E: "isamplerCubeArray",
    0x900F: "usamplerCubeArray",
}
SAMPLER_TYPES = _SAMPLER_2D | _SAMPLER_CUBE | set(_OTHER_SAMPLERS)

_TYPE_NAMES = {
    0x1406: "float", 0x8B50: "vec2", 0x8B51: "vec3", 0x8B52: "vec4",
    0x1404: "int", 0x8B53: "ivec2", 0x8B54: "ivec3", 0x8B55: "ivec4",
    0x1405: "uint", 0x8DC6: "uvec2", 0x8DC7: "uvec3", 0x8DC8: "uvec4",
    0x8B56: "bool", 0x8B57: "bvec2", 0x8B58: "bvec3", 0x8B59: "bvec4",
    0x140A: "double", 0x8FFC: "dvec2", 0x8FFD: "dvec3", 0x8FFE: "dvec4",
    0x8B5A: "mat2", 0x8B5B: "mat3", 0x8B5C: "mat4",
    0x8B65: "mat2x3", 0x8B66: "mat2x4", 0x8B67: "mat3x2", 0x8B68: "mat3x4", 0x8B69: "mat4x2", 0x8B6A: "mat4x3",
    0x8B5E: "sampler2D", 0x8B60: "samplerCube", 0x8B5F: "sampler3D", 0x8B62: "sampler2DShadow",
    0x8DC5: "samplerCubeShadow", **_OTHER_SAMPLERS,
}
# Matrix enums -> (columns, rows), to take numpy matrices in mathematical (row-major) order.
_MATRIX_SHAPES = {
    0x8B5A: (2, 2), 0x8B5B: (3, 3), 0x8B5C: (4, 4), 0x8B65: (2, 3), 0x8B66: (2, 4),
    0x8B67: (3, 2), 0x8B68: (3, 4), 0x8B69: (4, 2), 0x8B6A: (4, 3),
}
_DTYPES = {"f": np.float32, "i": np.int32, "I": np.uint32, "d": np.float64, "?": np.int32}
_BOOL_TYPES = {0x8B56, 0x8B57, 0x8B58, 0x8B59}
# What each stored type holds, for the message when a value does not fit (it would wrap or become inf).
_RANGES: dict[type, tuple[float, float, str]] = {
    np.float32: (-3.4028234663852886e38, 3.4028234663852886e38, "a 32-bit float, -3.4e38 to 3.4e38"),
    np.int32: (-(2**31), 2**31 - 1, f"a 32-bit int, {-(2**31)} to {2**31 - 1}"),
    np.uint32: (0, 2**32 - 1, f"a 32-bit unsigned int, 0 to {2**32 - 1}"),
}


def glsl_type_name(gl_type: int) -> str:
    return _TYPE_NAMES.get(gl_type, f"0x{gl_type:04X}")


@dataclass(frozen=True)
class UniformInfo:
    """One active uniform: its moderngl member (looked up once) and its type."""

    name: str
    member: moderngl.Uniform
    gl_type: int
    components: int  # per element: 1 for float, 3 for vec3, 16 for mat4
    array_length: int
    dtype: type

    @classmethod
    def of(cls, name: str, member: moderngl.Uniform) -> UniformInfo:
        # fmt and gl_type exist since moderngl 5.8; its type stubs lag behind.
        fmt: str = getattr(member, "fmt", None) or "1f"
        gl_type: int = getattr(member, "gl_type", 0)
        return cls(name, member, gl_type, int(fmt[:-1] or 1), member.array_length, _DTYPES.get(fmt[-1], np.float32))

    @property
    def type_name(self) -> str:
        base = glsl_type_name(self.gl_type)
        return f"{base}[{self.array_length}]" if self.array_length > 1 else base

    @property
    def is_sampler(self) -> bool:
        return self.gl_type in SAMPLER_TYPES

    @property
    def is_cube_sampler(self) -> bool:
        return self.gl_type in _SAMPLER_CUBE

    @property
    def is_2d_sampler(self) -> bool:
        return self.gl_type in _SAMPLER_2D

    def write(self, value: Any) -> None:
        self.member.write(pack_uniform(self, value))


def pack_uniform(info: UniformInfo, value: Any) -> bytes:
    """Bytes for ``value`` in the layout the uniform expects.

    Accepts Python numbers and bools, sequences, numpy arrays and PyGLM values. 2D numpy arrays,
    nested lists and PyGLM matrices are mathematical matrices (``m[row][col]``, so ``model @ v`` in
    numpy equals ``M * v`` in GLSL); a flat sequence of 16 is taken in GL (column-major) order.
    Raises UniformError when the number of values does not fit the type.
    """
    shape = _MATRIX_SHAPES.get(info.gl_type)
    # PyGLM matrices read through numpy as mathematical matrices too (their buffer is strided).
    try:
        arr = np.asarray(value, dtype=np.float64)
    except OverflowError:  # an int of hundreds of digits (TOML allows them): no float holds it
        raise UniformError(f"uniform '{info.name}' is {info.type_name}: {_show(value)} is too large for any GLSL "
                           "type") from None
    if shape is not None and arr.ndim >= 2:
        # (rows, cols) mathematical matrix -> column-major, per array element.
        cols, rows = shape
        if arr.shape[-2:] != (rows, cols):
            raise UniformError(
                f"uniform '{info.name}' is {info.type_name}: needs a {rows}x{cols} matrix, got shape {arr.shape}"
            )
        arr = np.swapaxes(arr, -1, -2)
    flat = arr.reshape(-1)
    per = info.components
    if flat.size == 0 or flat.size % per or flat.size // per > info.array_length:
        count = f"{per} values" if info.array_length == 1 else f"{per} values per element, up to {info.array_length} elements"
        raise UniformError(f"uniform '{info.name}' is {info.type_name}: needs {count}, got {flat.size} ({_show(value)})")
    if info.gl_type in _BOOL_TYPES:
        flat = (flat != 0).astype(np.float64)  # GLSL: any non-zero value is true; 2**32 must not wrap to 0
    if info.dtype is not np.float32 and info.dtype is not np.float64 and not np.all(flat == np.round(flat)):
        raise UniformError(f"uniform '{info.name}' is {info.type_name}: needs whole numbers, got {_show(value)}")
    low, high, what = _RANGES.get(info.dtype, (-np.inf, np.inf, ""))
    outside = flat[(flat < low) | (flat > high)]
    if outside.size:
        raise UniformError(f"uniform '{info.name}' is {info.type_name}: {outside[0]:.10g} does not fit {what} "
                           f"(got {_show(value)})")
    return flat.astype(info.dtype).tobytes()


def _show(value: Any) -> str:
    text = repr(value)
    return text if len(text) < 80 else text[:77] + "..."

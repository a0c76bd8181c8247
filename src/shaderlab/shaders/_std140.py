"""The std140 layout of a uniform block: where each member's bytes go in the block's buffer.

Pure: from the block's declaration (:class:`~shaderlab.shaders.InterfaceBlock`), by the rules of
the GLSL specification (section 7.6.2.2 of the OpenGL 4.5 specification): scalars align to 4
bytes, vec2 to 8, vec3 and vec4 to 16; array elements and matrix columns are padded to 16 bytes;
a block's size rounds up to 16. ``shared`` and ``packed`` blocks are implementation-defined; the
renderer lays them out as std140 too (Mesa's and most drivers' choice for ``shared``) and
compares the size it computes with the size the driver reports before writing anything.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from shaderlab.shaders._declarations import InterfaceBlock

__all__ = ["BlockLayout", "BlockMember", "std140_layout"]

# scalar kind -> numpy-style format character
_SCALARS = {"float": "f", "int": "i", "uint": "I", "bool": "i"}
_VECTOR = re.compile(r"^(|b|i|u)vec([234])$")
_MATRIX = re.compile(r"^mat([234])(?:x([234]))?$")
_ARRAY = re.compile(r"^(\w+)((?:\[\d+\])*)$")


@dataclass(frozen=True)
class BlockMember:
    """One basic-typed member: ``name`` as GLSL code reads it, its ``type`` (``vec3``, ``mat4``),
    ``offset`` in bytes, ``count`` array elements with ``stride`` bytes between them,
    ``columns`` x ``rows`` (1 x N for a vector), ``column_stride`` bytes between matrix columns,
    and ``kind`` ``"f"``, ``"i"`` or ``"I"``."""

    name: str
    type: str
    offset: int
    count: int
    stride: int
    columns: int
    rows: int
    column_stride: int
    kind: str

    @property
    def components(self) -> int:
        return self.columns * self.rows


@dataclass(frozen=True)
class BlockLayout:
    """A block's members in std140 and its ``size`` in bytes; ``problem`` says why a member could
    not be laid out (a struct member, an array size that is not a number), in which case
    ``members`` is empty."""

    name: str
    instance: str | None
    size: int
    members: tuple[BlockMember, ...]
    problem: str | None = None


def _basic(type_name: str) -> tuple[int, int, str] | None:
    """(columns, rows, kind) of a basic type, None for anything else (a struct)."""
    if type_name in _SCALARS:
        return 1, 1, _SCALARS[type_name]
    vector = _VECTOR.match(type_name)
    if vector:
        return 1, int(vector.group(2)), {"": "f", "b": "i", "i": "i", "u": "I"}[vector.group(1)]
    matrix = _MATRIX.match(type_name)
    if matrix:
        columns = int(matrix.group(1))
        return columns, int(matrix.group(2) or columns), "f"
    return None


def _round(value: int, alignment: int) -> int:
    return (value + alignment - 1) // alignment * alignment


def std140_layout(block: InterfaceBlock) -> BlockLayout:
    """The std140 offsets of ``block``'s members (see the module docstring)."""
    offset = 0
    members: list[BlockMember] = []
    for member in block.members:
        found = _ARRAY.match(member.type.replace(" ", ""))
        basic = _basic(found.group(1)) if found else None
        if found is None or basic is None:
            return BlockLayout(block.name, block.instance, 0, (), f"member '{member.name}' has type '{member.type}', "
                               "which shaderlab cannot lay out (only scalars, vectors, matrices and their arrays)")
        sizes = [int(n) for n in re.findall(r"\[(\d+)\]", found.group(2))]
        count = 1
        for n in sizes:
            count *= n
        columns, rows, kind = basic
        if columns > 1:  # a matrix: an array of column vectors, each padded to a vec4
            column_stride = 16
            element = columns * column_stride
            alignment = 16
        else:
            column_stride = 0
            element = 4 * rows
            alignment = 4 if rows == 1 else 8 if rows == 2 else 16
        array = bool(sizes)
        if array:  # array elements are padded to a vec4
            alignment = 16
            element = _round(element, 16)
        offset = _round(offset, alignment)
        members.append(BlockMember(member.name, found.group(1), offset, count, element, columns, rows,
                                   column_stride, kind))
        offset += element * count
        if array or columns > 1:
            offset = _round(offset, 16)
    return BlockLayout(block.name, block.instance, _round(offset, 16), tuple(members))

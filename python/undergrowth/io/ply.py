"""Stanford ``.ply`` files: the ``vertex`` element, ascii or binary, with any scalar properties.

Properties x, y, z become ``Frame.points``, every other vertex property a field under its own
name. Elements before ``vertex`` (rare) are skipped, list properties included; a list
property inside ``vertex`` itself is refused. PLY clouds carry no column index.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from undergrowth.io.base import DataError, Frame, atomic_write, check_index, read_bytes

__all__ = ["PlyLoader", "read_ply", "write_ply"]

_TYPES = {
    "char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1",
    "short": "i2", "int16": "i2", "ushort": "u2", "uint16": "u2",
    "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
    "float": "f4", "float32": "f4", "double": "f8", "float64": "f8",
}  # fmt: skip
_NAMES = {"i1": "char", "u1": "uchar", "i2": "short", "u2": "ushort", "i4": "int"}
_NAMES.update({"u4": "uint", "f4": "float", "f8": "double"})
_FORMATS = {"ascii": "", "binary_little_endian": "<", "binary_big_endian": ">"}


@dataclass
class _Element:
    name: str
    count: int
    #: in file order: name, numpy code of the value (of the items for a list), and the
    #: numpy code of a list's length (None for a scalar)
    props: list[tuple[str, str, str | None]] = field(default_factory=list)

    @property
    def lists(self) -> list[str]:
        return [name for name, _, count in self.props if count is not None]


def _type(word: str, path: Path) -> str:
    code = _TYPES.get(word)
    if code is None:
        raise DataError(f"{path}: unknown PLY property type {word!r}")
    return code


def _parse_header(raw: bytes, path: Path) -> tuple[str, list[_Element], int]:
    end = raw.find(b"end_header")
    if not raw.startswith(b"ply") or end < 0:
        raise DataError(f"{path}: not a PLY file (no 'ply' magic or no end_header)")
    offset = raw.index(b"\n", end) + 1 if b"\n" in raw[end:] else len(raw)
    fmt, elements = None, []
    for line in raw[:end].decode("ascii", errors="replace").splitlines()[1:]:
        words = line.split()
        if not words or words[0] in ("comment", "obj_info"):
            continue
        if words[0] == "format":
            fmt = words[1] if len(words) > 1 else ""
        elif words[0] == "element" and len(words) == 3 and words[2].isdigit():
            elements.append(_Element(words[1], int(words[2])))
        elif words[0] == "property" and elements and len(words) == 5 and words[1] == "list":
            elements[-1].props.append((words[4], _type(words[3], path), _type(words[2], path)))
        elif words[0] == "property" and elements and len(words) == 3:
            elements[-1].props.append((words[2], _type(words[1], path), None))
        else:
            raise DataError(f"{path}: cannot read the PLY header line {line.strip()!r}")
    if fmt not in _FORMATS:
        raise DataError(f"{path}: PLY format {fmt!r} is not one of {', '.join(_FORMATS)}")
    return fmt, elements, offset


def _skip_binary(body: memoryview, pos: int, el: _Element, order: str, path: Path) -> int:
    """Walks over the items of an element that precedes ``vertex`` and returns the offset."""
    if not el.lists:
        return pos + el.count * sum(np.dtype(code).itemsize for _, code, _ in el.props)
    for _ in range(el.count):  # each list has its own length: item by item
        if pos > len(body):
            raise DataError(f"{path}: element {el.name!r} is cut off")
        for _, code, count_code in el.props:
            if count_code is None:
                pos += np.dtype(code).itemsize
                continue
            size = np.dtype(count_code).itemsize
            if pos + size > len(body):
                raise DataError(f"{path}: element {el.name!r} is cut off")
            n = int(np.frombuffer(body, dtype=order + count_code, count=1, offset=pos)[0])
            if n < 0:
                raise DataError(f"{path}: element {el.name!r} has a list of length {n}")
            pos += size + n * np.dtype(code).itemsize
    return pos


def _vertex_dtype(el: _Element, order: str, path: Path) -> np.dtype:
    names = [name for name, _, _ in el.props]
    if not names:
        raise DataError(f"{path}: the vertex element has no properties")
    if len(set(names)) != len(names):
        raise DataError(f"{path}: vertex properties repeat a name: {' '.join(names)}")
    return np.dtype([(name, (order or "<") + code) for name, code, _ in el.props])


def read_ply(path: str | os.PathLike[str]) -> np.ndarray:
    """The vertex element of a PLY file as a structured array (one record per vertex)."""
    p = Path(path)
    raw = read_bytes(p, "PLY file")
    fmt, elements, offset = _parse_header(raw, p)
    names = [e.name for e in elements]
    if "vertex" not in names:
        raise DataError(f"{p}: no vertex element (elements: {', '.join(names) or 'none'})")
    k = names.index("vertex")
    vertex = elements[k]
    if vertex.lists:
        raise DataError(f"{p}: list property {vertex.lists[0]!r} in the vertex element")
    order = _FORMATS[fmt]
    dtype = _vertex_dtype(vertex, order, p)
    body = memoryview(raw)[offset:]
    if fmt == "ascii":
        return _ascii_vertices(body, elements[:k], vertex, dtype, p)
    pos = 0
    for el in elements[:k]:
        pos = _skip_binary(body, pos, el, order, p)
    if pos + vertex.count * dtype.itemsize > len(body):
        raise DataError(
            f"{p}: {max(0, len(body) - pos)} bytes of vertex data, expected {vertex.count} x "
            f"{dtype.itemsize}; the file is truncated or the vertex count is wrong"
        )
    cloud = np.frombuffer(body, dtype=dtype, count=vertex.count, offset=pos)
    return cloud.astype(dtype.newbyteorder("=")) if order == ">" else cloud


def _ascii_vertices(
    body: memoryview, before: list[_Element], vertex: _Element, dtype: np.dtype, path: Path
) -> np.ndarray:
    lines = bytes(body).splitlines()
    first = sum(e.count for e in before)
    rows = lines[first : first + vertex.count]
    if len(rows) < vertex.count:
        raise DataError(f"{path}: {len(rows)} vertex lines, the header declares {vertex.count}")
    tokens = np.array(b" ".join(rows).split())
    if tokens.size != vertex.count * len(vertex.props):
        raise DataError(
            f"{path}: {tokens.size} vertex values, expected {vertex.count} x {len(vertex.props)}"
        )
    table = tokens.reshape(vertex.count, len(vertex.props))
    out = np.empty(vertex.count, dtype=dtype)
    for j, (name, *_) in enumerate(vertex.props):
        try:
            out[name] = table[:, j].astype(dtype[name])
        except (ValueError, OverflowError) as e:
            raise DataError(
                f"{path}: property {name!r} holds a value that is no number ({e})"
            ) from None
    return out


def write_ply(
    path: str | os.PathLike[str],
    points: np.ndarray,
    fields: Mapping[str, np.ndarray] | None = None,
    fmt: str = "binary_little_endian",
) -> Path:
    """Writes a vertex-only PLY atomically: x, y, z and one scalar property per field."""
    pts = np.asarray(points)
    if pts.ndim != 2 or pts.shape[1] != 3 or pts.dtype.kind != "f":
        raise ValueError(f"points must be an (N, 3) float array, got {pts.shape} {pts.dtype}")
    if fmt not in _FORMATS:
        raise ValueError(f"fmt must be one of {', '.join(_FORMATS)}, got {fmt!r}")
    order = _FORMATS[fmt] or "<"
    cols = {"x": pts[:, 0], "y": pts[:, 1], "z": pts[:, 2], **dict(fields or {})}
    items = []
    for name, values in cols.items():
        v = np.asarray(values)
        code = v.dtype.str[1:]
        if v.shape != (pts.shape[0],) or code not in _NAMES or not name.isidentifier():
            raise ValueError(f"field {name!r}: needs an (N,) array of a PLY type, got {v.dtype}")
        items.append((name, order + code))
    cloud = np.empty(pts.shape[0], dtype=items)
    for name, values in cols.items():
        cloud[name] = values
    header = ["ply", f"format {fmt} 1.0", f"element vertex {len(cloud)}"]
    header += [f"property {_NAMES[cloud.dtype[n].str[1:]]} {n}" for n in cloud.dtype.names]
    with atomic_write(path, "wb") as f:
        f.write(("\n".join([*header, "end_header"]) + "\n").encode("ascii"))
        if fmt == "ascii":
            for row in cloud.tolist():
                f.write((" ".join(repr(v) for v in row) + "\n").encode("ascii"))
        else:
            f.write(cloud.tobytes())
    return Path(path)


class PlyLoader:
    """One ``.ply`` file, or a folder of them in name order, one frame per file."""

    name = "ply"
    pose_source = "none"

    def __init__(self, path: str | os.PathLike[str]) -> None:
        p = Path(path)
        self.path = p
        if p.is_dir():
            self.files = sorted(p.glob("*.ply"))
            if not self.files:
                raise DataError(f"{p}: the folder holds no .ply files")
        elif p.is_file():
            self.files = [p]
        else:
            raise DataError(f"{p}: no such PLY file or folder")

    def __len__(self) -> int:
        return len(self.files)

    def __getitem__(self, i: int) -> Frame:
        path = self.files[check_index(i, len(self.files), self.path)]
        cloud = read_ply(path)
        names = cloud.dtype.names
        if not {"x", "y", "z"} <= set(names):
            raise DataError(f"{path}: vertex properties {' '.join(names)} lack x, y and z")
        points = np.stack([cloud["x"], cloud["y"], cloud["z"]], axis=1)
        if points.dtype.kind != "f":
            points = points.astype(np.float64)
        fields = {n: cloud[n] for n in names if n not in ("x", "y", "z")}
        return Frame(points=points, fields=fields, name=path.stem)

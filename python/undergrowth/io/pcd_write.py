"""Writing PCL ``.pcd`` files (v0.7) in any of the three encodings; reading: ``io.pcd``."""

from __future__ import annotations

import os
import re
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from undergrowth.io import lzf
from undergrowth.io.base import atomic_write

__all__ = ["write_pcd"]

_DATA = ("ascii", "binary", "binary_compressed")


def _pcd_fields(points: np.ndarray, fields: Mapping[str, np.ndarray]) -> np.dtype:
    points = np.asarray(points)
    items = [(axis, points.dtype.str) for axis in ("x", "y", "z")]
    for name, values in fields.items():
        v = np.asarray(values)
        if v.dtype.kind not in "fiub" or v.dtype.itemsize not in (1, 2, 4, 8):
            raise ValueError(f"field {name!r}: dtype {v.dtype} has no PCD type")
        if v.dtype.kind == "f" and v.dtype.itemsize < 4:
            raise ValueError(f"field {name!r}: PCD floats are 4 or 8 bytes, got {v.dtype}")
        code = "u1" if v.dtype.kind == "b" else v.dtype.str.lstrip("<>|=")
        items.append((name, "<" + code, v.shape[1:]) if v.ndim > 1 else (name, "<" + code))
    return np.dtype(items)


def write_pcd(
    path: str | os.PathLike[str],
    points: np.ndarray,
    fields: Mapping[str, np.ndarray] | None = None,
    data: str = "binary",
    width: int | None = None,
    height: int = 1,
) -> Path:
    """Writes a PCD v0.7 file atomically. ``points`` (N, 3) float32/float64; ``fields`` maps
    a name to an (N,) or (N, k) array; ``width`` x ``height`` = N for an organised cloud."""
    fields = dict(fields or {})
    pts = np.asarray(points)
    if pts.ndim != 2 or pts.shape[1] != 3 or pts.dtype.kind != "f":
        raise ValueError(f"points must be an (N, 3) float array, got {pts.shape} {pts.dtype}")
    if data not in _DATA:
        raise ValueError(f"data must be one of {', '.join(_DATA)}, got {data!r}")
    for name in fields:
        if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name) or name in ("x", "y", "z"):
            raise ValueError(f"field name {name!r} cannot be written to a PCD header")
    n = pts.shape[0]
    width = n if width is None else width
    if width * height != n:
        raise ValueError(f"WIDTH x HEIGHT = {width} x {height} is not {n} points")
    dtype = _pcd_fields(pts, fields)
    cloud = np.empty(n, dtype=dtype)
    for i, axis in enumerate("xyz"):
        cloud[axis] = pts[:, i]
    for name, values in fields.items():
        cloud[name] = values
    with atomic_write(path, "wb") as f:
        f.write(_header_text(dtype, width, height, n, data).encode("ascii"))
        f.write(_body(cloud, data))
    return Path(path)


def _header_text(dtype: np.dtype, width: int, height: int, n: int, data: str) -> str:
    subs = [dtype[name] for name in dtype.names]
    kinds = {"f": "F", "u": "U", "i": "I"}
    return (
        "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
        f"FIELDS {' '.join(dtype.names)}\n"
        f"SIZE {' '.join(str(s.base.itemsize) for s in subs)}\n"
        f"TYPE {' '.join(kinds[s.base.kind] for s in subs)}\n"
        f"COUNT {' '.join(str(int(np.prod(s.shape)) if s.shape else 1) for s in subs)}\n"
        f"WIDTH {width}\nHEIGHT {height}\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA {data}\n"
    )


def _body(cloud: np.ndarray, data: str) -> bytes:
    if data == "binary":
        return cloud.tobytes()
    if data == "binary_compressed":
        raw = b"".join(np.ascontiguousarray(cloud[name]).tobytes() for name in cloud.dtype.names)
        packed = lzf.compress(raw)
        return np.array([len(packed), len(raw)], dtype="<u4").tobytes() + packed
    n = len(cloud)
    columns = [
        _ascii_column(cloud[name].reshape(n, -1) if n else None) for name in cloud.dtype.names
    ]
    if n == 0:
        return b""
    table = np.concatenate(columns, axis=1)
    return "".join(" ".join(row) + "\n" for row in table).encode("ascii")


def _ascii_column(values: np.ndarray | None) -> np.ndarray | None:
    """Text of each value; floats in the shortest form that reads back exactly."""
    if values is None:
        return None
    fmt = (lambda x: repr(float(x))) if values.dtype.kind == "f" else str
    return np.vectorize(fmt, otypes=[object])(values)

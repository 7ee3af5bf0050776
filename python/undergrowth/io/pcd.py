"""PCL ``.pcd`` files (v0.7): ascii, binary and binary_compressed, any field layout.

Fields x, y, z become ``Frame.points``; every other field goes to ``Frame.fields`` under its
own name (COUNT > 1 gives an (N, COUNT) array; padding fields named ``_`` are skipped).
Organised clouds (HEIGHT > 1) are stored row by row, so point ``i`` lies in column
``i % WIDTH`` and row ``i // WIDTH``: ``Frame.column`` is that column and ``fields["row"]``
that row. For a spinning LiDAR written the usual way (an Ouster's 1875 x 128, say) a column
is one azimuth and a row one beam. Pixels without a return (x, y or z not finite, or all three
exactly 0, as Ouster drivers write them) are dropped, their file positions kept in
``fields["index"]``, unless ``keep_invalid=True`` (then they are NaN). ``Frame.stamp`` is the
smallest ``timestamp`` field value of the returns when there is such a field, else 0.
"""

from __future__ import annotations

import logging
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from undergrowth.io import lzf
from undergrowth.io.base import (
    DataError,
    Frame,
    check_index,
    drop_no_returns,
    read_bytes,
    returns,
)

__all__ = ["PcdHeader", "PcdLoader", "parse_header", "read_pcd", "to_frame"]

log = logging.getLogger(__name__)

_TYPES = {("F", 4): "f4", ("F", 8): "f8"}
_TYPES.update({("U", s): f"u{s}" for s in (1, 2, 4, 8)})
_TYPES.update({("I", s): f"i{s}" for s in (1, 2, 4, 8)})
_DATA = ("ascii", "binary", "binary_compressed")
_MAX_RECORD = 1 << 20  # [bytes] per point; a larger SIZE x COUNT is a corrupt header
_MAX_HEADER = 64 * 1024  # bytes: a header longer than this is not a PCD header


@dataclass
class PcdHeader:
    """The header lines of a PCD file that decide the layout of its data."""

    fields: list[str]
    sizes: list[int]
    types: list[str]
    counts: list[int]
    width: int
    height: int
    points: int
    data: str
    viewpoint: tuple[float, ...] = (0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)

    def dtype(self, path: Path) -> np.dtype:
        """The packed little-endian record of one point."""
        items = []
        for name, size, typ, count in zip(
            self.fields, self.sizes, self.types, self.counts, strict=True
        ):
            code = _TYPES.get((typ, size))
            if code is None:
                raise DataError(
                    f"{path}: field {name!r} has TYPE {typ} SIZE {size}, not a PCD type"
                )
            items.append((name, "<" + code, (count,)) if count > 1 else (name, "<" + code))
        names = [n for n, *_ in items]
        items = [(f"_pad{i}" if n == "_" else n, *rest) for i, (n, *rest) in enumerate(items)]
        if len(set(names) - {"_"}) != len([n for n in names if n != "_"]):
            raise DataError(f"{path}: FIELDS repeats a name: {' '.join(names)}")
        return np.dtype(items)


def _split_header(raw: bytes, path: Path) -> tuple[dict[str, list[str]], int]:
    """Header keywords -> values, and the byte offset where the data starts."""
    keys: dict[str, list[str]] = {}
    pos = 0
    while True:
        end = raw.find(b"\n", pos)
        if end < 0 or end > _MAX_HEADER:
            raise DataError(f"{path}: no DATA line in the header; not a PCD file or truncated")
        line = raw[pos:end].decode("ascii", errors="replace").strip()
        pos = end + 1
        if not line or line.startswith("#"):
            continue
        key, *values = line.split()
        keys[key.upper()] = values
        if key.upper() == "DATA":
            return keys, pos


def _ints(keys: dict[str, list[str]], key: str, path: Path) -> list[int]:
    try:
        return [int(v) for v in keys[key]]
    except KeyError:
        raise DataError(f"{path}: the header has no {key} line") from None
    except ValueError:
        raise DataError(f"{path}: {key} {' '.join(keys[key])} is not a list of integers") from None


def parse_header(raw: bytes, path: Path) -> tuple[PcdHeader, int]:
    """The header and the offset of the data; DataError naming the bad line."""
    keys, offset = _split_header(raw, path)
    fields = keys.get("FIELDS")
    if not fields:
        raise DataError(f"{path}: the header has no FIELDS line")
    n = len(fields)
    sizes = _ints(keys, "SIZE", path)
    types = [t.upper() for t in keys.get("TYPE", [])]
    counts = _ints(keys, "COUNT", path) if "COUNT" in keys else [1] * n
    for key, values in (("SIZE", sizes), ("TYPE", types), ("COUNT", counts)):
        if len(values) != n:
            raise DataError(f"{path}: {key} has {len(values)} entries for {n} FIELDS")
    for name, typ in zip(fields, types, strict=True):
        if typ not in "FUI" or len(typ) != 1:
            raise DataError(f"{path}: field {name!r} has unknown TYPE {typ!r} (F, U or I)")
    if any(c < 1 for c in counts):
        raise DataError(f"{path}: COUNT {' '.join(map(str, counts))} has an entry below 1")
    record = sum(size * count for size, count in zip(sizes, counts, strict=True))
    if record > _MAX_RECORD:
        raise DataError(
            f"{path}: SIZE x COUNT gives {record} bytes per point, more than {_MAX_RECORD}; "
            "a corrupt header"
        )
    width = _count(keys, "WIDTH", path, None)
    height = _count(keys, "HEIGHT", path, 1)
    points = _count(keys, "POINTS", path, width * height)
    if points != width * height:
        raise DataError(f"{path}: POINTS {points} is not WIDTH x HEIGHT = {width} x {height}")
    data = keys["DATA"][0].lower() if keys["DATA"] else ""
    if data not in _DATA:
        raise DataError(f"{path}: DATA {data!r} is not one of {', '.join(_DATA)}")
    header = PcdHeader(fields, sizes, types, counts, width, height, points, data)
    if "VIEWPOINT" in keys and len(keys["VIEWPOINT"]) == 7:
        try:
            header.viewpoint = tuple(float(v) for v in keys["VIEWPOINT"])
        except ValueError:
            raise DataError(
                f"{path}: VIEWPOINT {' '.join(keys['VIEWPOINT'])} is not 7 numbers"
            ) from None
    return header, offset


def _count(keys: dict[str, list[str]], key: str, path: Path, default: int | None) -> int:
    """A header line holding one integer >= 0 (WIDTH, HEIGHT, POINTS)."""
    if key not in keys and default is not None:
        return default
    values = _ints(keys, key, path)
    if len(values) != 1 or values[0] < 0:
        raise DataError(f"{path}: {key} {' '.join(keys[key])} is not one integer >= 0")
    return values[0]


def _ascii(body: bytes, header: PcdHeader, dtype: np.dtype, path: Path) -> np.ndarray:
    tokens = np.array(body.split())
    per_point = sum(header.counts)
    if tokens.size != header.points * per_point:
        raise DataError(
            f"{path}: {tokens.size} values in the ascii data, expected POINTS {header.points} x "
            f"{per_point}; the file is truncated or POINTS is wrong"
        )
    table = tokens.reshape(header.points, per_point)
    out = np.empty(header.points, dtype=dtype)
    col = 0
    for name, count in zip(dtype.names, header.counts, strict=True):
        try:
            values = table[:, col : col + count].astype(dtype[name].base)
        except (ValueError, OverflowError) as e:
            raise DataError(
                f"{path}: field {name!r} holds a value that is no number ({e})"
            ) from None
        out[name] = values[:, 0] if count == 1 else values
        col += count
    return out


def _binary(body: bytes, header: PcdHeader, dtype: np.dtype, path: Path) -> np.ndarray:
    need = header.points * dtype.itemsize
    if len(body) < need:
        raise DataError(
            f"{path}: {len(body)} bytes of binary data, expected POINTS {header.points} x "
            f"{dtype.itemsize}; the file is truncated or POINTS is wrong"
        )
    return np.frombuffer(body, dtype=dtype, count=header.points)


def _compressed(body: bytes, header: PcdHeader, dtype: np.dtype, path: Path) -> np.ndarray:
    if len(body) < 8:
        raise DataError(f"{path}: binary_compressed data is cut off before its sizes")
    csize, usize = np.frombuffer(body[:8], dtype="<u4")
    if usize != header.points * dtype.itemsize:
        raise DataError(
            f"{path}: compressed data expands to {usize} bytes, but POINTS {header.points} x "
            f"{dtype.itemsize} bytes are declared"
        )
    if usize > 1024 + 256 * int(csize):  # LZF expands at most ~132-fold
        raise DataError(f"{path}: {csize} compressed bytes cannot expand to {usize}")
    if len(body) < 8 + csize:
        raise DataError(f"{path}: {len(body) - 8} bytes of compressed data, {csize} declared")
    try:
        raw = lzf.decompress(body[8 : 8 + int(csize)], int(usize))
    except lzf.LzfError as e:
        raise DataError(f"{path}: corrupt LZF data: {e}") from None
    # Stored field by field (all x, then all y, ...); each field's block is contiguous.
    out = np.empty(header.points, dtype=dtype)
    pos = 0
    for name in dtype.names:
        sub = dtype[name]
        block = header.points * sub.itemsize
        out[name] = np.frombuffer(raw, dtype=sub, count=header.points, offset=pos)
        pos += block
    return out


def read_pcd(path: str | os.PathLike[str]) -> tuple[np.ndarray, PcdHeader]:
    """The points of a PCD file as a structured array (one record per point) and its header."""
    p = Path(path)
    raw = read_bytes(p, "PCD file")
    header, offset = parse_header(raw, p)
    dtype = header.dtype(p)
    reader = {"ascii": _ascii, "binary": _binary, "binary_compressed": _compressed}[header.data]
    return reader(raw[offset:], header, dtype, p), header


def to_frame(cloud: np.ndarray, header: PcdHeader, path: Path, keep_invalid: bool = False) -> Frame:
    """Splits a structured cloud into points, fields and column (see the module doc)."""
    names = cloud.dtype.names
    if not {"x", "y", "z"} <= set(names):
        raise DataError(f"{path}: fields {' '.join(names)} lack x, y and z")
    if any(cloud.dtype[a].shape for a in "xyz"):
        raise DataError(f"{path}: x, y and z must have COUNT 1")
    points = np.stack([cloud["x"], cloud["y"], cloud["z"]], axis=1)
    if points.dtype.kind != "f":
        points = points.astype(np.float64)
    extra = {n: cloud[n] for n in names if n not in ("x", "y", "z") and not n.startswith("_pad")}
    column = None
    if header.height > 1:
        idx = np.arange(header.points)
        column = (idx % header.width).astype(np.int32)
        extra["row"] = (idx // header.width).astype(np.int32)
    stamp = 0.0
    if "timestamp" in extra and extra["timestamp"].ndim == 1 and (valid := returns(points)).any():
        stamp = float(np.min(extra["timestamp"][valid]))
    points, extra, column = drop_no_returns(points, extra, column, keep_invalid)
    return Frame(points=points, fields=extra, stamp=stamp, column=column, name=path.stem)


class PcdLoader:
    """One ``.pcd`` file, or a folder of them in name order, one frame per file.

    Args:
        path: a ``.pcd`` file or a folder holding ``*.pcd``.
        keep_invalid: keep points with non-finite x, y, z (as NaN) instead of dropping them.
    """

    name = "pcd"
    pose_source = "none"

    def __init__(self, path: str | os.PathLike[str], keep_invalid: bool = False) -> None:
        p = Path(path)
        self.path = p
        self.keep_invalid = keep_invalid
        if p.is_dir():
            self.files = sorted(p.glob("*.pcd"))
            if not self.files:
                raise DataError(f"{p}: the folder holds no .pcd files")
        elif p.is_file():
            self.files = [p]
        else:
            raise DataError(f"{p}: no such PCD file or folder")

    def __len__(self) -> int:
        return len(self.files)

    def __getitem__(self, i: int) -> Frame:
        path = self.files[check_index(i, len(self.files), self.path)]
        cloud, header = read_pcd(path)
        return to_frame(cloud, header, path, self.keep_invalid)

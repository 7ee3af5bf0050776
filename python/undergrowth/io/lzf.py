"""LZF (liblzf) in pure Python, as PCD ``binary_compressed`` uses it.

The stream is a sequence of tokens. A control byte ``c < 32`` starts a literal run of
``c + 1`` bytes; otherwise ``c >> 5`` is a length (7 means "add the next byte") and the low
five bits with the next byte give a back-reference: copy ``length + 2`` bytes from
``offset + 1`` bytes back in the output, the copy overlapping itself when it is longer than
the distance (run-length coding).

Decompression walks the tokens in Python but copies with slices: about 0.25 s for an
Ouster-128 frame (6.5 MB), no compiled dependency. The compressor is a plain greedy one over
a table of 3-byte prefixes (about 1.5 MB/s): enough for test files and small clouds.
"""

from __future__ import annotations

import logging

__all__ = ["LzfError", "compress", "decompress"]

log = logging.getLogger(__name__)

_MAX_LITERAL = 32  # bytes per literal run
_MAX_OFFSET = 8192  # bytes back a reference may reach
_MAX_REF = 264  # bytes one reference may copy (7 + 255 + 2)


class LzfError(ValueError):
    """The stream is not valid LZF or does not expand to the expected size."""


def decompress(data: bytes | bytearray | memoryview, size: int) -> bytes:
    """Expands an LZF stream that must give exactly ``size`` bytes."""
    data = bytes(data)
    out = bytearray()
    i, n = 0, len(data)
    while i < n:
        ctrl = data[i]
        i += 1
        if ctrl < 32:  # literal run
            end = i + ctrl + 1
            if end > n:
                raise LzfError(f"literal run at byte {i - 1} passes the end of the stream")
            out += data[i:end]
            i = end
            continue
        length = ctrl >> 5
        if length == 7:
            if i >= n:
                raise LzfError(f"back-reference at byte {i - 1} is cut off")
            length += data[i]
            i += 1
        if i >= n:
            raise LzfError(f"back-reference at byte {i - 1} is cut off")
        dist = ((ctrl & 0x1F) << 8) + data[i] + 1
        i += 1
        length += 2
        start = len(out) - dist
        if start < 0:
            raise LzfError(f"back-reference at byte {i - 2} points before the start of the output")
        if dist >= length:
            out += out[start : start + length]
        else:  # overlapping copy repeats the last `dist` bytes
            reps = -(-length // dist)
            out += (out[start:] * reps)[:length]
        if len(out) > size:
            raise LzfError(f"expands to more than {size} bytes")
    if len(out) != size:
        raise LzfError(f"expands to {len(out)} bytes, not {size}")
    return bytes(out)


def _literals(out: bytearray, data: bytes, begin: int, end: int) -> None:
    for s in range(begin, end, _MAX_LITERAL):
        e = min(end, s + _MAX_LITERAL)
        out.append(e - s - 1)
        out += data[s:e]


def _reference(out: bytearray, length: int, dist: int) -> None:
    length -= 2
    dist -= 1
    if length < 7:
        out.append((length << 5) | (dist >> 8))
    else:
        out.append((7 << 5) | (dist >> 8))
        out.append(length - 7)
    out.append(dist & 0xFF)


def compress(data: bytes | bytearray | memoryview) -> bytes:
    """An LZF stream of ``data`` (greedy matching over a table of 3-byte prefixes)."""
    data = bytes(data)
    n = len(data)
    out = bytearray()
    table: dict[bytes, int] = {}
    lit = 0  # start of the pending literal run
    i = 0
    while i + 2 < n:
        key = data[i : i + 3]
        ref = table.get(key)
        table[key] = i
        if ref is None or i - ref > _MAX_OFFSET:
            i += 1
            continue
        length = 3
        limit = min(_MAX_REF, n - i)
        while length < limit and data[ref + length] == data[i + length]:
            length += 1
        _literals(out, data, lit, i)
        _reference(out, length, i - ref)
        i += length
        lit = i
    _literals(out, data, lit, n)
    return bytes(out)

"""Argument checks at the Python edge: clear errors naming the argument, no silent copies."""

from __future__ import annotations

from typing import Any

import numpy as np


def as_points(points: Any, name: str = "points") -> np.ndarray:
    """An (N, 3) float32 or float64 array; other real dtypes are converted, strides are kept."""
    try:
        a = np.asarray(points)
    except (ValueError, TypeError) as e:
        raise ValueError(f"{name}: cannot be read as an (N, 3) array ({e})") from None
    if a.dtype.kind not in "fiu" or a.dtype == np.bool_:
        raise TypeError(f"{name}: expected a real numeric array, got dtype {a.dtype}")
    if a.ndim != 2 or a.shape[1] != 3:
        raise ValueError(f"{name}: expected shape (N, 3), got {a.shape}")
    if a.dtype not in (np.float32, np.float64) or not a.dtype.isnative:
        a = a.astype(np.float64)
    return a


def as_vector3(value: Any, name: str) -> np.ndarray:
    """A finite (3,) float64 vector."""
    try:
        v = np.asarray(value, dtype=np.float64)
    except (ValueError, TypeError) as e:
        raise ValueError(f"{name}: expected 3 numbers ({e})") from None
    if v.shape != (3,):
        raise ValueError(f"{name}: expected shape (3,), got {v.shape}")
    if not np.all(np.isfinite(v)):
        raise ValueError(f"{name}: must be finite, got {v.tolist()}")
    return np.ascontiguousarray(v)


def as_columns(column: Any, n: int, name: str = "column") -> np.ndarray:
    """An (N,) int32 array of column ids, one per point."""
    c = np.asarray(column)
    if c.dtype.kind not in "iu":
        raise TypeError(f"{name}: expected an integer array, got dtype {c.dtype}")
    if c.shape != (n,):
        raise ValueError(f"{name}: expected shape ({n},), one id per point, got {c.shape}")
    if c.dtype != np.int32 or not c.dtype.isnative:
        if c.size and (c.min() < np.iinfo(np.int32).min or c.max() > np.iinfo(np.int32).max):
            raise ValueError(f"{name}: ids must fit in int32")
        c = c.astype(np.int32)
    return c


def as_pose(value: Any, name: str) -> np.ndarray:
    """A finite, rigid 4x4 homogeneous transform as float64."""
    try:
        m = np.asarray(value, dtype=np.float64)
    except (ValueError, TypeError) as e:
        raise ValueError(f"{name}: expected a 4x4 matrix ({e})") from None
    if m.shape != (4, 4):
        raise ValueError(f"{name}: expected shape (4, 4), got {m.shape}")
    if not np.isfinite(m).all():
        raise ValueError(f"{name}: must be finite")
    # np.allclose's tolerances (atol + 1e-5 * |expected|), without its overhead: the closed
    # loop checks a few poses per scan.
    if not (np.abs(m[3] - _LAST_ROW) <= _LAST_ROW_TOL).all():
        raise ValueError(f"{name}: last row must be [0, 0, 0, 1], got {m[3].tolist()}")
    r = m[:3, :3]
    (a, b, c), (d, e, f), (g, h, i) = r.tolist()
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    if not (np.abs(r.T @ r - _EYE3) <= _EYE3_TOL).all() or det < 0.0:
        raise ValueError(f"{name}: rotation part is not a rotation (R^T R != I or det < 0)")
    return m


_LAST_ROW = np.array([0.0, 0.0, 0.0, 1.0])
_LAST_ROW_TOL = 1e-9 + 1e-5 * _LAST_ROW
_EYE3 = np.eye(3)
_EYE3_TOL = 1e-5 + 1e-5 * _EYE3

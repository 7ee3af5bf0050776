"""KITTI / SemanticKITTI files: ``.bin`` scans and ``.label`` files."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

__all__ = ["encode_labels", "read_bin", "read_label", "write_label"]


class KittiFormatError(ValueError):
    """A KITTI file is missing, truncated or not what its name says."""


def read_bin(path: str | os.PathLike[str]) -> np.ndarray:
    """A Velodyne scan: (N, 4) float32 x, y, z, remission in the sensor frame [m]."""
    p = Path(path)
    try:
        size = p.stat().st_size
    except OSError as e:
        raise KittiFormatError(f"{p}: cannot read scan ({e.strerror})") from None
    if size % 16 != 0:
        raise KittiFormatError(
            f"{p}: {size} bytes is not a whole number of points (16 bytes each: float32 x, y, "
            "z, remission); the file is truncated or not a KITTI scan"
        )
    return np.fromfile(p, dtype="<f4").reshape(-1, 4)


def read_label(path: str | os.PathLike[str], n_points: int | None = None) -> np.ndarray:
    """A ``.label`` file: (N,) uint32, class in the low 16 bits, instance in the high 16."""
    p = Path(path)
    try:
        size = p.stat().st_size
    except OSError as e:
        raise KittiFormatError(f"{p}: cannot read labels ({e.strerror})") from None
    if size % 4 != 0:
        raise KittiFormatError(f"{p}: {size} bytes is not a whole number of uint32 labels")
    labels = np.fromfile(p, dtype="<u4")
    if n_points is not None and labels.shape[0] != n_points:
        raise KittiFormatError(f"{p}: {labels.shape[0]} labels for a scan of {n_points} points")
    return labels


def encode_labels(semantic: np.ndarray, instance: np.ndarray | None = None) -> np.ndarray:
    """SemanticKITTI layout: semantic id in the low 16 bits, instance id in the high 16."""
    sem = np.asarray(semantic).astype(np.uint32) & 0xFFFF
    if instance is None:
        return sem
    inst = np.asarray(instance).astype(np.int64)
    return sem | ((np.clip(inst, 0, 0xFFFF).astype(np.uint32)) << 16)


def write_label(path: str | os.PathLike[str], labels: np.ndarray) -> Path:
    """Writes uint32 labels atomically (temporary file, then rename)."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    tmp = p.with_name(f".{p.name}.tmp")
    np.asarray(labels, dtype="<u4").tofile(tmp)
    os.replace(tmp, p)
    return p

"""Files of simulated scans and truth maps: ``.npz`` archives and KITTI ``.bin`` + ``.label``.

A scan's ``.npz`` holds every array of :class:`Scan` plus ``pose``, ``sensor`` and
``materials``; :func:`load_scan` reads it back. The KITTI pair holds float32 x, y, z
(sensor frame) and the material's reflectivity as remission, and per point a uint32 label
with the truth class (``ug.Obstacle``) in the low 16 bits and the instance (object index + 1,
0 for ground and grass) in the high 16, SemanticKITTI's layout.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from undergrowth.io.kitti import encode_labels, write_label
from undergrowth.sim.results import Scan, TruthMap

__all__ = ["load_scan", "load_truth", "save_kitti", "save_scan", "save_truth"]

_SCAN_ARRAYS = ("points", "material", "truth", "column", "ring", "time", "range", "pan", "object")


def _atomic_npz(path: Path, **arrays) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp.npz")
    np.savez_compressed(tmp, **arrays)
    os.replace(tmp, path)
    return path


def save_scan(path: str | os.PathLike[str], scan: Scan) -> Path:
    arrays = {k: getattr(scan, k) for k in _SCAN_ARRAYS}
    return _atomic_npz(
        Path(path),
        **arrays,
        pose=scan.pose,
        sensor=np.array(scan.sensor),
        materials=np.array(scan.materials),
    )


def load_scan(path: str | os.PathLike[str]) -> Scan:
    with np.load(Path(path)) as d:
        arrays = {k: d[k] for k in _SCAN_ARRAYS}
        return Scan(
            **arrays,
            pose=d["pose"],
            sensor=str(d["sensor"]),
            materials=tuple(str(m) for m in d["materials"]),
        )


def save_truth(path: str | os.PathLike[str], truth: TruthMap) -> Path:
    return _atomic_npz(
        Path(path),
        origin=truth.origin,
        resolution=np.array(truth.resolution),
        **{f"layer_{k}": v for k, v in truth.layers.items()},
    )


def load_truth(path: str | os.PathLike[str]) -> TruthMap:
    with np.load(Path(path)) as d:
        layers = {k[len("layer_") :]: d[k] for k in d.files if k.startswith("layer_")}
        return TruthMap(layers, d["origin"], float(d["resolution"]))


def save_kitti(
    stem: str | os.PathLike[str], scan: Scan, reflectivity: np.ndarray
) -> tuple[Path, Path]:
    """Writes stem.bin and stem.label; reflectivity: per material id (World.reflectivity)."""
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    cloud = np.empty((len(scan), 4), dtype="<f4")
    cloud[:, :3] = scan.points
    cloud[:, 3] = np.asarray(reflectivity, dtype=np.float32)[scan.material]
    bin_path = stem.with_suffix(".bin")
    tmp = bin_path.with_name(f".{bin_path.name}.tmp")
    cloud.tofile(tmp)
    os.replace(tmp, bin_path)
    instance = np.where(scan.object >= 0, scan.object + 1, 0)
    label_path = write_label(stem.with_suffix(".label"), encode_labels(scan.truth, instance))
    return bin_path, label_path

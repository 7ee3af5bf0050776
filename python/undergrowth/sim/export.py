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


#: RELLIS-3D ontology ids for simulated returns (``save_rellis``).
RELLIS_IDS = {"dirt": 1, "grass": 3, "tree": 4, "water": 31, "bush": 19, "rubble": 34}


def rellis_labels(scan: Scan) -> np.ndarray:
    """(N,) uint32 RELLIS-3D ids of a simulated scan: terrain dirt (water where the material
    is water), grass layer grass, bushes and low leaves bush, wood and canopy tree, rock
    rubble."""
    from undergrowth import Obstacle
    from undergrowth.sim.results import GRASS_LAYER, GROUND

    names = np.array(scan.materials)[scan.material]
    out = np.full(len(scan), RELLIS_IDS["rubble"], dtype=np.uint32)
    out[names == "wood"] = RELLIS_IDS["tree"]
    out[names == "leaves"] = RELLIS_IDS["tree"]
    veg = (scan.truth == Obstacle.VEGETATION) & (scan.object >= 0)
    out[veg] = RELLIS_IDS["bush"]
    out[scan.object == GRASS_LAYER] = RELLIS_IDS["grass"]
    ground = scan.object == GROUND
    out[ground] = RELLIS_IDS["dirt"]
    out[ground & (names == "water")] = RELLIS_IDS["water"]
    return out


def save_rellis(folder: str | os.PathLike[str], frame: int, scan: Scan,
                reflectivity: np.ndarray) -> tuple[Path, Path]:  # fmt: skip
    """Writes a simulated Ouster OS1-64 frame in the RELLIS-3D layout: the range image
    ``os1_cloud_node_kitti_bin/NNNNNN.bin`` (index = column * 64 + ring, empty pixels zero)
    and ``os1_cloud_node_semantickitti_label_id/NNNNNN.label`` (``rellis_labels``)."""
    from undergrowth.io.rellis import COLUMNS, LABELS, RINGS, SCANS

    col, ring = np.asarray(scan.column), np.asarray(scan.ring)
    if len(scan) and (col.max() >= COLUMNS or ring.max() >= RINGS or col.min() < 0):
        raise ValueError(f"save_rellis: needs a {RINGS} x {COLUMNS} sensor (os1_64), got "
                         f"{scan.sensor}")  # fmt: skip
    folder = Path(folder)
    (folder / SCANS).mkdir(parents=True, exist_ok=True)
    image = np.zeros((COLUMNS * RINGS, 4), dtype="<f4")
    labels = np.zeros(COLUMNS * RINGS, dtype="<u4")  # void where nothing returned
    index = col * RINGS + ring
    image[index, :3] = scan.points
    image[index, 3] = np.asarray(reflectivity, dtype=np.float32)[scan.material]
    labels[index] = rellis_labels(scan)
    bin_path = folder / SCANS / f"{frame:06d}.bin"
    tmp = bin_path.with_name(f".{bin_path.name}.tmp")
    image.tofile(tmp)
    os.replace(tmp, bin_path)
    label_path = write_label(folder / LABELS / f"{frame:06d}.label", labels)
    return bin_path, label_path

"""KITTI / SemanticKITTI: ``.bin`` scans, ``.label`` files, and whole sequence folders.

A sequence folder holds ``velodyne/NNNNNN.bin`` and optionally ``labels/NNNNNN.label``,
``poses.txt``, ``times.txt`` and ``calib.txt``. Frames may be sparse (10 has 0, 2, 4, ...):
a frame's number is its file stem, and it picks line ``number`` of poses.txt and times.txt.

Poses: poses.txt gives ``cam0_T_cam0(i)`` in the left camera's frame; ``KittiLoader`` turns
them into the Velodyne frame, ``world_T_velo(i) = inv(Tr) @ pose_cam(i) @ Tr`` with ``Tr``
the velodyne-to-cam0 extrinsic. ``Tr`` is taken from, in this order: the ``tr`` argument, the
``Tr:`` line of calib.txt, a ``KITTI_Tr_velo_to_cam0.txt`` beside the sequence or up to two
folders above it (lines ``Tr_00_01_02: ...``, ``Tr_03: ...``, ``Tr_04_to_10: ...``), and last
``kitti_calib.PUBLISHED_TR``: the three calibrations of the KITTI odometry benchmark, one per
recording day, for sequences 00-10. Sequences 11-21 have no published fallback: their
calib.txt carries ``Tr``, or pass ``tr``.
"""

from __future__ import annotations

import logging
import os
from pathlib import Path

import numpy as np

from undergrowth.io.base import DataError, Frame, atomic_write, check_index, frame_number
from undergrowth.io.kitti_calib import find_tr, read_times, velodyne_poses
from undergrowth.io.rings import azimuth_columns, recover_rings

__all__ = [
    "KittiFormatError",
    "KittiLoader",
    "SemanticKittiLoader",
    "decode_labels",
    "encode_labels",
    "read_bin",
    "read_label",
    "write_label",
]

log = logging.getLogger(__name__)


class KittiFormatError(DataError):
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


def decode_labels(labels: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(semantic, instance), each (N,) uint16: ``label & 0xFFFF`` and ``label >> 16``."""
    lab = np.asarray(labels, dtype=np.uint32)
    return (lab & 0xFFFF).astype(np.uint16), (lab >> 16).astype(np.uint16)


def write_label(path: str | os.PathLike[str], labels: np.ndarray) -> Path:
    """Writes uint32 labels atomically (temporary file, then rename)."""
    with atomic_write(path, "wb") as f:
        f.write(np.ascontiguousarray(labels, dtype="<u4").tobytes())
    return Path(path)


def _layout(path: Path) -> tuple[Path, list[Path]]:
    """(sequence folder, scan files) for a sequence folder, a velodyne folder or a .bin."""
    if path.is_file():
        seq = path.parent.parent if path.parent.name == "velodyne" else path.parent
        return seq, [path]
    if not path.is_dir():
        raise DataError(f"{path}: no such KITTI sequence folder or .bin file")
    scans = path / "velodyne" if (path / "velodyne").is_dir() else path
    seq = path if scans != path else (path.parent if path.name == "velodyne" else path)
    files = sorted(scans.glob("*.bin"))
    if not files:
        raise DataError(f"{scans}: no .bin scans in the folder")
    return seq, files


class KittiLoader:
    """A KITTI or SemanticKITTI sequence (see the module doc), one frame per ``.bin``.

    Each frame has ``fields`` intensity (remission), ring (``rings.recover_rings``) and, with
    labels, label (uint32); ``column`` is the azimuth bin of ``columns`` per turn.

    Args:
        path: a sequence folder, its velodyne folder, or one ``.bin`` file.
        labels: True: required (DataError when missing); False: not read; None: read when
            the sequence has a labels folder.
        poses: the same for poses.txt (in the Velodyne frame, module doc).
        tr: 4x4 velodyne-to-cam0 calibration overriding the lookup.
        columns: azimuth bins per turn for ``Frame.column``.
    """

    name = "kitti"
    default_labels: bool | None = None

    def __init__(
        self,
        path: str | os.PathLike[str],
        labels: bool | None = None,
        poses: bool | None = None,
        tr: np.ndarray | None = None,
        columns: int = 2048,
    ) -> None:
        self.path = Path(path)
        self.sequence, self.files = _layout(self.path)
        self.frames = [frame_number(f) for f in self.files]
        self.columns = columns
        self.label_dir = self._labels_dir(self.default_labels if labels is None else labels)
        self.poses = self._poses(poses, tr)
        self.pose_source = "none" if self.poses is None else "dataset"
        times = self.sequence / "times.txt"
        self.stamps = (
            read_times(times, self.frames) if times.is_file() else 0.1 * np.array(self.frames)
        )

    def _labels_dir(self, labels: bool | None) -> Path | None:
        folder = self.sequence / "labels"
        if labels is False:
            return None
        if folder.is_dir():
            return folder
        if labels:
            raise DataError(f"{folder}: labels were requested but the folder does not exist")
        return None

    def _poses(self, poses: bool | None, tr: np.ndarray | None) -> np.ndarray | None:
        path = self.sequence / "poses.txt"
        if poses is False or (poses is None and not path.is_file()):
            return None
        if not path.is_file():
            raise DataError(f"{path}: poses were requested but the file does not exist")
        source = "argument"
        if tr is None:
            tr, source = find_tr(self.sequence)
        if tr is None:
            raise DataError(
                f"{path}: no velodyne-to-cam0 Tr for {self.sequence} (calib.txt lacks Tr and the "
                "sequence has no published one); pass tr= or poses=False"
            )
        log.info("%s: poses in the Velodyne frame with Tr from %s", path, source)
        return velodyne_poses(path, self.frames, np.asarray(tr, dtype=np.float64))

    def __len__(self) -> int:
        return len(self.files)

    def __getitem__(self, i: int) -> Frame:
        j = check_index(i, len(self.files), self.path)
        path = self.files[j]
        scan = read_bin(path)
        points = scan[:, :3]
        fields = {"intensity": scan[:, 3], "ring": recover_rings(points, 64, path)}
        if self.label_dir is not None:
            fields["label"] = read_label(self.label_dir / f"{path.stem}.label", len(scan))
        return Frame(
            points=points,
            fields=fields,
            stamp=float(self.stamps[j]),
            pose=None if self.poses is None else self.poses[j],
            column=azimuth_columns(points, self.columns),
            pose_source=self.pose_source,
            name=path.stem,
        )


class SemanticKittiLoader(KittiLoader):
    """A SemanticKITTI sequence: a ``KittiLoader`` whose labels are required by default."""

    name = "semantickitti"
    default_labels = True

"""KITTI / SemanticKITTI: ``.bin`` scans, ``.label`` files, and whole sequence folders.

A sequence folder holds ``velodyne/NNNNNN.bin`` and optionally ``labels/NNNNNN.label``,
``poses.txt``, ``times.txt`` and ``calib.txt``. Frames may be sparse (10 has 0, 2, 4, ...):
a frame's number is its file stem, and it picks line ``number`` of poses.txt and times.txt.

Poses: poses.txt gives ``cam0_T_cam0(i)`` in the left camera's frame; ``KittiLoader`` turns
them into the Velodyne frame, ``world_T_velo(i) = inv(Tr) @ pose_cam(i) @ Tr`` with ``Tr``
the velodyne-to-cam0 extrinsic. ``Tr`` is taken from, in this order: the ``tr`` argument, the
``Tr:`` line of calib.txt, a ``KITTI_Tr_velo_to_cam0.txt`` beside the sequence or up to two
folders above it (lines ``Tr_00_01_02: ...``, ``Tr_03: ...``, ``Tr_04_to_10: ...``), and last
``PUBLISHED_TR`` below: the three calibrations of the KITTI odometry benchmark, one per
recording day, for sequences 00-10. Sequences 11-21 have no published fallback: their
calib.txt carries ``Tr``, or pass ``tr``.
"""

from __future__ import annotations

import logging
import os
import re
from pathlib import Path

import numpy as np

from undergrowth.io.base import DataError, Frame, atomic_write, check_index, frame_number
from undergrowth.io.rings import azimuth_columns, recover_rings

__all__ = [
    "PUBLISHED_TR",
    "KittiFormatError",
    "KittiLoader",
    "SemanticKittiLoader",
    "encode_labels",
    "read_bin",
    "read_label",
    "velodyne_poses",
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


def write_label(path: str | os.PathLike[str], labels: np.ndarray) -> Path:
    """Writes uint32 labels atomically (temporary file, then rename)."""
    with atomic_write(path, "wb") as f:
        f.write(np.ascontiguousarray(labels, dtype="<u4").tobytes())
    return Path(path)


def _tr(values: list[float] | list[str]) -> np.ndarray:
    m = np.eye(4)
    m[:3] = np.asarray(values, dtype=np.float64).reshape(3, 4)
    return m


# The "Tr" lines of the KITTI odometry calib.txt files, 3x4 row-major, one per recording day.
_DAY_1003 = """
4.276802385584e-04 -9.999672484946e-01 -8.084491683471e-03 -1.198459927713e-02
-7.210626507497e-03 8.081198471645e-03 -9.999413164504e-01 -5.403984729748e-02
9.999738645903e-01 4.859485810390e-04 -7.206933692422e-03 -2.921968648686e-01"""
_DAY_0926 = """
2.347736981471e-04 -9.999441545438e-01 -1.056347781105e-02 -2.796816941295e-03
1.044940741659e-02 1.056535364138e-02 -9.998895741176e-01 -7.510879138296e-02
9.999453885620e-01 1.243653783865e-04 1.045130299567e-02 -2.721327964059e-01"""
_DAY_0930 = """
-1.857739385241e-03 -9.999659513510e-01 -8.039975204516e-03 -4.784029760483e-03
-6.481465826011e-03 8.051860151134e-03 -9.999466081774e-01 -7.337429464231e-02
9.999773098287e-01 -1.805528627661e-03 -6.496203536139e-03 -3.339968064433e-01"""

#: Sequence -> 4x4 velodyne-to-cam0 ``Tr`` of the KITTI odometry benchmark (recording days
#: 2011-10-03 for 00-02, 2011-09-26 for 03, 2011-09-30 for 04-10).
PUBLISHED_TR = {s: _tr(_DAY_1003.split()) for s in (0, 1, 2)}
PUBLISHED_TR[3] = _tr(_DAY_0926.split())
PUBLISHED_TR.update({s: _tr(_DAY_0930.split()) for s in range(4, 11)})


def _tr_file(path: Path) -> dict[int, np.ndarray]:
    """Sequence -> Tr from a ``KITTI_Tr_velo_to_cam0.txt``."""
    table = {}
    for line in path.read_text().splitlines():
        m = re.match(r"Tr_([0-9_to]+):\s*(.*)", line.strip())
        if not m:
            continue
        try:
            tr = _tr([float(v) for v in m.group(2).split()])
        except ValueError:
            raise DataError(f"{path}: {line.split(':')[0]} is not 12 numbers") from None
        parts = m.group(1).split("_")
        seqs = range(int(parts[0]), int(parts[2]) + 1) if "to" in parts else map(int, parts)
        table.update({s: tr for s in seqs})
    return table


def _calib_tr(calib: Path) -> np.ndarray | None:
    if not calib.is_file():
        return None
    for line in calib.read_text().splitlines():
        if line.startswith("Tr:"):
            try:
                return _tr([float(v) for v in line[3:].split()])
            except ValueError:
                raise DataError(f"{calib}: the Tr line is not 12 numbers") from None
    return None


def find_tr(sequence_dir: Path) -> tuple[np.ndarray | None, str]:
    """The velodyne-to-cam0 Tr for a sequence folder and where it came from (module doc)."""
    tr = _calib_tr(sequence_dir / "calib.txt")
    if tr is not None:
        return tr, str(sequence_dir / "calib.txt")
    try:
        seq = int(sequence_dir.name)
    except ValueError:
        return None, "none"
    for folder in (sequence_dir, sequence_dir.parent, sequence_dir.parent.parent):
        path = folder / "KITTI_Tr_velo_to_cam0.txt"
        if path.is_file() and seq in (table := _tr_file(path)):
            return table[seq], str(path)
    if seq in PUBLISHED_TR:
        return PUBLISHED_TR[seq], "published table"
    return None, "none"


def velodyne_poses(poses_txt: Path, frames: list[int], tr: np.ndarray) -> np.ndarray:
    """(len(frames), 4, 4) world_T_velo from the cam0 poses of the given frame numbers."""
    need = max(frames) + 1
    try:
        rows = np.loadtxt(poses_txt, max_rows=need, ndmin=2)
    except (OSError, ValueError) as e:
        raise DataError(f"{poses_txt}: cannot read poses ({e})") from None
    if rows.shape[0] < need or rows.shape[1] != 12:
        raise DataError(
            f"{poses_txt}: {rows.shape[0]} lines of {rows.shape[1]} numbers; frame {need - 1} "
            "needs a line of 12 numbers (3x4 row-major) per frame up to it"
        )
    cam = np.tile(np.eye(4), (len(frames), 1, 1))
    cam[:, :3] = rows[frames].reshape(-1, 3, 4)
    return np.linalg.inv(tr) @ cam @ tr


def _read_times(times_txt: Path, frames: list[int]) -> np.ndarray:
    try:
        times = np.loadtxt(times_txt, max_rows=max(frames) + 1, ndmin=1)
    except (OSError, ValueError) as e:
        raise DataError(f"{times_txt}: cannot read times ({e})") from None
    if times.ndim != 1 or times.shape[0] <= max(frames):
        raise DataError(f"{times_txt}: {times.shape[0]} times, frame {max(frames)} needs more")
    return times[frames]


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
            _read_times(times, self.frames) if times.is_file() else 0.1 * np.array(self.frames)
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

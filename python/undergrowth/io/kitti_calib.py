"""KITTI calibration and trajectories: the velodyne-to-cam0 ``Tr``, poses.txt, times.txt.

See ``undergrowth.io.kitti`` for where ``Tr`` is looked for. ``PUBLISHED_TR`` holds the
three calibrations of the KITTI odometry benchmark (the ``Tr`` lines of its calib.txt files,
one per recording day) as the last fallback for sequences 00-10.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from undergrowth.io.base import DataError

__all__ = ["PUBLISHED_TR", "find_tr", "read_poses", "read_times", "velodyne_poses"]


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


def read_poses(poses_txt: Path, frames: list[int]) -> np.ndarray:
    """(len(frames), 4, 4) from a KITTI-layout poses file: line k (12 numbers, 3x4
    row-major) is the pose of frame number k; only the lines up to the last frame are read."""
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
    poses = np.tile(np.eye(4), (len(frames), 1, 1))
    poses[:, :3] = rows[frames].reshape(-1, 3, 4)
    r = poses[:, :3, :3]
    finite = np.isfinite(poses).all(axis=(1, 2))
    ortho = np.abs(np.einsum("kji,kjl->kil", r, r) - np.eye(3)).max(axis=(1, 2)) < 1e-4
    bad = np.flatnonzero(~finite | ~ortho | ~(np.linalg.det(r) > 0))
    if bad.size:
        line = frames[int(bad[0])] + 1
        raise DataError(
            f"{poses_txt}: line {line} (frame {line - 1}) is not a finite rigid pose "
            f"(rotation not orthonormal, or NaN/inf)"
        )
    return poses


def velodyne_poses(poses_txt: Path, frames: list[int], tr: np.ndarray) -> np.ndarray:
    """(len(frames), 4, 4) world_T_velo, ``inv(Tr) @ pose_cam0 @ Tr``, of the given frames."""
    return np.linalg.inv(tr) @ read_poses(poses_txt, frames) @ tr


def read_times(times_txt: Path, frames: list[int]) -> np.ndarray:
    """[s] of the given frame numbers from a times.txt (one time per line)."""
    try:
        times = np.loadtxt(times_txt, max_rows=max(frames) + 1, ndmin=1)
    except (OSError, ValueError) as e:
        raise DataError(f"{times_txt}: cannot read times ({e})") from None
    if times.ndim != 1 or times.shape[0] <= max(frames):
        raise DataError(f"{times_txt}: {times.shape[0]} times, frame {max(frames)} needs more")
    bad = np.flatnonzero(~np.isfinite(times[frames]))
    if bad.size:
        raise DataError(f"{times_txt}: line {frames[int(bad[0])] + 1} is not a finite time")
    return times[frames]

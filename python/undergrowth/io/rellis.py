"""RELLIS-3D (Ouster OS1-64, off-road): organised ``.bin`` range images and ``.label`` files.

A sequence folder ``NNNNN/`` holds ``os1_cloud_node_kitti_bin/NNNNNN.bin`` (float32 x, y, z,
intensity per pixel), optionally ``os1_cloud_node_semantickitti_label_id/NNNNNN.label``
(uint32 per pixel, RELLIS ontology ids in the low 16 bits) and ``poses.txt`` (KITTI layout,
3x4 row-major per line, taken as ``world_T_os1`` of line ``frame number``: RELLIS gives its
poses in the LiDAR frame, so no extrinsic is applied).

Each scan is a range image of 2048 columns x 64 rings stored column by column,
``index = column * 64 + ring``, ring 0 the top beam (about +17 deg). Pixels without a
return are stored as (0, 0, 0, 0); they are dropped, and ``fields["index"]`` keeps the file
position of every point returned (so results can be written back per pixel), unless
``keep_invalid=True`` (then they are NaN and every pixel is returned). RELLIS-3D ships no
per-scan times with these folders: ``Frame.stamp`` is 0.1 s x the frame number (10 Hz).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from undergrowth.io.base import DataError, Frame, check_index, drop_no_returns, frame_number
from undergrowth.io.kitti import read_bin, read_label
from undergrowth.io.kitti_calib import read_poses

__all__ = ["COLUMNS", "RINGS", "RellisLoader"]

COLUMNS = 2048  # azimuth columns per scan
RINGS = 64  # beams
SCANS = "os1_cloud_node_kitti_bin"
LABELS = "os1_cloud_node_semantickitti_label_id"


def _layout(path: Path) -> tuple[Path, list[Path]]:
    if path.is_file():
        seq = path.parent.parent if path.parent.name == SCANS else path.parent
        return seq, [path]
    if not path.is_dir():
        raise DataError(f"{path}: no such RELLIS-3D sequence folder or .bin file")
    scans = path / SCANS if (path / SCANS).is_dir() else path
    seq = path.parent if path.name == SCANS else path
    files = sorted(scans.glob("*.bin"))
    if not files:
        raise DataError(f"{scans}: no .bin scans in the folder")
    return seq, files


class RellisLoader:
    """A RELLIS-3D sequence folder, its scan folder, or one ``.bin`` (see the module doc).

    Fields: intensity, ring (0 top), label (uint32, when present), index (with dropped
    pixels). ``column`` is the range-image column (0..2047).

    Args:
        labels: True: required; False: not read; None: read when the label folder exists.
        poses: the same for poses.txt.
        keep_invalid: return no-return pixels as NaN instead of dropping them.
    """

    name = "rellis"

    def __init__(
        self,
        path: str | os.PathLike[str],
        labels: bool | None = None,
        poses: bool | None = None,
        keep_invalid: bool = False,
    ) -> None:
        self.path = Path(path)
        self.sequence, self.files = _layout(self.path)
        self.frames = [frame_number(f) for f in self.files]
        self.keep_invalid = keep_invalid
        self.label_dir = self.sequence / LABELS
        if labels is False or (labels is None and not self.label_dir.is_dir()):
            self.label_dir = None
        elif not self.label_dir.is_dir():
            raise DataError(f"{self.label_dir}: labels were requested but the folder is missing")
        pose_file = self.sequence / "poses.txt"
        if poses and not pose_file.is_file():
            raise DataError(f"{pose_file}: poses were requested but the file does not exist")
        use = poses is not False and pose_file.is_file()
        self.poses = read_poses(pose_file, self.frames) if use else None
        self.pose_source = "dataset" if use else "none"

    def __len__(self) -> int:
        return len(self.files)

    def __getitem__(self, i: int) -> Frame:
        j = check_index(i, len(self.files), self.path)
        path = self.files[j]
        scan = read_bin(path)
        if scan.shape[0] != COLUMNS * RINGS:
            raise DataError(
                f"{path}: {scan.shape[0]} points, a RELLIS-3D range image has "
                f"{COLUMNS} x {RINGS} = {COLUMNS * RINGS}"
            )
        index = np.arange(scan.shape[0])
        fields = {"intensity": scan[:, 3], "ring": (index % RINGS).astype(np.int32)}
        if self.label_dir is not None:
            fields["label"] = read_label(self.label_dir / f"{path.stem}.label", len(scan))
        column = (index // RINGS).astype(np.int32)
        points, fields, column = drop_no_returns(scan[:, :3], fields, column, self.keep_invalid)
        return Frame(
            points=points,
            fields=fields,
            stamp=0.1 * self.frames[j],
            pose=None if self.poses is None else self.poses[j],
            column=column,
            pose_source=self.pose_source,
            name=path.stem,
        )

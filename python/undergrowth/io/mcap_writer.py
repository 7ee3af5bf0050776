"""MCAP files with ROS 2 messages, for Foxglove and ``ros2 bag play`` (extra ``mcap``).

``McapWriter`` writes one ``.mcap`` (profile ``ros2``, schemas ``ros2msg``, messages CDR):

- ``/undergrowth/points`` ``sensor_msgs/msg/PointCloud2``: float32 x y z in the sensor
  frame, a ``label`` field when labels are given, and any further per-point fields;
- ``/undergrowth/map/<layer>`` ``nav_msgs/msg/OccupancyGrid`` in the world frame;
- ``/tf`` ``tf2_msgs/msg/TFMessage``: world -> sensor at each pose.

It also serves as a visualiser (``log_frame``, ``log_map``, ``log_pose``, like
``undergrowth.viz.Visualizer``). The file is written under a temporary name and renamed on
``close()``; after an exception inside ``with`` it is removed, so a ``.mcap`` that exists is
complete. ``ros2 bag play -s mcap FILE.mcap`` plays it.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from undergrowth.io.base import commit, require, temp_beside
from undergrowth.io.ros2_cdr import (
    SCHEMAS,
    encode_occupancy_grid,
    encode_pointcloud2,
    encode_tf,
)

__all__ = ["McapWriter", "occupancy"]

log = logging.getLogger(__name__)

#: Layers whose values are 0..1 already (written x 100); others are scaled min..max.
UNIT_LAYERS = frozenset({"rating", "critical", "known", "permeability"})


def occupancy(layer: np.ndarray, lo: float | None = None, hi: float | None = None) -> np.ndarray:
    """int8 OccupancyGrid values of a float layer: NaN -> -1, [lo, hi] -> 0..100.

    ``lo``/``hi`` default to the finite minimum and maximum of the layer.
    """
    v = np.asarray(layer, dtype=np.float64)
    finite = np.isfinite(v)
    out = np.full(v.shape, -1, dtype=np.int8)
    if not finite.any():
        return out
    lo = float(np.min(v[finite])) if lo is None else lo
    hi = float(np.max(v[finite])) if hi is None else hi
    scale = 100.0 / (hi - lo) if hi > lo else 0.0
    out[finite] = np.clip(np.rint((v[finite] - lo) * scale), 0, 100).astype(np.int8)
    return out


def _cloud(points: np.ndarray, fields: Mapping[str, np.ndarray]) -> np.ndarray:
    pts = np.asarray(points, dtype=np.float32)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise ValueError(f"points must be (N, 3), got {pts.shape}")
    items = [("x", "<f4"), ("y", "<f4"), ("z", "<f4")]
    columns = {n: _pointfield_values(n, v, pts.shape[0]) for n, v in fields.items()}
    for name, v in columns.items():
        code = "<" + v.dtype.str[1:]
        items.append((name, code, v.shape[1:]) if v.ndim == 2 else (name, code))
    cloud = np.empty(pts.shape[0], dtype=items)
    for i, axis in enumerate("xyz"):
        cloud[axis] = pts[:, i]
    for name, v in columns.items():
        cloud[name] = v
    return cloud


def _pointfield_values(name: str, values: np.ndarray, n: int) -> np.ndarray:
    """The values in a PointField type (no bool, float16 or 64-bit integers there)."""
    v = np.asarray(values)
    if v.shape[:1] != (n,) or v.dtype.kind not in "fiub" or v.ndim > 2:
        raise ValueError(
            f"field {name!r}: need ({n},) or ({n}, k) numbers, got {v.shape} {v.dtype}"
        )
    if v.dtype.kind == "b" or v.dtype == np.float16:
        return v.astype(np.uint8 if v.dtype.kind == "b" else np.float32)
    if v.dtype.kind in "iu" and v.dtype.itemsize == 8:
        small = np.dtype(v.dtype.kind + "4")
        info = np.iinfo(small)
        if v.size and (v.min() < info.min or v.max() > info.max):
            raise ValueError(f"field {name!r}: 64-bit values beyond {small}, PointField's widest")
        return v.astype(small)
    return v


class McapWriter:
    """Writes ROS 2 messages to one ``.mcap`` file (see the module doc).

    Args:
        path: the ``.mcap`` to write.
        sensor_frame, world_frame: TF frame ids of the sensor and of the world.
        compression: "zstd", "lz4" or "none" (per chunk).
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        sensor_frame: str = "sensor",
        world_frame: str = "world",
        compression: str = "zstd",
    ) -> None:
        writer_mod = require("mcap.writer", "mcap", "Writing MCAP files")
        self.path = Path(path)
        self.sensor_frame, self.world_frame = sensor_frame, world_frame
        self._tmp = temp_beside(self.path)
        self._file = self._tmp.open("wb")
        kind = {"zstd": "ZSTD", "lz4": "LZ4", "none": "NONE"}[compression]
        self._writer = writer_mod.Writer(self._file, compression=writer_mod.CompressionType[kind])
        self._writer.start(profile="ros2", library="undergrowth")
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self._sequence = 0

    def _channel(self, topic: str, msgtype: str) -> int:
        if topic not in self._channels:
            if msgtype not in self._schemas:
                data = SCHEMAS[msgtype].encode()
                self._schemas[msgtype] = self._writer.register_schema(msgtype, "ros2msg", data)
            sid = self._schemas[msgtype]
            self._channels[topic] = self._writer.register_channel(topic, "cdr", sid)
        return self._channels[topic]

    def _write(self, topic: str, msgtype: str, stamp: float, data: bytes) -> None:
        if self._writer is None:
            raise ValueError(f"{self.path}: the writer is closed")
        ns = max(0, int(round(stamp * 1e9)))
        self._sequence += 1
        self._writer.add_message(self._channel(topic, msgtype), ns, data, ns, self._sequence)

    def write_cloud(
        self,
        stamp: float,
        points: np.ndarray,
        labels: np.ndarray | None = None,
        fields: Mapping[str, np.ndarray] | None = None,
        topic: str = "/undergrowth/points",
    ) -> None:
        """A PointCloud2 of (N, 3) points [m] in the sensor frame at ``stamp`` [s]."""
        extra = dict(fields or {})
        if labels is not None:
            extra = {"label": labels, **extra}
        cloud = _cloud(points, extra)
        self._write(topic, "sensor_msgs/msg/PointCloud2", stamp,
                    encode_pointcloud2(stamp, self.sensor_frame, cloud))  # fmt: skip

    def write_grid(
        self,
        stamp: float,
        grid: np.ndarray,
        origin: tuple[float, float] | tuple[float, float, float],
        resolution: float,
        topic: str = "/undergrowth/map",
    ) -> None:
        """An OccupancyGrid of an int8 grid (row = y, column = x; -1 unknown, 0..100).

        ``origin`` is the world (x, y[, z]) [m] of the outer corner of cell [0, 0] (the ROS
        convention), ``resolution`` the cell size [m].
        """
        g = np.asarray(grid)
        if g.ndim != 2 or g.dtype != np.int8:
            raise ValueError(f"grid must be a 2D int8 array, got {g.shape} {g.dtype}")
        if not resolution > 0.0:
            raise ValueError(f"resolution must be positive, got {resolution}")
        o = (*[float(v) for v in origin], 0.0)[:3]
        self._write(topic, "nav_msgs/msg/OccupancyGrid", stamp,
                    encode_occupancy_grid(stamp, self.world_frame, g, o, resolution))  # fmt: skip

    def write_pose(self, stamp: float, pose: np.ndarray, topic: str = "/tf") -> None:
        """TF world -> sensor of a 4x4 world_T_sensor pose."""
        m = np.asarray(pose, dtype=np.float64)
        if m.shape != (4, 4) or not np.isfinite(m).all():
            raise ValueError(f"pose must be a finite 4x4 matrix, got {m.shape}")
        self._write(topic, "tf2_msgs/msg/TFMessage", stamp,
                    encode_tf(stamp, self.world_frame, self.sensor_frame, m))  # fmt: skip

    # -- the visualiser protocol ------------------------------------------------------------
    def log_frame(self, stamp, points, labels=None, colors=None, pose=None) -> None:
        """Cloud (and its pose): ``colors`` are not stored, Foxglove colours by ``label``."""
        if pose is not None:
            self.write_pose(stamp, pose)
        self.write_cloud(stamp, points, labels)

    def log_map(self, stamp, layers, origin, resolution) -> None:
        """Each layer as an OccupancyGrid; 0..1 layers x 100, others scaled min..max."""
        for name, layer in layers.items():
            grid = occupancy(layer, 0.0, 1.0) if name in UNIT_LAYERS else occupancy(layer)
            self.write_grid(stamp, grid, origin, resolution, topic=f"/undergrowth/map/{name}")

    def log_pose(self, stamp, pose) -> None:
        self.write_pose(stamp, pose)

    def close(self) -> Path:
        """Finishes the file and moves it to ``path``."""
        if self._writer is not None:
            self._writer.finish()
            self._file.close()
            self._writer = None
            commit(self._tmp, self.path)
        return self.path

    def abort(self) -> None:
        """Drops the unfinished file."""
        if self._writer is not None:
            self._writer = None
            self._file.close()
            self._tmp.unlink(missing_ok=True)

    def __enter__(self) -> McapWriter:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abort()

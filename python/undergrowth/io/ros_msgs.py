"""ROS messages to numpy, with no ROS import: PointCloud2, LaserScan, poses and a TF tree.

Messages are read by attribute (``msg.height``, ``msg.fields[i].offset``, ...), so the
objects rosbags deserialises serve, and so does any object with the same attributes.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass, field

import numpy as np

from undergrowth.io.base import DataError, Frame, drop_no_returns

__all__ = [
    "POINTFIELD_TYPES",
    "TfTree",
    "laserscan_to_frame",
    "pointcloud2_to_frame",
    "pose_matrix",
    "quaternion_matrix",
    "rotation_about",
    "stamp_of",
]

#: sensor_msgs/PointField datatype -> numpy type code (without byte order).
POINTFIELD_TYPES = {1: "i1", 2: "u1", 3: "i2", 4: "u2", 5: "i4", 6: "u4", 7: "f4", 8: "f8"}


def stamp_of(header) -> float:
    """[s] of a std_msgs/Header (ROS 1 ``secs``/``nsecs`` or ROS 2 ``sec``/``nanosec``)."""
    t = header.stamp
    sec = getattr(t, "sec", None)
    if sec is None:
        return float(t.secs) + 1e-9 * float(t.nsecs)
    return float(sec) + 1e-9 * float(t.nanosec)


def _cloud_dtype(msg, what: object) -> np.dtype:
    order = ">" if msg.is_bigendian else "<"
    names, formats, offsets = [], [], []
    for f in msg.fields:
        code = POINTFIELD_TYPES.get(int(f.datatype))
        if code is None:
            raise DataError(
                f"{what}: field {f.name!r} has unknown PointField datatype {f.datatype}"
            )
        count = max(1, int(f.count))
        size = np.dtype(code).itemsize * count
        if f.offset + size > msg.point_step:
            raise DataError(
                f"{what}: field {f.name!r} (offset {f.offset}, {size} bytes) passes point_step "
                f"{msg.point_step}"
            )
        names.append(f.name)
        formats.append((order + code, (count,)) if count > 1 else order + code)
        offsets.append(int(f.offset))
    if len(set(names)) != len(names):
        raise DataError(f"{what}: repeated field names {names}")
    try:
        return np.dtype(
            {"names": names, "formats": formats, "offsets": offsets, "itemsize": msg.point_step}
        )
    except ValueError as e:
        raise DataError(f"{what}: fields overlap or do not fit ({e})") from None


def _cloud_records(msg, dtype: np.dtype, what: object) -> np.ndarray:
    data = np.frombuffer(memoryview(msg.data).cast("B"), dtype=np.uint8)
    h, w, step = int(msg.height), int(msg.width), int(msg.point_step)
    if msg.row_step < w * step or data.size < h * msg.row_step - (msg.row_step - w * step):
        raise DataError(
            f"{what}: {data.size} data bytes for {h} x {w} points of {step} bytes "
            f"(row_step {msg.row_step}); the message is truncated or its layout is wrong"
        )
    if msg.row_step == w * step:
        return np.frombuffer(data[: h * w * step], dtype=dtype)
    rows = np.lib.stride_tricks.as_strided(data, (h, w * step), (msg.row_step, 1))
    return np.ascontiguousarray(rows).view(dtype).reshape(-1)


def pointcloud2_to_frame(msg, what: object = "PointCloud2", keep_invalid: bool = False) -> Frame:
    """A sensor_msgs/PointCloud2 of any field layout as a Frame.

    x, y, z become points (float64 when any of them is not float32); other fields keep
    their names. Organised clouds (height > 1) are row-major: ``column = i % width`` and
    ``fields["row"] = i // width``. Points without a return (non-finite or exactly 0, 0, 0)
    are dropped (the kept positions in ``fields["index"]``), or NaN with ``keep_invalid``.
    """
    dtype = _cloud_dtype(msg, what)
    if not {"x", "y", "z"} <= set(dtype.names):
        raise DataError(f"{what}: fields {list(dtype.names)} lack x, y and z")
    rec = _cloud_records(msg, dtype, what)
    axes = [rec[a] for a in "xyz"]
    if any(a.ndim != 1 for a in axes):
        raise DataError(f"{what}: x, y and z must have count 1")
    kind = np.float32 if all(a.dtype == np.float32 for a in axes) else np.float64
    points = np.stack(axes, axis=1).astype(kind, copy=False)
    fields = {n: rec[n].astype(rec[n].dtype.newbyteorder("="), copy=False) for n in dtype.names}
    fields = {n: v for n, v in fields.items() if n not in ("x", "y", "z")}
    column = None
    if msg.height > 1:
        idx = np.arange(points.shape[0])
        column = (idx % msg.width).astype(np.int32)
        fields["row"] = (idx // msg.width).astype(np.int32)
    points, fields, column = drop_no_returns(points, fields, column, keep_invalid)
    return Frame(points=points, fields=fields, stamp=stamp_of(msg.header), column=column)


def rotation_about(axis: np.ndarray, angle: float) -> np.ndarray:
    """3x3 right-handed rotation by ``angle`` [rad] about the unit ``axis`` (Rodrigues)."""
    a = np.asarray(axis, dtype=np.float64)
    a = a / np.linalg.norm(a)
    k = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    return np.eye(3) + np.sin(angle) * k + (1.0 - np.cos(angle)) * (k @ k)


def laserscan_to_frame(
    msg, pan: float | None = None, pan_axis=(0.0, 0.0, 1.0), keep_invalid: bool = False
) -> Frame:
    """A sensor_msgs/LaserScan as points in its scan plane, optionally panned.

    Beam k at ``angle = angle_min + k * angle_increment`` [rad] and range r [m] lies at
    ``(r cos angle, r sin angle, 0)`` in the scan's frame (x at angle 0, y at +90 deg, z the
    plane's normal). With ``pan`` [rad] every point is rotated by ``pan`` about ``pan_axis``
    (a unit vector in the scan's frame through its origin; right-handed), giving points in
    the pan unit's base frame, which equals the scan frame at pan 0; an offset between the
    pan axis and the scanner's origin is not modelled (use TF poses for that). Ranges that
    are not finite or lie outside [range_min, range_max] are dropped (NaN with
    ``keep_invalid``). Fields: angle [rad], time [s] after the stamp, intensity if sent.
    """
    r = np.asarray(msg.ranges, dtype=np.float64)
    valid = np.isfinite(r) & (r >= msg.range_min) & (r <= msg.range_max)
    k = np.arange(r.size)
    angle = msg.angle_min + k * msg.angle_increment
    r = np.where(valid, r, 0.0)
    points = np.stack([r * np.cos(angle), r * np.sin(angle), np.zeros_like(r)], axis=1)
    points[~valid] = np.nan
    if pan is not None:
        points = points @ rotation_about(pan_axis, pan).T
    fields = {
        "angle": angle.astype(np.float32),
        "time": (k * msg.time_increment).astype(np.float32),
    }
    intensities = np.asarray(msg.intensities, dtype=np.float32)
    if intensities.size == r.size:
        fields["intensity"] = intensities
    if not keep_invalid:
        fields = {n: v[valid] for n, v in fields.items()}
        fields["index"] = np.flatnonzero(valid)
        points = points[valid]
    return Frame(points=points, fields=fields, stamp=stamp_of(msg.header))


def quaternion_matrix(x: float, y: float, z: float, w: float) -> np.ndarray:
    """3x3 rotation of a (normalised) quaternion."""
    q = np.array([w, x, y, z], dtype=np.float64)
    n = np.dot(q, q)
    if not np.isfinite(n) or n < 1e-12:
        return np.eye(3)
    w, x, y, z = q * np.sqrt(2.0 / n)
    return np.array(
        [
            [1.0 - y * y - z * z, x * y - z * w, x * z + y * w],
            [x * y + z * w, 1.0 - x * x - z * z, y * z - x * w],
            [x * z - y * w, y * z + x * w, 1.0 - x * x - y * y],
        ]
    )


def pose_matrix(translation, rotation) -> np.ndarray:
    """4x4 from a geometry_msgs Point/Vector3 and Quaternion."""
    m = np.eye(4)
    m[:3, :3] = quaternion_matrix(rotation.x, rotation.y, rotation.z, rotation.w)
    m[:3, 3] = (translation.x, translation.y, translation.z)
    return m


@dataclass
class _Edge:
    parent: str
    stamps: list[float] = field(default_factory=list)
    poses: list[np.ndarray] = field(default_factory=list)
    static: bool = False


class TfTree:
    """Transforms parent_T_child over time, looked up at the nearest stamp per edge."""

    def __init__(self) -> None:
        self.edges: dict[str, _Edge] = {}

    def add(self, parent: str, child: str, stamp: float, pose: np.ndarray, static: bool) -> None:
        parent, child = parent.lstrip("/"), child.lstrip("/")
        edge = self.edges.setdefault(child, _Edge(parent))
        edge.parent, edge.static = parent, edge.static or static
        k = bisect.bisect(edge.stamps, stamp)
        edge.stamps.insert(k, stamp)
        edge.poses.insert(k, pose)

    def _nearest(self, edge: _Edge, stamp: float) -> tuple[np.ndarray, float]:
        if edge.static:
            return edge.poses[-1], 0.0
        k = bisect.bisect(edge.stamps, stamp)
        best = min((j for j in (k - 1, k) if 0 <= j < len(edge.stamps)),
                   key=lambda j: abs(edge.stamps[j] - stamp))  # fmt: skip
        return edge.poses[best], abs(edge.stamps[best] - stamp)

    def lookup(
        self, target: str | None, child: str, stamp: float
    ) -> tuple[np.ndarray, float] | None:
        """``target_T_child`` and the largest stamp gap [s] used; None when not connected.

        ``target`` None walks up to the root of ``child``'s tree.
        """
        child = child.lstrip("/")
        pose, gap, frame, seen = np.eye(4), 0.0, child, set()
        while frame != target and frame in self.edges and frame not in seen:
            seen.add(frame)
            edge = self.edges[frame]
            m, g = self._nearest(edge, stamp)
            pose, gap, frame = m @ pose, max(gap, g), edge.parent
        if target is not None and frame != target:
            return None
        return pose, gap

"""CDR encodings and ``ros2msg`` schemas of the few ROS 2 messages the MCAP writer emits.

Little-endian XCDR1 (encapsulation ``00 01 00 00``), as rosbag2 and Foxglove read it:
primitives aligned to their size counted from after the 4-byte encapsulation header,
strings as uint32 length (including the NUL) + bytes + NUL, sequences as uint32 count +
elements. Written here rather than taken from a ROS library so the writer needs only the
``mcap`` container package; the tests decode the output with two independent decoders.
"""

from __future__ import annotations

import struct

import numpy as np

__all__ = ["SCHEMAS", "encode_occupancy_grid", "encode_pointcloud2", "encode_tf"]

_SEP = "=" * 80 + "\n"
_TIME = "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n"
_HEADER = "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n"
_POINT = "MSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n"
_VECTOR3 = "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n"
_QUAT = "MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n"


def _schema(top: str, *deps: str) -> str:
    return top + "".join(_SEP + d for d in deps)


#: Message type -> ros2msg definition text (the type, then its dependencies).
SCHEMAS = {
    "sensor_msgs/msg/PointCloud2": _schema(
        "std_msgs/Header header\nuint32 height\nuint32 width\nsensor_msgs/PointField[] fields\n"
        "bool is_bigendian\nuint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense\n",
        _HEADER,
        _TIME,
        "MSG: sensor_msgs/PointField\nuint8 INT8=1\nuint8 UINT8=2\nuint8 INT16=3\n"
        "uint8 UINT16=4\nuint8 INT32=5\nuint8 UINT32=6\nuint8 FLOAT32=7\nuint8 FLOAT64=8\n"
        "string name\nuint32 offset\nuint8 datatype\nuint32 count\n",
    ),
    "nav_msgs/msg/OccupancyGrid": _schema(
        "std_msgs/Header header\nnav_msgs/MapMetaData info\nint8[] data\n",
        _HEADER,
        _TIME,
        "MSG: nav_msgs/MapMetaData\nbuiltin_interfaces/Time map_load_time\nfloat32 resolution\n"
        "uint32 width\nuint32 height\ngeometry_msgs/Pose origin\n",
        "MSG: geometry_msgs/Pose\ngeometry_msgs/Point position\n"
        "geometry_msgs/Quaternion orientation\n",
        _POINT,
        _QUAT,
    ),
    "tf2_msgs/msg/TFMessage": _schema(
        "geometry_msgs/TransformStamped[] transforms\n",
        "MSG: geometry_msgs/TransformStamped\nstd_msgs/Header header\nstring child_frame_id\n"
        "geometry_msgs/Transform transform\n",
        _HEADER,
        _TIME,
        "MSG: geometry_msgs/Transform\ngeometry_msgs/Vector3 translation\n"
        "geometry_msgs/Quaternion rotation\n",
        _VECTOR3,
        _QUAT,
    ),
}

_DATATYPES = {"i1": 1, "u1": 2, "i2": 3, "u2": 4, "i4": 5, "u4": 6, "f4": 7, "f8": 8}


class _Cdr:
    def __init__(self) -> None:
        self.buf = bytearray(b"\x00\x01\x00\x00")

    def _put(self, fmt: str, value) -> None:
        size = struct.calcsize(fmt)
        self.buf += b"\x00" * (-(len(self.buf) - 4) % size)
        self.buf += struct.pack("<" + fmt, value)

    def u8(self, v: int) -> None:
        self._put("B", v)

    def u32(self, v: int) -> None:
        self._put("I", v)

    def i32(self, v: int) -> None:
        self._put("i", v)

    def f32(self, v: float) -> None:
        self._put("f", v)

    def f64(self, *vs: float) -> None:
        for v in vs:
            self._put("d", v)

    def string(self, s: str) -> None:
        raw = s.encode("utf-8")
        self.u32(len(raw) + 1)
        self.buf += raw + b"\x00"

    def bytes(self, raw: bytes) -> None:
        self.u32(len(raw))
        self.buf += raw

    def header(self, stamp: float, frame_id: str) -> None:
        self.time(stamp)
        self.string(frame_id)

    def time(self, stamp: float) -> None:
        ns = int(round(stamp * 1e9))
        self.i32(ns // 1_000_000_000)
        self.u32(ns % 1_000_000_000)


def encode_pointcloud2(stamp: float, frame_id: str, cloud: np.ndarray) -> bytes:
    """An unorganised PointCloud2 of a packed structured array (one record per point)."""
    w = _Cdr()
    w.header(stamp, frame_id)
    w.u32(1)
    w.u32(cloud.shape[0])
    w.u32(len(cloud.dtype.names))
    for name in cloud.dtype.names:
        sub, offset = cloud.dtype.fields[name][:2]
        w.string(name)
        w.u32(offset)
        w.u8(_DATATYPES[sub.base.str[1:]])
        w.u32(int(np.prod(sub.shape)) if sub.shape else 1)
    w.u8(0)  # little-endian
    w.u32(cloud.dtype.itemsize)
    w.u32(cloud.dtype.itemsize * cloud.shape[0])
    w.bytes(np.ascontiguousarray(cloud).tobytes())
    w.u8(int(bool(np.isfinite(structured_xyz(cloud)).all())))
    return bytes(w.buf)


def structured_xyz(cloud: np.ndarray) -> np.ndarray:
    return np.stack([cloud["x"], cloud["y"], cloud["z"]], axis=1) if len(cloud) else np.zeros(0)


def encode_occupancy_grid(
    stamp: float, frame_id: str, grid: np.ndarray, origin: tuple[float, float, float],
    resolution: float,
) -> bytes:  # fmt: skip
    """An OccupancyGrid of an int8 (rows = y, columns = x) grid, cell [0, 0] corner at origin."""
    w = _Cdr()
    w.header(stamp, frame_id)
    w.time(stamp)
    w.f32(resolution)
    w.u32(grid.shape[1])
    w.u32(grid.shape[0])
    w.f64(*origin, 0.0, 0.0, 0.0, 1.0)
    w.bytes(np.ascontiguousarray(grid, dtype=np.int8).tobytes())
    return bytes(w.buf)


def encode_tf(stamp: float, parent: str, child: str, pose: np.ndarray) -> bytes:
    """A TFMessage with one transform parent_T_child."""
    w = _Cdr()
    w.u32(1)
    w.header(stamp, parent)
    w.string(child)
    w.f64(*pose[:3, 3])
    w.f64(*rotation_quaternion(pose[:3, :3]))
    return bytes(w.buf)


def rotation_quaternion(r: np.ndarray) -> tuple[float, float, float, float]:
    """(x, y, z, w) of a 3x3 rotation (Shepperd's method, w >= 0)."""
    t = np.trace(r)
    if t > 0.0:
        s = 2.0 * np.sqrt(1.0 + t)
        q = (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s, s / 4
    else:
        i = int(np.argmax(np.diag(r)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * np.sqrt(max(1e-12, 1.0 + r[i, i] - r[j, j] - r[k, k]))
        v = [0.0, 0.0, 0.0]
        v[i], v[j], v[k] = s / 4, (r[j, i] + r[i, j]) / s, (r[k, i] + r[i, k]) / s
        q = (*v, (r[k, j] - r[j, k]) / s)
    q = np.asarray(q, dtype=np.float64)
    q = q if q[3] >= 0 else -q
    return tuple(float(v) for v in q / np.linalg.norm(q))

"""Writes the seed corpus of the fuzz targets (fuzz/corpus/<target>/): small inputs made here,
from scenes in code. Nothing is copied from the shared data (licensed non-commercial).

    python fuzz/make_corpus.py            # rewrites fuzz/corpus/{scan,map,loaders}
"""

from __future__ import annotations

import contextlib
import struct
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
KINDS = ("pcd", "ply", "bin", "label", "cloud2", "yaml", "bag")  # as fuzz_loaders.py


def _i16(values) -> bytes:
    v = np.clip(np.round(np.asarray(values, dtype=np.float64)), -32768, 32767)
    return v.astype("<i2").tobytes()


def _scene(n: int, seed: int) -> np.ndarray:
    """Ground ahead of the vehicle, a wall and a bush, in mm (int16 / 1000 = metres)."""
    rng = np.random.default_rng(seed)
    s = rng.uniform(1.0, 15.0, n)
    a = rng.uniform(-0.3, 0.3, n)
    z = np.where(s > 8.0, rng.uniform(0.0, 1.5, n), rng.normal(0.0, 0.02, n))
    return np.stack([0.5 + s * np.cos(a), s * np.sin(a), z], axis=1) * 1000.0


def scan_corpus() -> dict[str, bytes]:
    sensor = _i16([500, 0, 1400])
    out = {}
    for mode in (0x00, 0x02, 0x06, 0x0A, 0x12, 0x22, 0x42):
        pts = _scene(60, mode)
        body = bytearray([mode])
        if mode & 0x10:
            body.append(16)
        if mode & 0x20:
            body.append(32)
        body += sensor
        for p in pts:
            body += _i16(p)
            if mode & 0x04:
                body += struct.pack("<b", int(np.degrees(np.arctan2(p[1], p[0] - 500))) // 5)
        out[f"scene_mode{mode:02x}"] = bytes(body)
    raw = bytearray([0x03]) + struct.pack("<3f", 0.5, 0.0, 1.4)
    raw += struct.pack("<6f", float("nan"), 0.0, 0.0, 3.0, 0.0, 1e38)
    out["raw_nan_huge"] = bytes(raw)
    return out


def map_corpus() -> dict[str, bytes]:
    out = {}
    # recentre, insert 20 ground + object points, read, process a rigid frame, read
    ins = bytearray([1, 20])
    rng = np.random.default_rng(1)
    for k in range(20):
        x, y = rng.uniform(-800, 800, 2)
        obstacle = 0 if k < 12 else 3
        label = 1 if k < 12 else 4
        z = 0 if k < 12 else 150
        ins += _i16([x, y, z]) + bytes([label, obstacle]) + struct.pack("<b", 2 if k >= 12 else -1)
        ins += _i16([z * 5, 0, 0])
    ins += _i16([0, 0, 1400]) + _i16([100])
    proc = bytearray([2, 1]) + _i16([100, 0, 0, 0, 0, 50]) + bytes([8])
    proc += b"".join(_i16(p - [500, 0, 1400]) for p in _scene(32, 2)) + _i16([200])
    out["insert_read"] = bytes([0]) + bytes([0]) + _i16([10, 10]) + bytes(ins) + bytes([4])
    out["process_read"] = bytes([0]) + bytes(proc) + bytes([4]) + bytes(proc) + bytes([4])
    out["scroll"] = bytes([0x10, 0]) + _i16([0, 0]) + bytes(ins) + bytes([0]) + _i16([900, -900])
    return out


def loader_corpus() -> dict[str, bytes]:
    from undergrowth.io.kitti import encode_labels
    from undergrowth.io.pcd_write import write_pcd
    from undergrowth.io.ply import write_ply

    pts = (_scene(16, 3) / 1000.0).astype(np.float32)
    inten = np.linspace(0, 1, 16).astype(np.float32)
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        t = Path(tmp)
        for data in ("ascii", "binary", "binary_compressed"):
            out[f"pcd_{data}"] = write_pcd(t / f"{data}.pcd", pts, {"intensity": inten}, data=data)
        for fmt in ("ascii", "binary_little_endian", "binary_big_endian"):
            out[f"ply_{fmt}"] = write_ply(t / f"{fmt}.ply", pts, {"intensity": inten}, fmt=fmt)
        out = {k: v.read_bytes() for k, v in out.items()}
        with contextlib.suppress(ImportError):  # rosbags is the optional 'ros' extra
            out["bag_cloud"] = _bag(t / "one.bag", pts)
    out["bin"] = np.c_[pts, inten].astype("<f4").tobytes()
    out["label"] = encode_labels(np.arange(16) % 5, np.zeros(16, int)).astype("<u4").tobytes()
    out["yaml"] = b"vehicle:\n  height: 2.2\nmap:\n  voxel_size: 0.25\n"
    cloud = bytearray()  # FuzzedDataProvider bytes: 3 fields, offsets, types, counts, ...
    cloud += bytes([3, 0, 7, 1, 4, 7, 1, 8, 7, 1]) + bytes(8) + bytes([1, 16, 0, 12, 0, 192])
    cloud += pts.tobytes()
    out["cloud2"] = bytes(cloud)
    return {k: bytes([KINDS.index(k.split("_")[0])]) + v for k, v in out.items()}


def _bag(path: Path, pts: np.ndarray) -> bytes:
    from rosbags.rosbag1 import Writer
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS1_NOETIC)
    types = store.types
    pf = types["sensor_msgs/msg/PointField"]
    fields = [pf(name=n, offset=4 * k, datatype=7, count=1) for k, n in enumerate("xyz")]
    header = types["std_msgs/msg/Header"](
        seq=0, stamp=types["builtin_interfaces/msg/Time"](sec=1, nanosec=0), frame_id="lidar"
    )
    msg = types["sensor_msgs/msg/PointCloud2"](
        header=header, height=1, width=len(pts), fields=fields, is_bigendian=False,
        point_step=12, row_step=12 * len(pts), data=pts.view(np.uint8).ravel(), is_dense=True,
    )  # fmt: skip
    with Writer(path) as w:
        conn = w.add_connection("/points", "sensor_msgs/msg/PointCloud2", typestore=store)
        w.write(conn, 1_000_000_000, store.serialize_ros1(msg, "sensor_msgs/msg/PointCloud2"))
    return path.read_bytes()


def main() -> None:
    for target, seeds in (("scan", scan_corpus()), ("map", map_corpus()),
                          ("loaders", loader_corpus())):  # fmt: skip
        folder = HERE / "corpus" / target
        folder.mkdir(parents=True, exist_ok=True)
        for old in folder.iterdir():
            old.unlink()
        for name, data in seeds.items():
            (folder / name).write_bytes(data)
        print(f"{folder}: {len(seeds)} seeds, {sum(map(len, seeds.values()))} bytes")


if __name__ == "__main__":
    main()

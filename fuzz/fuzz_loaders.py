"""atheris harness for the loaders: bytes in, a Frame or an ``io.DataError`` out.

Each input starts with a byte choosing the format (PCD, PLY, KITTI .bin, KITTI .label, a
sensor_msgs/PointCloud2 message, a configuration YAML, a ROS 1 bag); the rest is the file.
Any exception other than the documented ones (DataError / ConfigError, both ValueErrors
naming the file) is a finding, and so is a Frame whose arrays disagree in length.

    python fuzz/fuzz_loaders.py fuzz/corpus/loaders -max_total_time=60
"""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path
from types import SimpleNamespace

try:
    import atheris
except ImportError:  # replaying the corpus (tests/test_reliability_fuzz.py) needs no atheris
    atheris = None

from undergrowth.config import Config, ConfigError
from undergrowth.io import DataError
from undergrowth.io.kitti import read_bin, read_label
from undergrowth.io.pcd import PcdLoader
from undergrowth.io.ply import PlyLoader
from undergrowth.io.ros_msgs import pointcloud2_to_frame

_DIR = Path(
    tempfile.mkdtemp(prefix="ug-fuzz-", dir="/dev/shm" if os.path.isdir("/dev/shm") else None)
)
KINDS = ("pcd", "ply", "bin", "label", "cloud2", "yaml", "bag")


def _file(suffix: str, body: bytes) -> Path:
    p = _DIR / f"000000{suffix}"
    p.write_bytes(body)
    return p


def _check(frame) -> None:
    n = frame.points.shape[0]
    assert frame.points.ndim == 2 and frame.points.shape[1] == 3, frame.points.shape
    for name, v in frame.fields.items():
        assert v.shape[0] == n, (name, v.shape, n)
    assert frame.column is None or frame.column.shape == (n,)


class _Bytes:
    """Typed values from bytes (zeros once they run out), like atheris' FuzzedDataProvider."""

    def __init__(self, data: bytes) -> None:
        self.data, self.pos = data, 0

    def ConsumeIntInRange(self, lo: int, hi: int) -> int:  # noqa: N802 (atheris' spelling)
        span = hi - lo + 1
        width = max(1, (span.bit_length() + 7) // 8)
        raw = self.data[self.pos : self.pos + width]
        self.pos += width
        return lo + int.from_bytes(raw.ljust(width, b"\0"), "little") % span

    def ConsumeBool(self) -> bool:  # noqa: N802
        return bool(self.ConsumeIntInRange(0, 1))

    def ConsumeBytes(self, n: int) -> bytes:  # noqa: N802
        out = self.data[self.pos : self.pos + n]
        self.pos += len(out)
        return out

    def remaining_bytes(self) -> int:
        return len(self.data) - self.pos


def _cloud2(fdp: _Bytes):
    fields = []
    for name in ("x", "y", "z", "intensity")[: fdp.ConsumeIntInRange(0, 4)]:
        fields.append(
            SimpleNamespace(
                name=name,
                offset=fdp.ConsumeIntInRange(0, 40),
                datatype=fdp.ConsumeIntInRange(0, 9),
                count=fdp.ConsumeIntInRange(0, 3),
            )
        )
    stamp = SimpleNamespace(
        sec=fdp.ConsumeIntInRange(0, 2**31), nanosec=fdp.ConsumeIntInRange(0, 10**9)
    )
    return SimpleNamespace(
        header=SimpleNamespace(stamp=stamp, frame_id="lidar"),
        height=fdp.ConsumeIntInRange(0, 8),
        width=fdp.ConsumeIntInRange(0, 64),
        fields=fields,
        is_bigendian=fdp.ConsumeBool(),
        point_step=fdp.ConsumeIntInRange(0, 48),
        row_step=fdp.ConsumeIntInRange(0, 3000),
        data=fdp.ConsumeBytes(fdp.remaining_bytes()),
        is_dense=fdp.ConsumeBool(),
    )


def one_input(data: bytes) -> None:
    if not data:
        return
    kind = KINDS[data[0] % len(KINDS)]
    body = data[1:]
    try:
        if kind == "pcd":
            _check(PcdLoader(_file(".pcd", body))[0])
        elif kind == "ply":
            _check(PlyLoader(_file(".ply", body))[0])
        elif kind == "bin":
            pts = read_bin(_file(".bin", body))
            assert pts.ndim == 2 and pts.shape[1] == 4
        elif kind == "label":
            read_label(
                _file(".label", body), n_points=len(body) // 4 if body[:1] == b"\0" else None
            )
        elif kind == "cloud2":
            _check(pointcloud2_to_frame(_cloud2(_Bytes(body))))
        elif kind == "yaml":
            Config.from_yaml(_file(".yaml", body))
        else:
            from undergrowth.io.rosbag import RosbagLoader

            loader = RosbagLoader(_file(".bag", body))
            if len(loader):
                _check(loader[0])
    except (DataError, ConfigError):
        pass


def main() -> None:
    if atheris is None:
        sys.exit("fuzz_loaders: needs atheris: pip install 'undergrowth[fuzz]'")
    atheris.instrument_all()  # the editable install's import hook defeats instrument_imports
    atheris.Setup(sys.argv, one_input)
    atheris.Fuzz()


if __name__ == "__main__":
    main()

"""Loader benchmark: milliseconds to load one frame from each real source in ../shared/data.

Prints figures; asserts nothing about time. Run: .venv/bin/python bench/bench_io.py
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from _common import DATA, machine, median_seconds
from undergrowth import io
from undergrowth.io.mcap_writer import McapWriter

SOURCES = [
    ("semantickitti/sequences/00", {}, "KITTI HDL-64, labels + rings + columns + pose"),
    ("patchwork_ouster128", {}, "Ouster-128 PCD, binary_compressed (pure-Python LZF)"),
    ("embag_rosbag/test.bag", {}, "ROS 1 bag, Luminar PointCloud2"),
    ("embag_rosbag/test.bag", {"topic": "/base_scan"}, "ROS 1 bag, LaserScan"),
]


def main() -> None:
    print(machine())
    print(f"{'source':<58} {'points':>8} {'ms/frame':>9} {'IQR':>6}")
    for relative, options, what in SOURCES:
        path = DATA / relative
        if not path.exists():
            print(f"{what:<58} absent ({path})")
            continue
        loader = io.open(path, **options)
        n = len(loader[0])
        med, iqr = median_seconds(lambda loader=loader: loader[0], repeat=7)
        print(f"{what:<58} {n:>8} {1e3 * med:>9.1f} {1e3 * iqr:>6.1f}")
    kitti = DATA / SOURCES[0][0]
    if kitti.exists():
        frame = io.open(kitti)[0]
        with tempfile.TemporaryDirectory() as tmp:

            def write() -> None:
                with McapWriter(Path(tmp) / "f.mcap") as w:
                    w.log_frame(frame.stamp, frame.points, frame.fields["label"], pose=frame.pose)

            med, iqr = median_seconds(write, repeat=7)
        print(f"{'MCAP writer, one KITTI frame with labels and pose':<58} {len(frame):>8} "
              f"{1e3 * med:>9.1f} {1e3 * iqr:>6.1f}")  # fmt: skip


if __name__ == "__main__":
    main()

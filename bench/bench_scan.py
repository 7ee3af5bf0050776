"""Scan-analysis benchmark: microseconds per vertical scan, milliseconds per spinning frame.

Prints figures; asserts nothing about time. Run: make bench  (or python bench/bench_scan.py)
"""

from __future__ import annotations

import argparse

import numpy as np

import undergrowth as ug
from _common import DATA, machine, median_seconds, spinning_frame
from undergrowth.synthetic import synthetic_scan


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=30)
    args = ap.parse_args()
    print(f"machine: {machine()}")
    print(f"undergrowth {ug.__version__}; medians of {args.repeat} runs (IQR in brackets)\n")
    analyzer = ug.ScanAnalyzer()

    scan = synthetic_scan("grass")

    def one_scan():
        return analyzer.analyze_scan(scan.points, scan.sensor)

    t, iqr = median_seconds(one_scan, 20 * args.repeat)
    print(
        f"vertical scan (LMS291, 361 beams, {len(scan.points)} returns): "
        f"{t * 1e6:8.1f} us per scan  [{iqr * 1e6:.1f}]"
    )

    pts, col = spinning_frame()
    sensor = np.array([0.0, 0.0, 1.73])
    finite = int(np.isfinite(pts).all(axis=1).sum())
    for name, column in (("columns given", col), ("binned by azimuth", None)):
        t, iqr = median_seconds(
            lambda column=column: analyzer.analyze_cloud(pts, sensor, column), args.repeat
        )
        print(
            f"64 x 2048 frame ({finite} returns, {name}): {t * 1e3:7.2f} ms per frame  "
            f"[{iqr * 1e3:.2f}]  {t * 1e9 / len(pts):6.1f} ns per point"
        )

    kitti = DATA / "semantickitti/sequences/00/velodyne/000000.bin"
    if kitti.exists():
        raw = np.fromfile(kitti, dtype=np.float32).reshape(-1, 4)
        cloud = raw[:, :3].astype(np.float64) + sensor
        t, iqr = median_seconds(lambda: analyzer.analyze_cloud(cloud, sensor), args.repeat)
        print(
            f"SemanticKITTI 00/000000 ({len(cloud)} points, binned): {t * 1e3:7.2f} ms "
            f"[{iqr * 1e3:.2f}]  {t * 1e9 / len(cloud):6.1f} ns per point"
        )
    else:
        print(f"(SemanticKITTI frame not found under {DATA}; skipped)")


if __name__ == "__main__":
    main()

"""Scan-analysis benchmark: microseconds per vertical scan, milliseconds per spinning frame,
next to Patchwork++ on the same frames when `pypatchworkpp` is installed (the `bench` extra).

Prints figures; asserts nothing about time. Run: make bench  (or python bench/bench_scan.py)
The C++ core alone, without Python: build/dev/bench_scan_core [SCAN.bin|- [HEIGHT [REPEAT]]]
"""

from __future__ import annotations

import argparse

import numpy as np

import undergrowth as ug
from _common import DATA, machine, median_seconds, spinning_frame
from undergrowth.synthetic import synthetic_scan


def _patchwork():
    """Patchwork++ with its default (KITTI) parameters, or None with a hint if absent."""
    try:
        import pypatchworkpp
    except ImportError:
        print("(Patchwork++ not installed: pip install 'undergrowth[bench]' to compare)")
        return None
    params = pypatchworkpp.Parameters()
    params.verbose = False
    return pypatchworkpp.patchworkpp(params)


def _row(label: str, t: float, iqr: float, n: int, reference: float | None = None) -> None:
    ratio = f"  {t / reference:5.2f} x Patchwork++" if reference else ""
    print(f"{label:52s} {t * 1e3:8.2f} ms  [{iqr * 1e3:5.2f}]  {t * 1e9 / n:6.1f} ns/point{ratio}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=30)
    args = ap.parse_args()
    print(f"machine: {machine()}")
    print(f"undergrowth {ug.__version__}; medians of {args.repeat} runs (IQR in brackets)\n")
    analyzer = ug.ScanAnalyzer()
    patchwork = _patchwork()

    scan = synthetic_scan("grass")
    t, iqr = median_seconds(lambda: analyzer.analyze_scan(scan.points, scan.sensor), 600)
    print(
        f"{'one LMS291 vertical scan (' + str(len(scan.points)) + ' returns)':52s} "
        f"{t * 1e6:8.1f} us  [{iqr * 1e6:5.1f}]"
    )

    pts, col = spinning_frame()
    sensor = np.array([0.0, 0.0, 1.73])
    finite = np.isfinite(pts).all(axis=1)
    t_pw = None
    if patchwork is not None:
        frame = np.zeros((int(finite.sum()), 4), dtype=np.float32)  # x, y, z, intensity
        frame[:, :3] = pts[finite] - sensor
        t_pw, iqr = median_seconds(lambda: patchwork.estimateGround(frame), args.repeat)
        _row("synthetic 64 x 2048 frame: Patchwork++", t_pw, iqr, int(finite.sum()))
    for name, column in (("columns given", col), ("binned by azimuth", None)):
        t, iqr = median_seconds(
            lambda column=column: analyzer.analyze_cloud(pts, sensor, column), args.repeat
        )
        _row(f"synthetic 64 x 2048 frame: ours, {name}", t, iqr, int(finite.sum()), t_pw)

    kitti = DATA / "semantickitti/sequences/00/velodyne/000000.bin"
    if not kitti.exists():
        print(f"(SemanticKITTI frame not found under {DATA}; skipped)")
        return
    raw = np.fromfile(kitti, dtype=np.float32).reshape(-1, 4)
    cloud = raw[:, :3].astype(np.float64) + sensor
    t_pw = None
    if patchwork is not None:
        t_pw, iqr = median_seconds(lambda: patchwork.estimateGround(raw), args.repeat)
        _row("SemanticKITTI 00/000000: Patchwork++", t_pw, iqr, len(raw))
    t, iqr = median_seconds(lambda: analyzer.analyze_cloud(cloud, sensor), args.repeat)
    _row("SemanticKITTI 00/000000: ours, binned by azimuth", t, iqr, len(raw), t_pw)


if __name__ == "__main__":
    main()

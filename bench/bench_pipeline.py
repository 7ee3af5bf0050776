"""Pipeline benchmark: ms per frame for each stage (transform, scan analysis, map update with
voxel traversal, sector maps), on an HDL-64 frame of SemanticKITTI and a synthetic 64 x 2048
frame, driving forward so the map scrolls. Prints figures; asserts nothing.

Run: python bench/bench_pipeline.py [--frames N]
"""

from __future__ import annotations

import argparse
import statistics

import numpy as np

import undergrowth as ug
from _common import DATA, machine, spinning_frame


def _drive(pipe: ug.Pipeline, points: np.ndarray, column, frames: int) -> dict[str, float]:
    times: dict[str, list[float]] = {}
    for k in range(frames):
        pose = np.eye(4)
        pose[0, 3] = 0.2 * k  # 2 m/s at 10 Hz: the map scrolls every few frames
        out = pipe.process(points, pose, column=column)
        if k >= 3:  # warm-up
            for stage, ms in out.timing.items():
                times.setdefault(stage, []).append(ms)
    return {stage: statistics.median(v) for stage, v in times.items()}


def _print(label: str, n: int, t: dict[str, float], pipe: ug.Pipeline) -> None:
    stages = "  ".join(f"{s} {t[s]:6.2f}" for s in ("transform", "analysis", "map", "sensors"))
    print(
        f"{label:40s} {n:7d} pts  total {t['total']:6.2f} ms  ({stages})  "
        f"map {pipe.map.nbytes / 2**20:.1f} MiB"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--frames", type=int, default=30)
    args = ap.parse_args()
    print(f"machine: {machine()}")
    print(f"undergrowth {ug.__version__}; medians over {args.frames - 3} frames [ms]\n")
    cfg = ug.Config()
    cfg.mount.x, cfg.mount.y, cfg.mount.z = 0.0, 0.0, 1.73
    pts, col = spinning_frame()
    pipe = ug.Pipeline(cfg)
    sensor_frame = pts - np.array([0.0, 0.0, 1.73])
    _print(
        "synthetic 64 x 2048, columns given",
        len(pts),
        _drive(pipe, sensor_frame, col, args.frames),
        pipe,
    )
    kitti = DATA / "semantickitti/sequences/00/velodyne/000000.bin"
    if kitti.exists():
        raw = np.fromfile(kitti, dtype=np.float32).reshape(-1, 4)[:, :3]
        pipe = ug.Pipeline(cfg)
        _print(
            "SemanticKITTI 00/000000, binned", len(raw), _drive(pipe, raw, None, args.frames), pipe
        )
    else:
        print(f"(SemanticKITTI frame not found under {DATA}; skipped)")


if __name__ == "__main__":
    main()

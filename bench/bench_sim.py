"""Simulator benchmark: rays per second of one HDL-64 frame over forest_edge, on one core.

The caster is single-threaded C++ (undergrowth._sim); a frame is 64 x 2083 rays. Prints the
median over --repeat frames (interquartile range in brackets), the other sensors, and the
cost of loading the world and of its truth map. Asserts nothing about time.
Run: python bench/bench_sim.py [--repeat N]
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # one core: no BLAS threads beside ours

import undergrowth as ug  # noqa: E402
from _common import machine, median_seconds  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=30)
    ap.add_argument("--scenario", default="forest_edge")
    args = ap.parse_args()
    print(f"machine: {machine()}")
    print(f"undergrowth {ug.__version__}; medians of {args.repeat} frames (IQR in brackets)\n")
    t0 = time.perf_counter()
    world = ug.sim.load_scenario(args.scenario)
    print(f"load {args.scenario}: {time.perf_counter() - t0:.2f} s, {len(world.objects)} objects")
    pose = world.sensor_pose()
    for name in ["hdl64", *[n for n in ug.sim.sensors() if n != "hdl64"]]:
        sensor = ug.sim.sensor(name)
        frames = [0]

        def frame(sensor=sensor, frames=frames):
            frames[0] += 1  # a new time each call: new random draws, nothing cached
            return world.scan(sensor, pose, t=0.1 * frames[0])

        t, iqr = median_seconds(frame, args.repeat if name == "hdl64" else max(5, args.repeat // 3))
        returns = len(frame())
        what = "vertical scan" if sensor.panned else "frame"
        print(
            f"{name:17s} {sensor.rings:3d} x {sensor.columns:4d} rays per {what}: "
            f"{sensor.rays / t / 1e6:5.2f} M rays/s  ({t * 1e3:.2f} ms [{iqr * 1e3:.2f}], "
            f"{returns} returns)"
        )
    t, iqr = median_seconds(lambda: world.truth_map(0.2), 5, warmup=1)
    print(f"truth map at 0.2 m ({world.truth_map(0.2).shape}): {t * 1e3:.0f} ms [{iqr * 1e3:.0f}]")


if __name__ == "__main__":
    main()

"""Soak benchmark: a long simulated drive (default 10,000 frames) through one Pipeline.

The robot laps a 30 m x 30 m rectangle in the ``forest_edge`` scenario at 2 m/s with the
simulated Velodyne VLP-16 (10 Hz, about 18,000 points a frame: a cheap sensor), so the map scrolls
in every direction, again and again. It measures what must not drift over a long run:

- memory: the process's resident set (RSS) after warm-up against the end, and the map's bytes;
- NaN: every ``check_every`` frames, the layers that must be finite where the map knows a
  field (elevation where ground was seen; rating, critical, obstacle where known) and the
  per-point outputs (rating always, ground_distance wherever a point was judged);
- time: the median per-frame pipeline time of the first 1,000 frames against the last 1,000.

Prints its figures; asserts nothing (tests/test_reliability_soak.py runs 300 frames and does).

Run: python bench/bench_soak.py [--frames 10000] [--sensor vlp16]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from dataclasses import dataclass, field

import numpy as np

import undergrowth as ug
from undergrowth.simdrive import along, sense

_PAGE = os.sysconf("SC_PAGE_SIZE")
LOOP = np.array([[0.0, -15.0], [30.0, -15.0], [30.0, 15.0], [0.0, 15.0], [0.0, -15.0]])


def rss_mb() -> float:
    """Resident set size of this process [MiB] (Linux /proc)."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * _PAGE / 2**20


@dataclass
class SoakResult:
    frames: int
    sensor: str
    seconds: float = 0.0
    points: int = 0
    ms: list[float] = field(default_factory=list)  # pipeline total per frame
    rss: list[tuple[int, float]] = field(default_factory=list)  # (frame, MiB)
    map_bytes: list[tuple[int, int]] = field(default_factory=list)
    nan_leaks: list[str] = field(default_factory=list)
    checks: int = 0

    def window(self, first: bool, n: int = 1000) -> float:
        """Median ms of the first (or last) n frames, n at most a third of the run."""
        n = max(1, min(n, len(self.ms) // 3))
        part = self.ms[:n] if first else self.ms[-n:]
        return statistics.median(part)

    def rss_growth(self, warmup: int) -> float:
        """[MiB] RSS at the end minus RSS after `warmup` frames."""
        after = [m for k, m in self.rss if k >= warmup]
        return after[-1] - after[0] if after else float("nan")


def _position(distance: float) -> tuple[float, float, float]:
    lap = float(np.sum(np.linalg.norm(np.diff(LOOP, axis=0), axis=1)))
    return along(LOOP, distance % lap)


def _check(pipe: ug.Pipeline, out: ug.FrameResult, k: int, res: SoakResult) -> None:
    res.checks += 1
    layers = pipe.map.layers
    known = layers["known"] == 1.0
    ground = layers["ground"] == 1.0
    if np.isnan(layers["known"]).any():
        res.nan_leaks.append(f"frame {k}: NaN in 'known'")
    if not np.isfinite(layers["elevation"][ground]).all():
        res.nan_leaks.append(f"frame {k}: non-finite elevation where ground was seen")
    for name in ("rating", "critical", "obstacle"):
        if not np.isfinite(layers[name][known]).all():
            res.nan_leaks.append(f"frame {k}: non-finite {name} in a known field")
    if not np.isfinite(out.rating).all():
        res.nan_leaks.append(f"frame {k}: non-finite per-point rating")
    judged = out.label != ug.PointClass.UNKNOWN
    if not np.isfinite(out.ground_distance[judged]).all():
        res.nan_leaks.append(f"frame {k}: NaN ground_distance on a judged point")
    for s in pipe.sensors.values():
        if np.isnan(s.distance).any():
            res.nan_leaks.append(f"frame {k}: NaN distance in sensor {s.name}")


def soak(
    frames: int = 10_000,
    sensor: str = "vlp16",
    speed: float = 2.0,
    check_every: int = 100,
    scenario: str = "forest_edge",
    progress: bool = False,
) -> SoakResult:
    """Drives `frames` frames and measures memory, NaN leaks and per-frame time."""
    world = ug.sim.load_scenario(scenario, seed=0)
    s = ug.sim.sensor(sensor)
    pipe = ug.Pipeline(world.config)
    res = SoakResult(frames=frames, sensor=sensor)
    start = time.perf_counter()
    for k in range(frames):
        t = k * s.period
        x, y, yaw = _position(speed * t)
        vehicle = world.vehicle_pose(x, y, yaw)
        _, out = sense(world, s, pipe, vehicle, t)
        res.ms.append(out.timing["total"])
        res.points += len(out)
        if k % check_every == 0 or k == frames - 1:
            _check(pipe, out, k, res)
            res.rss.append((k, rss_mb()))
            res.map_bytes.append((k, pipe.map.nbytes))
            if progress and k % (10 * check_every) == 0:
                print(f"  frame {k:6d}: {rss_mb():7.1f} MiB, {res.ms[-1]:6.1f} ms", flush=True)
    res.seconds = time.perf_counter() - start
    return res


def report(res: SoakResult, warmup: int) -> str:
    first, last = res.window(True), res.window(False)
    n = max(1, min(1000, len(res.ms) // 3))
    lines = [
        f"soak: {res.frames} frames of {res.sensor} in forest_edge, {res.points:,} points, "
        f"{res.seconds:.0f} s wall ({1000 * res.seconds / res.frames:.1f} ms/frame incl. sim)",
        f"  pipeline ms/frame, median: first {n} {first:.2f}, last {n} {last:.2f} "
        f"(last/first {last / first:.3f})",
        f"  RSS: {res.rss[0][1]:.1f} MiB at frame 0, "
        f"{next(m for k, m in res.rss if k >= warmup):.1f} MiB after {warmup} frames, "
        f"{res.rss[-1][1]:.1f} MiB at the end (growth after warm-up "
        f"{res.rss_growth(warmup):+.1f} MiB)",
        f"  map bytes: {res.map_bytes[0][1]:,} -> {res.map_bytes[-1][1]:,}",
        f"  NaN checks: {res.checks}, leaks: {len(res.nan_leaks)}"
        + ("" if not res.nan_leaks else f" (first: {res.nan_leaks[0]})"),
    ]
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--frames", type=int, default=10_000)
    parser.add_argument("--sensor", default="vlp16")
    parser.add_argument("--check-every", type=int, default=100)
    args = parser.parse_args()
    res = soak(args.frames, args.sensor, check_every=args.check_every, progress=True)
    print(report(res, warmup=min(1000, args.frames // 3)))


if __name__ == "__main__":
    main()

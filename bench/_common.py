"""Helpers shared by the benchmarks: machine details, timing, synthetic frames."""

from __future__ import annotations

import os
import platform
import statistics
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

_REPO = Path(__file__).resolve().parents[1]
DATA = Path(os.environ.get("UNDERGROWTH_DATA", _REPO.parent / "shared" / "data"))


def machine() -> str:
    cpu = platform.processor() or "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return (
        f"{cpu}; {os.cpu_count()} logical cores; {platform.system()} {platform.release()}; "
        f"Python {platform.python_version()}; numpy {np.__version__}"
    )


def median_seconds(fn: Callable[[], object], repeat: int, warmup: int = 2) -> tuple[float, float]:
    """Median and interquartile spread [s] of repeat calls (after warm-up calls)."""
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    q = statistics.quantiles(times, n=4) if len(times) >= 4 else [min(times), 0, max(times)]
    return statistics.median(times), q[2] - q[0]


def spinning_frame(
    rings: int = 64, columns: int = 2048, height: float = 1.73, seed: int = 0
) -> tuple[np.ndarray, np.ndarray]:
    """An organised frame of an Ouster-like sensor over flat ground with trees and grass.

    Returns points (rings * columns, 3) in the gravity-aligned vehicle frame (sensor at
    (0, 0, height)) and the column id of each point.
    """
    rng = np.random.default_rng(seed)
    elev = np.radians(np.linspace(-16.6, 16.6, rings))
    azim = np.linspace(-np.pi, np.pi, columns, endpoint=False)
    az, el = np.meshgrid(azim, elev, indexing="ij")
    d = np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)], axis=-1)
    d = d.reshape(-1, 3)
    col = np.repeat(np.arange(columns, dtype=np.int32), rings)
    t = np.full(d.shape[0], np.inf)
    down = d[:, 2] < -1e-6
    t[down] = height / -d[down, 2]
    # Trees: vertical cylinders of radius 0.2 m.
    for cx, cy in rng.uniform(-25, 25, size=(40, 2)):
        if np.hypot(cx, cy) < 3.0:
            continue
        a = d[:, 0] ** 2 + d[:, 1] ** 2
        b = -2.0 * (d[:, 0] * cx + d[:, 1] * cy)
        c = cx * cx + cy * cy - 0.04
        disc = b * b - 4 * a * c
        ok = disc > 0
        tc = np.where(ok, (-b - np.sqrt(np.where(ok, disc, 0.0))) / (2 * a), np.inf)
        t = np.where((tc > 0) & (tc < t), tc, t)
    # Grass: beams stop early with some probability.
    grass = rng.random(t.shape) < 0.15
    t = np.where(grass & np.isfinite(t), t * rng.uniform(0.9, 1.0, t.shape), t)
    hit = np.isfinite(t) & (t <= 120.0)
    pts = np.full(d.shape, np.nan)
    pts[hit] = d[hit] * t[hit, None]
    pts[hit, 2] += height
    return pts, col

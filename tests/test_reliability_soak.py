"""A short soak (bench/bench_soak.py, 300 frames instead of 10,000): over a simulated drive
that scrolls the map in every direction, memory stays flat after warm-up and no NaN reaches
a map layer, a sensor or a per-point output that must be finite."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

BENCH = Path(__file__).resolve().parents[1] / "bench" / "bench_soak.py"


def _bench():
    spec = importlib.util.spec_from_file_location("bench_soak", BENCH)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


def test_short_soak_keeps_memory_flat_and_layers_finite():
    bench = _bench()
    res = bench.soak(frames=300, check_every=25)
    print(bench.report(res, warmup=100))
    assert res.checks >= 12 and res.nan_leaks == []
    assert res.rss_growth(warmup=100) < 40.0  # MiB, after the map has filled
    assert res.map_bytes[-1][1] < 64 * 2**20
    assert all(ms > 0 for ms in res.ms)

"""``undergrowth eval --timing``: each system alone in a fresh process on the same frames.

Each system runs in its own spawned process, so its peak memory is its own: the figure is
the growth of the process's peak resident set (``VmHWM``, reset through
``/proc/self/clear_refs`` once the frames are loaded) over its resident set at that moment.
Times are medians over frames and repeats.
"""

from __future__ import annotations

import gc
import math
import multiprocessing
import resource
import statistics
import time
from typing import Any

import numpy as np

__all__ = ["ISOLATED", "measure", "measure_all"]

#: What --timing measures: our scan analysis alone, our pipeline, the peers.
ISOLATED = ("analysis", "pipeline", "patchworkpp", "linefit", "naive")


def _status_mib(key: str) -> float | None:
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith(key + ":"):
                    return float(line.split()[1]) / 1024.0
    except OSError:
        pass
    return None


def _reset_peak() -> float:
    """Resets the peak resident set where Linux allows it; returns the current one [MiB]."""
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
    except OSError:
        pass
    rss = _status_mib("VmRSS")
    return rss if rss is not None else _peak_mib()


def _peak_mib() -> float:
    hwm = _status_mib("VmHWM")
    if hwm is not None:
        return hwm
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def _frames(spec, limit: int) -> tuple[list, Any]:
    from undergrowth.eval import runner

    if spec.kind == "sim":
        world = runner._world(spec)
        cfg = world.config
        gen = runner._frames_of_sim(spec, world)
    else:
        cfg, _ = runner._config(spec, runner.PRESET_OF_LOADER.get(spec.dataloader or "", "ravon"))
        gen = runner._frames_of_dataset(spec, cfg)
    frames = []
    for frame, _truth, _state in gen:
        frames.append(frame)
        if len(frames) >= limit:
            break
    return frames, cfg


def _worker(args: tuple) -> dict[str, Any]:
    spec, system, limit, repeat = args
    from undergrowth import ScanAnalyzer
    from undergrowth.eval.systems import make

    frames, cfg = _frames(spec, limit)
    if system == "analysis":
        analyzer = ScanAnalyzer(cfg)
        inputs = []
        for f in frames:
            pts = np.asarray(f.points, dtype=np.float64)
            v = f.vehicle_from_sensor
            inputs.append((pts @ v[:3, :3].T + v[:3, 3], v[:3, 3].copy(), f.column))

        def run(i: int) -> float:
            p, origin, col = inputs[i]
            t0 = time.perf_counter()
            analyzer.analyze_cloud(p, origin, col)
            return 1e3 * (time.perf_counter() - t0)
    else:
        name = "undergrowth" if system == "pipeline" else system
        opts = {"intensity": spec.kind == "dataset"} if name == "patchworkpp" else {}
        sysm = make(name, cfg, **opts)
        key = {"undergrowth": "pipeline"}.get(name, name)

        def run(i: int) -> float:
            _pred, ms = sysm.predict(frames[i])
            return float(ms[key])

    gc.collect()
    base = _reset_peak()
    ms = []
    for _ in range(repeat):
        if system == "pipeline":
            sysm.reset()  # the same drive again, not a jump back to its start
        ms.extend(run(i) for i in range(len(frames)))
    points = sum(len(f.points) for f in frames) * repeat
    return {
        "ms_median": statistics.median(ms),
        "points_per_s": points / (sum(ms) / 1e3) if sum(ms) > 0 else math.nan,
        "peak_mib": max(0.0, _peak_mib() - base),
        "frames": len(frames),
        "repeat": repeat,
    }


def measure(spec, system: str, frames: int = 10, repeat: int = 3) -> dict[str, Any]:
    """One system alone in a spawned process."""
    ctx = multiprocessing.get_context("spawn")
    with ctx.Pool(1) as pool:
        return pool.apply(_worker, ((spec, system, frames, repeat),))


def measure_all(spec, systems=ISOLATED, frames: int = 10, repeat: int = 3) -> dict[str, Any]:
    """Every system, one after the other (never two at once: they would share the cores)."""
    out = {}
    for s in systems:
        try:
            out[s] = measure(spec, s, frames, repeat)
        except ImportError as e:
            out[s] = {
                "ms_median": math.nan,
                "points_per_s": math.nan,
                "peak_mib": math.nan,
                "skipped": str(e),
            }
    ref = out.get("patchworkpp", {}).get("ms_median", math.nan)
    for t in out.values():
        t["x_patchworkpp"] = t["ms_median"] / ref if ref and not math.isnan(ref) else math.nan
    return out

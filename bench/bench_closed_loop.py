"""Closed-loop benchmark: how fast the simulated drive runs, and where its time goes.

Drives the forest trail and a few sim-eval courses with our system (world -> LMS291 scan ->
Pipeline -> virtual sensors -> behaviours -> vehicle), and prints per drive the simulated and
the wall-clock time, their ratio, the pipeline's medians per scan (analysis, map, sensors)
and the route planner's median per replan. Asserts nothing about time.

Run: python bench/bench_closed_loop.py [--courses N] [--seed S]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # one core: no BLAS threads beside ours

import undergrowth as ug  # noqa: E402
from _common import machine  # noqa: E402
from undergrowth.control import loop, planner  # noqa: E402
from undergrowth.control.evaluate import courses_of, run_course  # noqa: E402


class _Stages:
    """Collects the pipeline's per-stage timings and the planner's wall time per call."""

    def __init__(self) -> None:
        self.stages: dict[str, list[float]] = {}
        self.plans: list[float] = []

    def __enter__(self) -> _Stages:
        self._process, self._plan = ug.Pipeline.process, planner.plan
        stages, plans, process, plan = self.stages, self.plans, self._process, self._plan

        def timed_process(pipe, *args, **kwargs):
            out = process(pipe, *args, **kwargs)
            for stage, ms in out.timing.items():
                stages.setdefault(stage, []).append(ms)
            return out

        def timed_plan(*args, **kwargs):
            t0 = time.perf_counter()
            route = plan(*args, **kwargs)
            plans.append(1e3 * (time.perf_counter() - t0))
            return route

        ug.Pipeline.process, planner.plan = timed_process, timed_plan
        return self

    def __exit__(self, *exc) -> None:
        ug.Pipeline.process, planner.plan = self._process, self._plan


def _row(label: str, task: tuple | str) -> None:
    with _Stages() as s:
        t0 = time.perf_counter()
        if isinstance(task, str):
            res = loop.drive(task, max_time=120.0)
            sim_t, ended = res.time, "reached" if res.reached else res.stuck or "timed out"
        else:
            row = run_course(task)
            sim_t, ended = row["time_s"], row["ended"]
        wall = time.perf_counter() - t0
    med = {k: statistics.median(v) for k, v in s.stages.items()}
    plan = f"{statistics.median(s.plans):5.1f}" if s.plans else "    -"
    ms = {k: med.get(k, float("nan")) for k in ("total", "analysis", "map", "sensors")}
    print(f"{label:30s} {sim_t:6.1f} s sim  {wall:6.1f} s wall  {sim_t / wall:5.1f} x real time"
          f"  scan {ms['total']:5.2f} ms (analysis {ms['analysis']:4.2f}, map {ms['map']:4.2f},"
          f" sensors {ms['sensors']:4.2f})"
          f"  plan {plan} ms x {len(s.plans)}  {ended}")  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--courses", type=int, default=3)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    print(f"machine: {machine()}")
    print(f"undergrowth {ug.__version__}; one process, our system, medians per drive\n")
    _row("forest_trail", "forest_trail")
    for course_seed, difficulty in courses_of(args.courses, args.seed):
        task = ("ours", course_seed, difficulty, "ravon_lms291_pan", 120.0)
        _row(f"course {course_seed} (difficulty {difficulty})", task)


if __name__ == "__main__":
    main()

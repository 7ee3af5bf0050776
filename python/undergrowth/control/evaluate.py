"""``undergrowth sim-eval``: closed-loop drives over random courses for our system and two
baselines driven by the same behaviours (see ``perception.py``), and optionally the truth
upper bound (``truth``: the simulator's own map, so a course it fails is the behaviours' or the
course's failure).

Course i of ``sim_eval(courses=N, seed=S)`` is ``sim.load_scenario("random", seed=S * 1000 + i,
difficulty=d_i)`` with d_i spread evenly over [0.1, 0.9] (mixed difficulty); where
``random_spec`` makes an invalid world (an object off the terrain) the course takes seed +
100000 instead, the same for every system. A course is a success when the robot reaches the
goal (40 m along a trail) with no collision.

Each course's row also says how wide its way is (``course_passage``, on the simulator's truth
map): ``passage_m``, the largest clearance from every critical cell that some path from start
to goal keeps, and ``passage_tactile_m``, the same from tactile cells too (what the bumper
would have to test). A course whose ``passage_m`` is below half the robot's width cannot be
driven without a collision; the summary gives the narrowest of each system's courses.
"""

from __future__ import annotations

import logging
from collections import Counter
from collections.abc import Callable
from typing import Any

import numpy as np

from undergrowth.control.perception import SYSTEMS
from undergrowth.parallel import map_tasks

__all__ = [
    "control_params",
    "course_passage",
    "courses_of",
    "map_course",
    "map_eval",
    "run_course",
    "sim_eval",
    "summarise",
]

_RETRY = 100000  # a course whose random world is invalid takes seed + _RETRY (then again)
_PASSAGES: dict[tuple[int, float], dict[str, float]] = {}  # course_passage by world (run_course)

log = logging.getLogger("undergrowth.control")


def courses_of(n: int, seed: int) -> list[tuple[int, float]]:
    """(scenario seed, difficulty) of each of n courses."""
    if n < 1:
        raise ValueError(f"courses: need at least 1, got {n}")
    diffs = np.linspace(0.1, 0.9, n) if n > 1 else np.array([0.5])
    return [(seed * 1000 + i, round(float(d), 3)) for i, d in enumerate(diffs)]


def control_params(overrides: dict[str, Any] | None) -> Any:
    """ControlParams with overrides {name: value}; an unknown name or a value of the wrong
    kind raises ValueError naming it."""
    import dataclasses

    from undergrowth.control.vehicle import ControlParams

    fields = {f.name: f for f in dataclasses.fields(ControlParams)}
    out = {}
    for name, value in (overrides or {}).items():
        if name not in fields:
            known = ", ".join(fields)
            raise ValueError(f"control parameter '{name}': unknown; choose from {known}")
        try:
            out[name] = float(value)
        except (TypeError, ValueError):
            raise ValueError(f"control parameter '{name}': need a number, got {value!r}") from None
        if not np.isfinite(out[name]):
            raise ValueError(f"control parameter '{name}': need a finite number, got {value!r}")
    return ControlParams(**out)


def _course_world(seed: int, difficulty: float) -> tuple[Any, int]:
    """The course's world and the seed it was made with (see the module's doc)."""
    from undergrowth import sim

    for used in (seed + k * _RETRY for k in range(5)):  # the same for every system
        try:
            return sim.load_scenario("random", seed=used, difficulty=difficulty), used
        except sim.ScenarioError as e:  # random_spec placed something off the terrain
            log.warning("course seed %d: %s; trying seed %d", used, e, used + _RETRY)
    raise ValueError(f"course seed {seed}: no valid random world in 5 tries")


def course_passage(world: Any, resolution: float = 0.1, limit: float = 3.0) -> dict[str, float]:
    """How wide a world's way from start to goal is on its truth map (``planner.widest_passage``
    at resolution [m], capped at limit [m]): {"passage_m": from the critical cells,
    "passage_tactile_m": from the critical and the tactile cells}. Length and turns are
    ignored: a passage at least half the robot's width is needed, not enough."""
    from undergrowth import CRITICAL_OBSTACLES, Obstacle
    from undergrowth.control.planner import widest_passage

    truth = world.truth_map(resolution=resolution)
    obstacle = truth.layers["obstacle"]
    critical = np.isin(obstacle, [int(o) for o in CRITICAL_OBSTACLES])
    tactile = critical | (obstacle == int(Obstacle.TACTILE))
    start = world.start[:2, 3]
    goal = world.goal if world.goal is not None else world.path[-1]
    cells = []
    for name, (x, y) in (("start", start), ("goal", goal)):
        row, col = truth.index(np.array([float(x)]), np.array([float(y)]))
        if row[0] < 0:
            raise ValueError(f"passage: the {name} ({x:.2f}, {y:.2f}) lies outside the terrain")
        cells.append((int(row[0]), int(col[0])))
    return {
        "passage_m": round(widest_passage(critical, resolution, *cells, limit=limit), 2),
        "passage_tactile_m": round(widest_passage(tactile, resolution, *cells, limit=limit), 2),
    }


def run_course(task: tuple) -> dict[str, Any]:
    """One drive: (system, scenario seed, difficulty, sensor, max_time[, params overrides])
    -> its summary."""
    from undergrowth.control.loop import drive

    system, seed, difficulty, sensor, max_time = task[:5]
    params = control_params(task[5] if len(task) > 5 else None)
    world, used = _course_world(seed, difficulty)
    res = drive(world, sensor=sensor, max_time=max_time, system=system, seed=used, params=params)
    out = res.summary()
    out.update({"course_seed": seed, "world_seed": used, "difficulty": difficulty})
    key = (used, difficulty)  # the world's seed and difficulty make it
    if key not in _PASSAGES:  # the same for every system: once per course and process
        _PASSAGES[key] = course_passage(world)
    out.update(_PASSAGES[key])
    return out


def _streamed(tasks: list, workers: int, on_result: Callable) -> list[dict[str, Any]]:
    if workers <= 1:
        rows = []
        for t in tasks:
            rows.append(run_course(t))
            on_result(rows[-1])
        return rows
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    ctx = multiprocessing.get_context("spawn")
    out: list[dict[str, Any] | None] = [None] * len(tasks)
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
        futures = {pool.submit(run_course, t): k for k, t in enumerate(tasks)}
        try:
            for f in as_completed(futures):
                out[futures[f]] = f.result()
                on_result(out[futures[f]])
        except BaseException:
            pool.shutdown(wait=False, cancel_futures=True)  # do not drive the rest for nothing
            raise
    return [r for r in out if r is not None]


def summarise(rows: list[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """Per system: courses, success rate, reached rate, collisions (total and courses with
    one), stalls, mean time and mean speed over the courses reached, and the narrowest
    passage of its courses (``course_passage``)."""
    out = {}
    for system in dict.fromkeys(r["system"] for r in rows):
        mine = [r for r in rows if r["system"] == system]
        reached = [r for r in mine if r["reached"]]
        out[system] = {
            "courses": len(mine),
            "success_rate": round(sum(r["success"] for r in mine) / len(mine), 3),
            "reached_rate": round(len(reached) / len(mine), 3),
            "collisions": int(sum(r["collisions"] for r in mine)),
            "courses_with_collision": int(sum(r["collisions"] > 0 for r in mine)),
            "stalled": int(sum(r["ended"] == "stalled" for r in mine)),
            "mean_time_s": round(float(np.mean([r["time_s"] for r in reached])), 1)
            if reached
            else None,
            "mean_speed_mps": round(float(np.mean([r["mean_speed_mps"] for r in reached])), 3)
            if reached
            else None,
            "tactile_contacts": int(sum(r["tactile_contacts"] for r in mine)),
            "back_offs": int(sum(r["back_offs"] for r in mine)),
        }
        if all("passage_m" in r for r in mine):  # rows of older runs lack it
            out[system]["narrowest_passage_m"] = min(r["passage_m"] for r in mine)
            out[system]["narrowest_passage_tactile_m"] = min(r["passage_tactile_m"] for r in mine)
    return out


def sim_eval(
    courses: int,
    seed: int = 0,
    sensor: str = "ravon_lms291_pan",
    systems: tuple[str, ...] = SYSTEMS,
    max_time: float = 120.0,
    workers: int = 1,
    on_result: Callable[[dict[str, Any]], None] | None = None,
    params: dict[str, float] | None = None,
) -> dict[str, Any]:
    """Drives every system over every course; returns {"courses": per-course rows,
    "summary": per-system figures, "settings": ...}. on_result(row) is called as each drive
    ends (in completion order; the returned rows keep the task order)."""
    unknown = [s for s in systems if s not in SYSTEMS]
    if unknown:
        raise ValueError(f"unknown system '{unknown[0]}'; choose from {', '.join(SYSTEMS)}")
    from undergrowth import sim

    sim.sensor(sensor)  # unknown names fail here, before any process starts
    control_params(params)  # and bad control parameters
    over = {k: float(v) for k, v in (params or {}).items()}
    tasks = [(s, cs, d, sensor, max_time, over) for cs, d in courses_of(courses, seed)
             for s in systems]  # fmt: skip
    if on_result is None:
        rows = map_tasks(run_course, tasks, workers=workers)
    else:
        rows = _streamed(tasks, workers, on_result)
    return {
        "settings": {
            "courses": courses,
            "seed": seed,
            "sensor": sensor,
            "max_time_s": max_time,
            "systems": list(systems),
            "control_params": over,
        },  # fmt: skip
        "summary": summarise(rows),
        "courses": rows,
    }


def map_course(task: tuple) -> dict[str, Any]:
    """One open-loop trail drive: (scenario seed, difficulty, sensor[, TrailScoring]) -> our
    map's scores along the trail (``map_scores.trail_scores``) with the course's seeds."""
    from undergrowth.control.map_scores import TrailScoring, trail_scores

    seed, difficulty, sensor = task[:3]
    scoring = task[3] if len(task) > 3 else TrailScoring()
    world, used = _course_world(seed, difficulty)
    out = {"system": "ours", "course_seed": seed, "world_seed": used, "difficulty": difficulty}
    out.update(trail_scores(world, sensor=sensor, scoring=scoring))
    return out


def map_eval(
    courses: int,
    seed: int = 0,
    sensor: str = "ravon_lms291_pan",
    workers: int = 1,
    scoring: Any = None,
) -> dict[str, Any]:
    """Our map along the trails of sim-eval's courses, open loop (``sim-eval --open-loop``):
    {"settings", "summary", "courses"}; the summary sums the courses' false critical
    field-seconds (total and by type) and found truth-critical cell-seconds, and gives per
    vegetation band the ground error: field-seconds, mean |error| [m], and the shares more
    than ``ground_error`` too high and too low."""
    from dataclasses import asdict

    from undergrowth import sim
    from undergrowth.control.map_scores import TrailScoring, ground_summary

    sim.sensor(sensor)  # unknown names fail here, before any process starts
    scoring = scoring if scoring is not None else TrailScoring()
    tasks = [(cs, d, sensor, scoring) for cs, d in courses_of(courses, seed)]
    rows = map_tasks(map_course, tasks, workers=workers)
    by_type: dict[str, int] = {}
    for r in rows:
        for k, v in r["false_by_type"].items():
            by_type[k] = by_type.get(k, 0) + v
    counts: Counter = Counter()  # the courses' ground rows back as ground_scores counts
    for r in rows:
        for band, g in r["ground"].items():
            counts["ground " + band] += g["fields"]
            counts["high " + band] += g["high"]
            counts["low " + band] += g["low"]
            counts["abs " + band] += g["mean_abs_m"] * g["fields"]
    ground = ground_summary(counts)
    snapshots = sum(r["snapshots"] for r in rows)
    truth = sum(r["truth"] for r in rows)
    found = sum(r["found"] for r in rows)
    false = sum(r["false"] for r in rows)
    return {
        "settings": {"courses": courses, "seed": seed, "sensor": sensor, **asdict(scoring)},
        "summary": {
            "courses": len(rows),
            "snapshots": snapshots,
            "false": false,
            "false_per_snapshot": round(false / snapshots, 2) if snapshots else None,
            "false_by_type": dict(sorted(by_type.items(), key=lambda kv: -kv[1])),
            "truth": truth,
            "found": found,
            "found_rate": round(found / truth, 3) if truth else None,
            "ground": {
                band: {
                    "fields": g["fields"],
                    "mean_abs_m": round(g["mean_abs_m"], 3),
                    "high_share": round(g["high"] / g["fields"], 4),
                    "low_share": round(g["low"] / g["fields"], 4),
                }
                for band, g in ground.items()
            },
        },
        "courses": rows,
    }

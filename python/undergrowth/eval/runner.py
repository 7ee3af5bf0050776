"""``undergrowth eval``: systems side by side over labelled recordings and simulated drives.

One task per source (a labelled sequence or a simulator scenario); tasks run serially, in
local processes or on Ray (``undergrowth.parallel``) and return plain counts, so the pooled
report is the same however they ran. Within a task every system sees the same frames, one
after the other, and is timed on each.
"""

from __future__ import annotations

import logging
import math
import statistics
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from undergrowth.config import Config
from undergrowth.eval.metrics import Counts, Scope, count, scores
from undergrowth.eval.systems import SYSTEMS, EvalFrame, available, make
from undergrowth.eval.truth import Truth, rellis_truth, semantickitti_truth, sim_truth
from undergrowth.run import PRESET_OF_LOADER, parse_frames

log = logging.getLogger(__name__)

__all__ = ["BANDS", "SourceResult", "SourceSpec", "evaluate", "evaluate_source", "source_spec"]

#: Distance bands [m] of the map-level confusion (simulator).
BANDS = ((0.0, 5.0), (5.0, 10.0), (10.0, 15.0), (15.0, 20.0))
#: A solid object counts as found when this share of its scored returns is critical.
OBJECT_FOUND_SHARE = 0.1
#: ... and is scored when it has at least this many returns within the near range.
OBJECT_MIN_RETURNS = 10
#: The Patchwork paper's 1.30 m under a 1.73 m sensor: vegetation this low counts as ground.
LOW_VEGETATION_HEIGHT = 0.43  # [m] over the ground
LABELLED_LOADERS = ("semantickitti", "rellis")


@dataclass
class SourceSpec:
    """What one evaluation task reads. kind "dataset": ``path`` (+ ``dataloader``); kind
    "sim": ``scenario`` driven with ``sensor`` from its start towards its goal at ``speed``."""

    kind: str
    name: str
    path: str = ""
    dataloader: str | None = None
    scenario: str = ""
    seed: int = 0
    sensor: str = "hdl64"
    speed: float = 1.0
    frames: str | None = None
    preset: str | None = None
    config: str | None = None
    systems: tuple[str, ...] | None = None  # None: every system whose package is installed
    max_range: float | None = None
    near: float = 15.0
    map_every: int = 10


@dataclass
class SourceResult:
    """What a task returns: counts per system (pooled and per frame), timings per system and
    stage [ms per frame], points per frame, object tallies, and simulator extras."""

    name: str
    kind: str
    loader: str
    preset: str
    scope: dict[str, float]
    frames: list[str] = field(default_factory=list)
    points: list[int] = field(default_factory=list)
    counts: dict[str, dict[str, int]] = field(default_factory=dict)
    per_frame: dict[str, list[dict[str, int]]] = field(default_factory=dict)
    ms: dict[str, list[float]] = field(default_factory=dict)
    objects: dict[str, dict[str, list[int]]] = field(default_factory=dict)
    hidden_rocks: list[int] = field(default_factory=list)
    map_bands: list[dict[str, Any]] = field(default_factory=list)
    seconds: float = 0.0
    snapshot: dict[str, Any] | None = None  # the last frame, for the comparison picture

    def as_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d.pop("snapshot")
        return d


def source_spec(text: str, **options: Any) -> SourceSpec:
    """A path to a labelled recording, or the name of a simulator scenario."""
    from undergrowth import io, sim

    p = Path(text)
    if p.exists():
        loader = options.pop("dataloader", None) or io.guess(p)
        if loader not in LABELLED_LOADERS:
            raise ValueError(
                f"{text}: a {loader} recording has no labels to score against; "
                f"eval reads {', '.join(LABELLED_LOADERS)} folders or simulator scenarios"
            )
        name = p.name if p.name not in ("velodyne", "") else p.parent.name
        return SourceSpec(kind="dataset", name=name, path=str(p), dataloader=loader, **options)
    if text in sim.scenarios() or text.endswith((".yaml", ".yml")):
        options.pop("dataloader", None)
        return SourceSpec(kind="sim", name=Path(text).stem, scenario=text, **options)
    raise ValueError(
        f"{text}: neither an existing path nor a simulator scenario ({', '.join(sim.scenarios())})"
    )


def _config(spec: SourceSpec, default_preset: str) -> tuple[Config, str]:
    if spec.config:
        return Config.from_yaml(spec.config), spec.config
    name = spec.preset or default_preset
    return Config.preset(name), name


def _mount(cfg: Config) -> np.ndarray:
    from undergrowth.run import _mount as mount

    return mount(cfg)


def _frames_of_dataset(spec: SourceSpec, cfg: Config):
    from undergrowth import io

    loader = io.open(spec.path, dataloader=spec.dataloader, labels=True)
    mount = _mount(cfg)
    truth_of = semantickitti_truth if spec.dataloader == "semantickitti" else rellis_truth
    low_z = LOW_VEGETATION_HEIGHT - float(cfg.mount.z)
    for i in parse_frames(spec.frames, len(loader)):
        f = loader[i]
        pose = f.pose if f.pose is not None else np.eye(4)
        ev = EvalFrame(
            points=f.points,
            sensor_pose=pose,
            vehicle_from_sensor=mount,
            intensity=f.fields.get("intensity"),
            column=f.column,
            stamp=f.stamp,
            name=f.name or f"{i:06d}",
        )
        yield ev, truth_of(f.labels, f.points, low_vegetation_z=low_z), None


def _world(spec: SourceSpec, cfg: Config | None = None):
    from undergrowth import sim

    return sim.load_scenario(spec.scenario, seed=spec.seed, config=cfg)


def _frames_of_sim(spec: SourceSpec, world):
    from undergrowth import sim
    from undergrowth.simdrive import along

    s = sim.sensor(spec.sensor)
    start = np.asarray(world.start)[:2, 3] if np.ndim(world.start) == 2 else world.start
    waypoints = np.array([start, np.asarray(world.goal, dtype=float)[:2]])
    length = float(np.linalg.norm(waypoints[1] - waypoints[0]))
    n = int(length / (spec.speed * s.period)) + 1
    for k in parse_frames(spec.frames, n):
        t = k * s.period
        x, y, yaw = along(waypoints, spec.speed * t)
        vehicle = world.vehicle_pose(x, y, yaw)
        mount = world.sensor_pose(vehicle)
        scan = world.scan(s, mount, t)
        column = np.zeros(len(scan.points), np.int32) if s.panned else scan.column
        ev = EvalFrame(
            points=scan.points,
            sensor_pose=mount,
            vehicle_from_sensor=np.linalg.inv(vehicle) @ mount,
            column=column,
            stamp=t,
            name=f"{k:06d}",
        )
        yield ev, sim_truth(scan), (k, vehicle)


def _tally_objects(
    tally: dict[int, list[int]], truth: Truth, critical: np.ndarray, scored: np.ndarray
) -> None:
    sel = scored & (truth.instance >= 0)
    if not sel.any():
        return
    ids, inverse = np.unique(truth.instance[sel], return_inverse=True)
    returns = np.bincount(inverse, minlength=len(ids))
    hits = np.bincount(inverse, weights=critical[sel].astype(float), minlength=len(ids))
    for i, r, h in zip(ids.tolist(), returns.tolist(), hits.tolist(), strict=True):
        t = tally.setdefault(int(i), [0, 0])
        t[0] += int(r)
        t[1] += int(h)


def map_bands(pipe, truth_map, centre: np.ndarray, bands=BANDS) -> list[dict[str, Any]]:
    """Our map's critical cells against the truth map's, per distance band from ``centre``,
    over the cells our map knows. A truth-critical cell is found if our map is critical within
    one field of it; one of our critical cells is false if no truth cell within one field of
    it is critical."""
    from undergrowth import CRITICAL_OBSTACLES

    ours = pipe.map.layers
    known = ours["known"] == 1.0
    critical = np.nan_to_num(ours["critical"]) == 1.0
    res = pipe.map.resolution
    rows, cols = np.nonzero(known)
    x0, y0 = pipe.map.origin
    xs, ys = x0 + (cols + 0.5) * res, y0 + (rows + 0.5) * res
    crit_ids = [int(o) for o in CRITICAL_OBSTACLES]
    t_crit = np.isin(truth_map.at("obstacle", xs, ys).astype(int), crit_ids)
    t_near = t_crit.copy()
    for dx in (-res, 0.0, res):
        for dy in (-res, 0.0, res):
            t_near |= np.isin(truth_map.at("obstacle", xs + dx, ys + dy).astype(int), crit_ids)
    dil = critical.copy()
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            dil |= np.roll(np.roll(critical, dr, axis=0), dc, axis=1)
    o_crit, o_near = critical[rows, cols], dil[rows, cols]
    kind = np.nan_to_num(ours["obstacle"][rows, cols]).astype(int)
    d = np.hypot(xs - centre[0], ys - centre[1])
    out = []
    for lo, hi in bands:
        b = (d >= lo) & (d < hi)
        false_kind = np.bincount(kind[b & o_crit & ~t_near], minlength=8)[:8]
        out.append(
            {
                "band": [lo, hi],
                "cells": int(b.sum()),
                "truth_critical": int((b & t_crit).sum()),
                "found": int((b & t_crit & o_near).sum()),
                "ours_critical": int((b & o_crit).sum()),
                "false": int((b & o_crit & ~t_near).sum()),
                "truth_free": int((b & ~t_near).sum()),
                # our false critical cells by the map's obstacle type (ug.Obstacle values)
                "false_by_type": [int(v) for v in false_kind],
            }
        )
    return out


def evaluate_source(spec: SourceSpec) -> SourceResult:
    """Runs every system of ``spec`` over its frames; a module-level function, so it can be a
    worker process's or a Ray task's."""
    t_start = time.perf_counter()
    world = truth_map = None
    if spec.kind == "sim":
        cfg, preset = _config(spec, "ravon")
        world = _world(spec, cfg if (spec.config or spec.preset) else None)
        if not (spec.config or spec.preset):
            cfg, preset = world.config, "scenario"
        frames = _frames_of_sim(spec, world)
        truth_map = world.truth_map(resolution=cfg.map.field_size)
        loader = f"sim:{spec.sensor}"
    elif spec.kind == "dataset":
        cfg, preset = _config(spec, PRESET_OF_LOADER.get(spec.dataloader or "", "ravon"))
        frames = _frames_of_dataset(spec, cfg)
        loader = spec.dataloader or ""
    else:
        raise ValueError(f"source kind {spec.kind!r}: one of dataset, sim")
    max_range = float(spec.max_range if spec.max_range is not None else cfg.scan.max_range)
    scope = Scope(
        max_range=max_range,
        near=min(spec.near, max_range),
        solid_top=float(cfg.vehicle.height - cfg.mount.z),
    )
    names = spec.systems
    if names is None:
        names, hints = available(SYSTEMS)
        for hint in hints:
            log.info(hint)
    systems = [
        make(n, cfg, **({"intensity": spec.kind == "dataset"} if n == "patchworkpp" else {}))
        for n in names
    ]
    out = SourceResult(
        name=spec.name, kind=spec.kind, loader=loader, preset=preset, scope=asdict(scope)
    )
    totals = {s.name: Counts() for s in systems}
    tallies: dict[str, dict[int, list[int]]] = {s.name: {} for s in systems}
    band_sum: list[dict[str, Any]] = []
    k = -1
    vehicle = None
    ours = next((s for s in systems if s.name == "undergrowth"), None)
    for k, (frame, truth, sim_state) in enumerate(frames):
        out.frames.append(frame.name)
        out.points.append(len(frame.points))
        pts = np.asarray(frame.points, dtype=np.float64)
        r = np.hypot(pts[:, 0], pts[:, 1])
        scored = (
            (r <= scope.near)
            & ~truth.ignored
            & (truth.solid | truth.tactile)
            & (pts[:, 2] <= scope.solid_top)
        )
        snap: dict[str, Any] = {}
        for s in systems:
            pred, ms = s.predict(frame)
            snap[s.name] = {"critical": pred.critical, "traversable": pred.traversable}
            c = count(truth, pred, pts, scope)
            totals[s.name] = totals[s.name] + c
            out.per_frame.setdefault(s.name, []).append(c.n)
            for stage, v in ms.items():
                out.ms.setdefault(stage, []).append(float(v))
            _tally_objects(tallies[s.name], truth, pred.critical, scored)
        out.snapshot = {"points": pts[:, :2].astype(np.float32), "systems": snap,
                        "truth_solid": truth.solid | truth.negative,
                        "truth_traversable": truth.traversable, "frame": frame.name}  # fmt: skip
        if sim_state is not None:
            vehicle = sim_state[1]
            if ours is not None and spec.map_every > 0 and k % spec.map_every == 0 and k > 0:
                band_sum = _add_bands(band_sum, map_bands(ours.pipe, truth_map, vehicle[:2, 3]))
    if k < 0:
        raise ValueError(f"{spec.name}: no frames selected (--frames {spec.frames})")
    if ours is not None and vehicle is not None:
        band_sum = _add_bands(band_sum, map_bands(ours.pipe, truth_map, vehicle[:2, 3]))
    out.map_bands = band_sum
    out.counts = {n: c.as_dict() for n, c in totals.items()}
    out.objects = {n: {str(i): v for i, v in t.items()} for n, t in tallies.items()}
    if world is not None:
        out.hidden_rocks = _hidden_rocks(world)
    out.seconds = time.perf_counter() - t_start
    return out


def _add_bands(a: list[dict[str, Any]], b: list[dict[str, Any]]) -> list[dict[str, Any]]:
    if not a:
        return b

    def add(k, u, v):
        if k == "band":
            return u
        return [p + q for p, q in zip(u, v, strict=True)] if isinstance(u, list) else u + v

    return [{k: add(k, x[k], y[k]) for k in x} for x, y in zip(a, b, strict=True)]


def _hidden_rocks(world) -> list[int]:
    """Indices of the world's rocks the simulator calls TACTILE: low enough to hide in grass
    and to be pushed against with the bumper."""
    from undergrowth import Obstacle

    return [
        i
        for i, o in enumerate(world.objects)
        if o.kind == "rock" and o.truth_high == int(Obstacle.TACTILE)
    ]


# ----------------------------------------------------------------------------------- pooling


def object_scores(results: list[SourceResult], system: str) -> dict[str, float]:
    """Solid objects with enough returns, found (critical share >= OBJECT_FOUND_SHARE); hidden
    rocks seen (>= 1 scored return) and flagged (>= 1 critical return)."""
    seen = found = 0
    rocks_seen = rocks_flagged = 0
    for r in results:
        tally = r.objects.get(system, {})
        hidden = {str(i) for i in r.hidden_rocks}
        for key, (returns, hits) in tally.items():
            if key not in hidden and returns >= OBJECT_MIN_RETURNS:
                seen += 1
                found += hits >= OBJECT_FOUND_SHARE * returns
        for i in r.hidden_rocks:
            t = tally.get(str(i))
            if t is not None and t[0] > 0:
                rocks_seen += 1
                rocks_flagged += t[1] > 0
    return {
        "objects": seen,
        "object_recall": found / seen if seen else math.nan,
        "hidden_rocks_seen": rocks_seen,
        "hidden_rock_recall": rocks_flagged / rocks_seen if rocks_seen else math.nan,
    }


def timing(results: list[SourceResult]) -> dict[str, dict[str, float]]:
    """Median ms per frame per stage, points per second, ratio to Patchwork++."""
    pts = [p for r in results for p in r.points]
    stages: dict[str, list[float]] = {}
    for r in results:
        for s, v in r.ms.items():
            stages.setdefault(s, []).extend(v)
    out = {}
    ref = statistics.median(stages["patchworkpp"]) if stages.get("patchworkpp") else None
    for s, v in stages.items():
        med = statistics.median(v)
        pps = sum(pts[: len(v)]) / (sum(v) / 1e3) if sum(v) > 0 else math.nan
        out[s] = {
            "ms_median": med,
            "points_per_s": pps,
            "x_patchworkpp": med / ref if ref else math.nan,
        }
    return out


def pooled(results: list[SourceResult]) -> dict[str, Any]:
    """Scores per system over every source, and per source."""
    systems = list(dict.fromkeys(n for r in results for n in r.counts))
    out: dict[str, Any] = {"systems": {}, "sources": {}}
    for n in systems:
        total = Counts.total(Counts.from_dict(r.counts[n]) for r in results if n in r.counts)
        out["systems"][n] = {
            **scores(total),
            **object_scores(results, n),
            "counts": total.as_dict(),
        }
    for r in results:
        out["sources"][r.name] = {n: scores(Counts.from_dict(c)) for n, c in r.counts.items()}
    return out


def evaluate(
    specs: list[SourceSpec], workers: int = 1, ray: str | None = None
) -> list[SourceResult]:
    """Every source, one task each, serially, on ``workers`` processes or on Ray."""
    from undergrowth.parallel import map_tasks

    return map_tasks(evaluate_source, specs, workers=workers, ray=ray)

"""Random placement of objects (``type: scatter``), seeded, checked like written objects."""

from __future__ import annotations

import logging
import math
from typing import Any

import numpy as np
from pydantic import TypeAdapter, ValidationError

from undergrowth.sim.geometry2d import polyline_distance, sample_in_area
from undergrowth.sim.schema import Scenario, ScenarioError
from undergrowth.sim.schema_objects import Object, Scatter

__all__ = ["draw", "expand_scatter"]

log = logging.getLogger(__name__)
_OBJECT = TypeAdapter(Object)
_HAS_YAW = {"rock", "bush"}


def draw(value: Any, rng: np.random.Generator) -> Any:
    """[lo, hi] of two numbers -> uniform draw; lists and dicts -> drawn element-wise."""
    if isinstance(value, dict):
        return {k: draw(v, rng) for k, v in value.items()}
    if isinstance(value, list | tuple):
        if len(value) == 2 and all(isinstance(v, int | float) for v in value):
            lo, hi = sorted(float(v) for v in value)
            return float(rng.uniform(lo, hi))
        return [draw(v, rng) for v in value]
    return value


def _positions(s: Scatter, spec: Scenario, rng: np.random.Generator) -> np.ndarray:
    cand = sample_in_area(s.area, 8 * s.count + 16, rng)
    ok = np.ones(len(cand), dtype=bool)
    if s.keep_clear > 0.0:
        start = np.asarray(spec.start.position)
        ok &= np.hypot(*(cand - start).T) >= s.keep_clear + 2.0
        if spec.trail is not None:
            d = polyline_distance(np.asarray(spec.trail.points), cand[:, 0], cand[:, 1])
            ok &= d >= 0.5 * spec.trail.width + s.keep_clear
    chosen: list[np.ndarray] = []
    for p in cand[ok]:
        if len(chosen) == s.count:
            break
        near = chosen and np.min(np.hypot(*(np.asarray(chosen) - p).T)) < s.min_spacing
        if s.min_spacing > 0.0 and near:
            continue
        chosen.append(p)
    if len(chosen) < s.count:
        log.warning(
            "scatter of %s: placed %d of %d (area too crowded)", s.kind, len(chosen), s.count
        )
    return np.asarray(chosen).reshape(-1, 2)


def _one(s: Scatter, p: np.ndarray, rng: np.random.Generator, where: str):
    params = draw(dict(s.params), rng)
    entry: dict[str, Any] = {"type": s.kind}
    if s.kind == "log":
        length = float(params.pop("length", 4.0))
        yaw = rng.uniform(0.0, 2.0 * math.pi)
        half = 0.5 * length * np.array([math.cos(yaw), math.sin(yaw)])
        entry |= {"start": (p - half).tolist(), "end": (p + half).tolist()}
    else:
        entry["center"] = p.tolist()
        if s.kind in _HAS_YAW and "yaw_deg" not in params:
            entry["yaw_deg"] = float(rng.uniform(0.0, 360.0))
    entry |= params
    try:
        return _OBJECT.validate_python(entry)
    except ValidationError as e:
        first = e.errors()[0]
        key = ".".join(str(k) for k in first["loc"][1:])
        raise ScenarioError(f"{where}.params.{key}: {first['msg']}") from None


def expand_scatter(spec: Scenario, seed: int) -> list[tuple[str, int, Any]]:
    """(where, index, object) for every object of the scenario, scatters replaced by theirs."""
    out = []
    for i, o in enumerate(spec.objects):
        where = f"objects[{i}]"
        if not isinstance(o, Scatter):
            out.append((where, i, o))
            continue
        rng = np.random.default_rng([seed, 100 + i])
        for p in _positions(o, spec, rng):
            out.append((where, i, _one(o, p, rng, where)))
    return out

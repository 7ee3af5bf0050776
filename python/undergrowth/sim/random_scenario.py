"""``random(seed, difficulty)``: a procedural scenario whose hazards grow with difficulty.

difficulty 0 is a gentle meadow with a wide trail; 1 is a steep, rough forest with a narrow
trail squeezed by bushes, rocks hidden in tall grass, low branches, a ditch across the trail,
holes and ledges. The result is an ordinary scenario mapping (see ``schema.py``), so it can be
written out as YAML and edited.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["random_spec"]

_X0, _X1, _Y0, _Y1 = -10.0, 50.0, -20.0, 20.0


def _trail(rng: np.random.Generator, d: float) -> dict[str, Any]:
    xs = np.linspace(0.0, 40.0, 6)
    ys = np.concatenate([[0.0], rng.uniform(-4.0, 4.0, 4) * (0.3 + d), [0.0]])
    return {"points": np.column_stack([xs, ys]).round(2).tolist(), "width": round(3.5 - 1.5 * d, 2)}


def _on_trail(trail: dict[str, Any], f: float) -> np.ndarray:
    """Point at fraction f of the trail's length, and its unit direction."""
    p = np.asarray(trail["points"])
    seg = np.hypot(*np.diff(p, axis=0).T)
    s = f * seg.sum()
    k = min(int(np.searchsorted(np.cumsum(seg), s)), len(seg) - 1)
    u = (p[k + 1] - p[k]) / seg[k]
    return np.concatenate([p[k] + (s - seg[:k].sum()) * u, u])


def _grass(rng: np.random.Generator, d: float, objects: list) -> None:
    for _ in range(2 + int(round(4 * d))):
        c = [float(rng.uniform(_X0 + 8, _X1 - 5)), float(rng.uniform(_Y0 + 4, _Y1 - 4))]
        r = float(rng.uniform(3.0, 8.0))
        h = float(rng.uniform(0.3, 0.4 + 0.5 * d))
        area = {"center": c, "radius": r}
        objects.append(
            {
                "type": "grass",
                "area": area,
                "height": round(h, 2),
                "density": round(float(rng.uniform(0.8, 1.6)), 2),
            }
        )
        objects.append(
            {
                "type": "scatter",
                "kind": "rock",
                "count": 1 + int(round(3 * d)),
                "area": area,
                "params": {
                    "size": [[0.25, 0.5], [0.25, 0.5], [0.2, 0.4]],
                    "height": [0.15, max(0.16, 0.8 * h)],
                },
            }
        )


def _branches(rng: np.random.Generator, d: float, trail: dict, objects: list) -> None:
    for _ in range(3 + int(round(8 * d))):
        q = _on_trail(trail, float(rng.uniform(0.15, 0.95)))
        left = np.array([-q[3], q[2]])
        a, b = q[:2] + 2.5 * left, q[:2] - float(rng.uniform(1.0, 2.5)) * left
        h = float(rng.uniform(0.8, 2.8))
        objects.append(
            {
                "type": "branch",
                "start": [*a.round(2).tolist(), round(h + 0.3, 2)],
                "end": [*b.round(2).tolist(), round(h, 2)],
                "radius": round(float(rng.uniform(0.03, 0.08)), 3),
            }
        )


def _terrain_features(rng: np.random.Generator, d: float, trail: dict) -> list[dict[str, Any]]:
    features: list[dict[str, Any]] = []
    if rng.uniform() < d:
        q = _on_trail(trail, float(rng.uniform(0.4, 0.8)))
        left = np.array([-q[3], q[2]])
        ends = [(q[:2] + 6.0 * left).round(2).tolist(), (q[:2] - 6.0 * left).round(2).tolist()]
        features.append(
            {
                "type": "ditch",
                "points": ends,
                "width": round(0.8 + 1.0 * d, 2),
                "depth": round(0.4 + 0.8 * d, 2),
            }
        )
    for _ in range(int(round(3 * d))):
        c = [float(rng.uniform(5, 45)), float(rng.choice([-1, 1]) * rng.uniform(5, 15))]
        features.append(
            {
                "type": "hole",
                "center": c,
                "radius": round(float(rng.uniform(0.4, 1.0)), 2),
                "depth": round(float(rng.uniform(0.4, 1.0)), 2),
            }
        )
    for _ in range(int(round(2 * d))):
        c = [float(rng.uniform(5, 45)), float(rng.choice([-1, 1]) * rng.uniform(6, 15))]
        features.append(
            {
                "type": "step",
                "center": c,
                "size": [3.0, 2.0],
                "yaw_deg": float(rng.uniform(0, 180)),
                "height": round(0.2 + 0.6 * d, 2),
            }
        )
    q = _on_trail(trail, float(rng.uniform(0.2, 0.9)))
    features.append(
        {"type": "puddle", "center": q[:2].round(2).tolist(), "radius": 1.2, "depth": 0.12}
    )
    return features


def random_spec(seed: int, difficulty: float) -> dict[str, Any]:
    """The scenario mapping of random(seed, difficulty), difficulty in [0, 1]."""
    d = float(difficulty)
    rng = np.random.default_rng([seed, 7])
    trail = _trail(rng, d)
    whole = {
        "center": [0.5 * (_X0 + _X1), 0.5 * (_Y0 + _Y1)],
        "size": [_X1 - _X0 - 2, _Y1 - _Y0 - 2],
    }
    objects: list[dict[str, Any]] = []
    _grass(rng, d, objects)
    objects += [
        {
            "type": "scatter",
            "kind": "tree",
            "count": 10 + int(40 * d),
            "area": whole,
            "keep_clear": 1.5,
            "min_spacing": 2.5,
            "params": {
                "trunk_radius": [0.12, 0.35],
                "height": [6.0, 14.0],
                "canopy": {"radii": [[2.0, 3.5], [2.0, 3.5], [1.2, 2.5]], "base": [2.2, 5.0]},
            },
        },
        {
            "type": "scatter",
            "kind": "bush",
            "count": 10 + int(30 * d),
            "area": whole,
            "keep_clear": round(1.2 - 1.0 * d, 2),
            "params": {"radii": [[0.5, 1.4], [0.5, 1.4], [0.4, 1.1]]},
        },
        {
            "type": "scatter",
            "kind": "rock",
            "count": 10 + int(40 * d),
            "area": whole,
            "keep_clear": 0.5,
            "params": {"size": [[0.2, 0.4 + 0.8 * d], [0.2, 0.4 + 0.8 * d], [0.15, 0.3 + 0.6 * d]]},
        },
    ]
    _branches(rng, d, trail, objects)
    return {
        "name": f"random_{seed}_{d:g}",
        "description": f"procedural world, seed {seed}, difficulty {d:g}",
        "extent": [_X0, _X1, _Y0, _Y1],
        "terrain": {
            "slope_deg": round(float(rng.uniform(0.0, 12.0 * d)), 2),
            "slope_direction_deg": round(float(rng.uniform(0.0, 360.0)), 1),
            "noise": {"amplitude": round(0.05 + 0.3 * d, 3), "wavelength": 10.0},
        },
        "trail": trail,
        "features": _terrain_features(rng, d, trail),
        "objects": objects,
        "start": {"position": [0.0, 0.0], "yaw_deg": 0.0},
        "goal": [40.0, 0.0],
    }

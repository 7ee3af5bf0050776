"""Open-loop map scores along a course's trail (``undergrowth sim-eval --open-loop``).

Closed-loop drives flip about a fifth of the courses both ways for a change that moves a few
fields near the robot's path, so a change to the map that is worth a few courses cannot be
seen in tens of drives. These scores measure the map itself on the same courses without the
loop: the robot follows the course's trail at a set speed (no behaviours), its sensor feeds
``ug.Pipeline``, and once every ``period`` seconds the map is compared with the simulator's
truth map:

- **false critical field-seconds**: our critical fields within ``corridor`` of the trail and
  ``reach`` of the robot with no truth-critical cell within ``tolerance``, summed over the
  snapshots, by our obstacle type. A field that stays false for 5 s counts 5.
- **found truth-critical cell-seconds**: truth-critical cells within ``recall_corridor`` of the
  trail and ``recall_reach`` ahead of the robot (in front of its axle) that have one of our
  critical fields within ``found_within``, against all such cells. Unseen ditch floors count
  as not found, so the rate is below 1 even for a good map; compare it between builds.
- **ground error under vegetation**: each known field's elevation within ``corridor`` of the
  trail and ``reach`` of the robot against the truth's ground, by the truth's vegetation
  height there (``GROUND_BANDS``: bare, low, medium, tall), as field-seconds, the mean
  absolute error and the field-seconds more than ``ground_error`` too high or too low. Cells
  whose truth holds a solid or critical obstacle (a rock's top, a ditch's floor, a trunk) are
  left out: there the map's ground is not the truth's terrain. Seen from afar, the surface
  rides on the grass tops; this says how often, and how far.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from typing import Any

import numpy as np

from undergrowth.config import Config
from undergrowth.sim.geometry2d import polyline_distance

__all__ = ["GROUND_BANDS", "TrailScoring", "ground_scores", "snapshot_scores", "trail_scores"]

# The truth's vegetation height [m] bands of the ground error: (name, from, below).
GROUND_BANDS = (("bare", 0.0, 0.05), ("low", 0.05, 0.3), ("medium", 0.3, 0.6),
                ("tall", 0.6, float("inf")))  # fmt: skip


@dataclass(frozen=True)
class TrailScoring:
    """Where and how the map is scored (distances [m])."""

    corridor: float = 1.5  # our critical fields this close to the trail are scored
    reach: tuple[float, float] = (1.0, 10.0)  # ... at this distance from the robot
    tolerance: float = 0.6  # a truth-critical cell this close makes our field true
    recall_corridor: float = 1.0  # truth-critical cells this close to the trail are scored
    recall_reach: tuple[float, float] = (2.0, 8.0)  # ... at this distance, ahead of the robot
    found_within: float = 0.3  # one of our critical fields this close finds the cell
    period: float = 1.0  # [s] between snapshots
    speed: float = 1.0  # [m/s] along the trail
    ground_error: float = 0.3  # [m] a field's ground this far off the truth's is high or low

    def __post_init__(self) -> None:
        for name in ("corridor", "tolerance", "recall_corridor", "found_within", "period",
                     "speed", "ground_error"):  # fmt: skip
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise ValueError(f"TrailScoring.{name}: need a positive number, got {v!r}")
        for name in ("reach", "recall_reach"):
            lo, hi = getattr(self, name)
            if not (np.isfinite(lo) and np.isfinite(hi) and 0 <= lo < hi):
                raise ValueError(f"TrailScoring.{name}: need 0 <= near < far, got {(lo, hi)}")


def _distance_to(points: np.ndarray, others: np.ndarray, chunk: int = 2048) -> np.ndarray:
    """Shortest distance from each point to the nearest of ``others`` (M, 2)."""
    out = np.empty(len(points))
    for k in range(0, len(points), chunk):
        q = points[k : k + chunk]
        out[k : k + chunk] = np.sqrt(
            ((q[:, None, :] - others[None, :, :]) ** 2).sum(axis=2).min(axis=1)
        )
    return out


def _critical_grid(truth: Any) -> np.ndarray:
    from undergrowth import CRITICAL_OBSTACLES

    return np.isin(truth.layers["obstacle"], [int(o) for o in CRITICAL_OBSTACLES])


def _dilate(mask: np.ndarray, cells: int) -> np.ndarray:
    """Square dilation by `cells` cells (Chebyshev distance)."""
    out = mask.copy()
    for _ in range(cells):
        grown = out.copy()
        grown[1:] |= out[:-1]
        grown[:-1] |= out[1:]
        grown[:, 1:] |= out[:, :-1]
        grown[:, :-1] |= out[:, 1:]
        out = grown
    return out


def snapshot_scores(
    critical_xy: np.ndarray,
    critical_type: np.ndarray,
    pose: np.ndarray,
    trail: np.ndarray,
    truth: Any,
    truth_cells: np.ndarray,
    near_truth: np.ndarray,
    scoring: TrailScoring = TrailScoring(),
) -> Counter:
    """Scores of one snapshot: ``critical_xy`` (K, 2) world centres of our critical fields and
    their ``critical_type`` (K,) Obstacle values; ``pose`` the 4x4 world_T_vehicle; ``trail``
    the (P, 2) polyline;
    ``truth_cells`` (T, 2) truth-critical cell centres within the recall corridor of the
    trail; ``near_truth`` the truth grid's critical cells dilated by the tolerance. Returns
    counts: "false", "false <TYPE>", "truth", "found"."""
    from undergrowth import Obstacle

    c: Counter = Counter()
    vx, vy = float(pose[0, 3]), float(pose[1, 3])
    xy = np.asarray(critical_xy, dtype=float).reshape(-1, 2)
    kinds = np.asarray(critical_type).reshape(-1)
    d = np.hypot(xy[:, 0] - vx, xy[:, 1] - vy)
    sel = (d >= scoring.reach[0]) & (d <= scoring.reach[1])
    if sel.any():
        q, k = xy[sel], kinds[sel]
        on = polyline_distance(trail, q[:, 0], q[:, 1]) <= scoring.corridor
        q, k = q[on], k[on]
        row, col = truth.index(q[:, 0], q[:, 1])
        inside = row >= 0
        true = np.zeros(len(q), bool)
        true[inside] = near_truth[row[inside], col[inside]]
        c["false"] += int((~true).sum())
        for v, n in zip(*np.unique(k[~true], return_counts=True), strict=True):
            c["false " + Obstacle(int(v)).name] += int(n)
    if len(truth_cells):
        heading = np.array([pose[0, 0], pose[1, 0]])
        rel = truth_cells - [vx, vy]
        dt = np.hypot(rel[:, 0], rel[:, 1])
        lo, hi = scoring.recall_reach
        ahead = (dt >= lo) & (dt <= hi) & (rel @ heading > 0)
        if ahead.any():
            c["truth"] += int(ahead.sum())
            if len(xy):
                found = _distance_to(truth_cells[ahead], xy) <= scoring.found_within
                c["found"] += int(found.sum())
    return c


def ground_scores(
    xy: np.ndarray,
    elevation: np.ndarray,
    pose: np.ndarray,
    trail: np.ndarray,
    truth: Any,
    scoring: TrailScoring = TrailScoring(),
) -> Counter:
    """Ground error of one snapshot: ``xy`` (K, 2) world centres of our known fields and their
    ``elevation`` (K,) [m]; ``truth`` needs the layers obstacle, ground_height and
    vegetation_height. Returns per band of ``GROUND_BANDS`` the counts "ground <band>",
    "high <band>", "low <band>" and "abs <band>" (the sum of |error| [m])."""
    from undergrowth import Obstacle

    c: Counter = Counter()
    pts = np.asarray(xy, dtype=float).reshape(-1, 2)
    z = np.asarray(elevation, dtype=float).reshape(-1)
    if len(pts) != len(z):
        raise ValueError(f"ground_scores: {len(pts)} fields but {len(z)} elevations")
    d = np.hypot(pts[:, 0] - pose[0, 3], pts[:, 1] - pose[1, 3])
    sel = (d >= scoring.reach[0]) & (d <= scoring.reach[1]) & np.isfinite(z)
    if not sel.any():
        return c
    pts, z = pts[sel], z[sel]
    on = polyline_distance(trail, pts[:, 0], pts[:, 1]) <= scoring.corridor
    pts, z = pts[on], z[on]
    row, col = truth.index(pts[:, 0], pts[:, 1])
    inside = row >= 0
    row, col, z = row[inside], col[inside], z[inside]
    kind = truth.layers["obstacle"][row, col]
    open_ground = np.isin(kind, [int(Obstacle.NONE), int(Obstacle.VEGETATION),
                                 int(Obstacle.HARMLESS_OVERHANG)])  # fmt: skip
    row, col, z = row[open_ground], col[open_ground], z[open_ground]
    err = z - truth.layers["ground_height"][row, col]
    veg = truth.layers["vegetation_height"][row, col]
    for name, lo, hi in GROUND_BANDS:
        m = (veg >= lo) & (veg < hi) & np.isfinite(err)
        if not m.any():
            continue
        e = err[m]
        c["ground " + name] += int(m.sum())
        c["high " + name] += int((e > scoring.ground_error).sum())
        c["low " + name] += int((e < -scoring.ground_error).sum())
        c["abs " + name] += float(np.abs(e).sum())
    return c


def ground_summary(counts: Counter) -> dict[str, dict[str, float]]:
    """Per band with fields: {"fields", "mean_abs_m", "high", "low"} from summed
    ``ground_scores`` counts (high and low as field-seconds)."""
    out = {}
    for name, _, _ in GROUND_BANDS:
        n = int(counts.get("ground " + name, 0))
        if n:
            out[name] = {
                "fields": n,
                "mean_abs_m": round(float(counts["abs " + name]) / n, 4),
                "high": int(counts.get("high " + name, 0)),
                "low": int(counts.get("low " + name, 0)),
            }
    return out


def trail_scores(
    world: Any,
    sensor: str = "ravon_lms291_pan",
    config: Config | None = None,
    scoring: TrailScoring = TrailScoring(),
) -> dict[str, Any]:
    """Drives the world's trail open loop and scores our map once per ``scoring.period``:
    {"snapshots", "false", "false_by_type", "truth", "found", "ground"} (see the module's
    doc; "ground" as ``ground_summary``)."""
    from undergrowth import sim
    from undergrowth.pipeline import Pipeline
    from undergrowth.simdrive import drive

    if world.path is None:
        raise ValueError(f"{world.name}: open-loop scores need a world with a trail")
    cfg = config if config is not None else world.config
    truth = world.truth_map(resolution=cfg.map.field_size)
    crit = _critical_grid(truth)
    near = _dilate(crit, int(np.ceil(scoring.tolerance / truth.resolution - 1e-9)))
    trail = np.asarray(world.path, dtype=float)
    rows, cols = np.nonzero(crit)
    x0, y0 = truth.origin
    cells = np.column_stack(
        [x0 + (cols + 0.5) * truth.resolution, y0 + (rows + 0.5) * truth.resolution]
    )
    if len(cells):
        cells = cells[polyline_distance(trail, cells[:, 0], cells[:, 1]) <= scoring.recall_corridor]
    pipe = Pipeline(cfg)
    every = max(1, int(round(scoring.period / sim.sensor(sensor).period)))
    total: Counter = Counter()
    snapshots = 0

    def on_frame(k: int, vehicle: np.ndarray, _out: Any) -> None:
        nonlocal snapshots
        if k % every:
            return
        layers = pipe.map.layers
        r, cc = np.nonzero(np.nan_to_num(layers["critical"]) == 1.0)
        ox, oy = pipe.map.origin
        res = pipe.map.resolution
        xy = np.column_stack([ox + (cc + 0.5) * res, oy + (r + 0.5) * res])
        kinds = np.nan_to_num(layers["obstacle"][r, cc]).astype(int)
        total.update(snapshot_scores(xy, kinds, vehicle, trail, truth, cells, near, scoring))
        gr, gc = np.nonzero(np.isfinite(layers["elevation"]))
        gxy = np.column_stack([ox + (gc + 0.5) * res, oy + (gr + 0.5) * res])
        total.update(ground_scores(gxy, layers["elevation"][gr, gc], vehicle, trail, truth,
                                   scoring))  # fmt: skip
        snapshots += 1

    drive(world, world.path, sensor=sensor, speed=scoring.speed, pipeline=pipe,
          on_frame=on_frame)  # fmt: skip
    return {
        "snapshots": snapshots,
        "false": int(total["false"]),
        "false_by_type": {
            k[6:]: int(v) for k, v in sorted(total.items()) if k.startswith("false ")
        },
        "truth": int(total["truth"]),
        "found": int(total["found"]),
        "ground": ground_summary(total),
    }

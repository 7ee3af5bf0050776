"""Open-loop drives through a simulated world: the robot follows waypoints at a set speed while
its sensor feeds the Pipeline, scan by scan (the panned LMS291 at 75 scans/s) or frame by frame
(spinning LiDARs at their rate). Closed-loop driving, with behaviours steering the robot, is
``undergrowth.control``; this module is the sensing half of it and the demo's data source.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from undergrowth.config import Config
from undergrowth.pipeline import FrameResult, Pipeline

__all__ = ["DriveLog", "along", "drive", "map_agreement", "sense"]


@dataclass
class DriveLog:
    """What a drive produced: the vehicle's poses and the pipeline's timings per frame."""

    poses: list[np.ndarray] = field(default_factory=list)  # world_T_vehicle per frame
    stamps: list[float] = field(default_factory=list)
    ms: list[float] = field(default_factory=list)  # pipeline ms per frame
    points: int = 0

    @property
    def path(self) -> np.ndarray:
        """(K, 2) world x, y [m] of the vehicle per frame."""
        return np.array([p[:2, 3] for p in self.poses]).reshape(-1, 2)


def along(waypoints: np.ndarray, distance: float) -> tuple[float, float, float]:
    """(x, y, yaw [deg]) at `distance` [m] along the polyline (clamped to its ends)."""
    w = np.asarray(waypoints, dtype=float).reshape(-1, 2)
    seg = np.diff(w, axis=0)
    lengths = np.linalg.norm(seg, axis=1)
    d = float(np.clip(distance, 0.0, lengths.sum()))
    last = len(lengths) - 1
    for k, ((x, y), (dx, dy), length) in enumerate(zip(w[:-1], seg, lengths, strict=True)):
        if d <= length or k == last:  # not `length == lengths[-1]`: equal segments exist
            f = d / length if length > 0 else 0.0
            return x + f * dx, y + f * dy, float(np.degrees(np.arctan2(dy, dx)))
        d -= length
    return float(w[-1, 0]), float(w[-1, 1]), 0.0


def sense(world: Any, s: Any, pipe: Pipeline, vehicle: np.ndarray, t: float):
    """One scan of sensor model s at the vehicle pose (world_T_vehicle) at time t, through
    the pipeline: (scan, FrameResult). A panned line scanner's scan is one column."""
    mount = world.sensor_pose(vehicle)
    scan = world.scan(s, mount, t)
    column = np.zeros(len(scan.points), np.int32) if s.panned else scan.column
    out = pipe.process(scan.points, vehicle, column=column,
                       sensor_pose=np.linalg.inv(vehicle) @ mount, stamp=t)  # fmt: skip
    return scan, out


def drive(
    world: Any,
    waypoints: Any,
    sensor: str = "ravon_lms291_pan",
    speed: float = 1.0,
    config: Config | None = None,
    pipeline: Pipeline | None = None,
    on_frame: Callable[[int, np.ndarray, FrameResult], None] | None = None,
) -> tuple[Pipeline, DriveLog]:
    """Drives the waypoints at `speed` [m/s], sensing at the sensor's own rate."""
    from undergrowth import sim

    s = sim.sensor(sensor)
    cfg = config if config is not None else world.config
    pipe = pipeline if pipeline is not None else Pipeline(cfg)
    w = np.asarray(waypoints, dtype=float).reshape(-1, 2)
    length = float(np.sum(np.linalg.norm(np.diff(w, axis=0), axis=1)))
    period = s.period  # [s] between vertical scans (LMS) or frames
    log = DriveLog()
    for k in range(int(length / (speed * period)) + 1):
        t = k * period
        x, y, yaw = along(w, speed * t)
        vehicle = world.vehicle_pose(x, y, yaw)
        _, out = sense(world, s, pipe, vehicle, t)
        log.poses.append(vehicle)
        log.stamps.append(t)
        log.ms.append(out.timing["total"])
        log.points += len(out)
        if on_frame is not None:
            on_frame(k, vehicle, out)
    return pipe, log


def map_agreement(pipe: Pipeline, truth: Any, centre: np.ndarray, radius: float) -> dict:
    """Our map against the simulator's truth map, over the cells within `radius` [m] of
    `centre` that our map knows: recall of critical truth cells (ours critical within one
    field of them), and the share of truly free or vegetated cells we call critical."""
    from undergrowth import CRITICAL_OBSTACLES

    ours = pipe.map.layers
    known = ours["known"] == 1.0
    critical = np.nan_to_num(ours["critical"]) == 1.0
    rows, cols = np.nonzero(known)
    x0, y0 = pipe.map.origin
    res = pipe.map.resolution
    xs, ys = x0 + (cols + 0.5) * res, y0 + (rows + 0.5) * res
    near = np.hypot(xs - centre[0], ys - centre[1]) <= radius
    rows, cols, xs, ys = rows[near], cols[near], xs[near], ys[near]
    t_obst = truth.layers["obstacle"]
    ti = np.clip(((ys - truth.origin[1]) / truth.resolution).astype(int), 0, t_obst.shape[0] - 1)
    tj = np.clip(((xs - truth.origin[0]) / truth.resolution).astype(int), 0, t_obst.shape[1] - 1)
    t_cls = t_obst[ti, tj].astype(int)
    t_crit = np.isin(t_cls, [int(o) for o in CRITICAL_OBSTACLES])
    # one field of tolerance: truth and map cells are not aligned
    dilated = critical.copy()
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            dilated |= np.roll(np.roll(critical, dr, axis=0), dc, axis=1)
    hit = dilated[rows, cols]
    benign = ~t_crit & np.isin(t_cls, [0, 1, 5])
    return {
        "cells": int(len(rows)),
        "critical_cells": int(t_crit.sum()),
        "critical_recall": float(hit[t_crit].mean()) if t_crit.any() else float("nan"),
        "false_critical": float(critical[rows, cols][benign].mean()) if benign.any() else 0.0,
    }

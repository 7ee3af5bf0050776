"""RAVON's spring-mounted front bumper in the simulator (paper Sec. III).

The bumper is a plate across the vehicle's width, from just above the ground up to
``vehicle.bumper_top``, resting ``travel`` [m] ahead of the footprint's front edge
(``vehicle.front_x``). Pushed against something, it is deflected back towards the footprint:

- against a rigid object (rock, trunk, log, box, branch: the world's solid primitives) by as
  much as the object reaches into the plate's travel, up to the full travel: the footprint
  itself never touches it while the robot stops within the travel;
- against flexible vegetation (bushes, canopies, grass) only a little (``FLEX_DEFLECTION``):
  the stems give way.

A deflection of ``threshold`` or more reports a rigid contact. The query uses the world's
objects and grass directly, so it knows materials the laser may have missed (a rock hidden in
grass).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["FLEX_DEFLECTION", "RIGID_KINDS", "Bumper", "BumperReading"]

#: Primitive kinds the bumper cannot push aside.
RIGID_KINDS = frozenset({"rock", "trunk", "log", "box", "branch"})
#: Primitive kinds that bend: the bumper is deflected only a little.
FLEXIBLE_KINDS = frozenset({"bush", "canopy"})
#: [m] deflection against vegetation (grass: the first value; bushes: the second).
FLEX_DEFLECTION = (0.01, 0.02)


@dataclass(frozen=True)
class BumperReading:
    """deflection [m] of the plate (0: free); rigid: deflection >= threshold; point: world
    (x, y) [m] of the contact (NaN if none); kind: what was touched ("" if nothing);
    flexible: the plate is in vegetation."""

    deflection: float = 0.0
    rigid: bool = False
    point: tuple[float, float] = (math.nan, math.nan)
    kind: str = ""
    flexible: bool = False


class Bumper:
    """Contact queries of the bumper of ``world.config.vehicle`` against ``world``."""

    def __init__(self, world, travel: float = 0.10, threshold: float = 0.04, samples: int = 8):
        v = world.config.vehicle
        if not 0.0 < threshold <= travel:
            raise ValueError(f"bumper: need 0 < threshold <= travel, got {threshold}, {travel}")
        self.world, self.travel, self.threshold = world, float(travel), float(threshold)
        self.rest_x = float(v.front_x + travel)
        ys = np.linspace(-0.5 * v.width, 0.5 * v.width, samples)
        xs = v.front_x + np.linspace(0.0, travel, 6)
        zs = np.linspace(0.08, v.bumper_top, 4)
        gx, gy, gz = np.meshgrid(xs, ys, zs, indexing="ij")
        self._local = np.column_stack([gx.ravel(), gy.ravel(), gz.ravel(), np.ones(gx.size)])
        objs = [o for o in world.objects if o.kind in RIGID_KINDS | FLEXIBLE_KINDS]
        self._objects = objs
        # a bounding circle per object in the ground plane, for the quick test
        self._centre = np.array([_centre_xy(o) for o in objs]).reshape(-1, 2)
        self._reach = np.array([_reach_xy(o) for o in objs])

    def query(self, pose: np.ndarray) -> BumperReading:
        """The bumper's state with the vehicle at world_T_vehicle `pose` (4x4)."""
        pts = self._local @ np.asarray(pose, dtype=float).T  # (N, 4) world
        ground = self.world.height(pts[:, 0], pts[:, 1])
        xy = pose[:2, 3] + pose[:2, 0] * self.rest_x
        near = np.hypot(*(self._centre - xy).T) < self._reach + 1.2
        inside_rigid = np.zeros(len(pts), dtype=bool)
        kind = ""
        flex = 0.0
        for k in np.nonzero(near)[0]:
            o = self._objects[k]
            inside = _inside(o, pts[:, :3])
            if not inside.any():
                continue
            if o.kind in RIGID_KINDS:
                if not inside_rigid.any() or o.kind != "branch":
                    kind = o.kind
                inside_rigid |= inside
            else:
                flex = max(flex, FLEX_DEFLECTION[1])
        if flex == 0.0 and _in_grass(self.world.rasters, pts, ground):
            flex = FLEX_DEFLECTION[0]
        if not inside_rigid.any():
            kind = "vegetation" if flex > 0.0 else ""
            return BumperReading(deflection=flex, flexible=flex > 0.0, kind=kind)
        lx = self._local[inside_rigid, 0]
        deflection = float(np.clip(self.rest_x - lx.min(), 0.0, self.travel))
        hit = pts[inside_rigid][lx <= lx.min() + 1e-9]
        return BumperReading(
            deflection=max(deflection, flex),
            rigid=deflection >= self.threshold,
            point=(float(hit[:, 0].mean()), float(hit[:, 1].mean())),
            kind=kind,
            flexible=flex > 0.0,
        )


def _centre_xy(o) -> tuple[float, float]:
    if o.shape == "cylinder":
        return 0.5 * (o.a[0] + o.b[0]), 0.5 * (o.a[1] + o.b[1])
    return o.a[0], o.a[1]


def _reach_xy(o) -> float:
    if o.shape == "cylinder":
        return 0.5 * math.hypot(o.b[0] - o.a[0], o.b[1] - o.a[1]) + o.radius
    return math.hypot(o.b[0], o.b[1])


def _inside(o, p: np.ndarray) -> np.ndarray:
    """Which world points p (N, 3) lie inside the primitive."""
    if o.shape == "cylinder":
        a, b = np.asarray(o.a), np.asarray(o.b)
        ab = b - a
        t = np.clip((p - a) @ ab / max(float(ab @ ab), 1e-12), 0.0, 1.0)
        return np.linalg.norm(p - (a + t[:, None] * ab), axis=1) < o.radius
    c, s = math.cos(o.yaw), math.sin(o.yaw)
    d = p - np.asarray(o.a)
    local = np.column_stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1], d[:, 2]])
    half = np.maximum(np.asarray(o.b, dtype=float), 1e-9)
    if o.shape == "ellipsoid":
        return np.sum((local / half) ** 2, axis=1) < 1.0
    if o.shape == "box":
        return np.all(np.abs(local) < half, axis=1)
    return np.zeros(len(p), dtype=bool)


def _in_grass(r, pts: np.ndarray, ground: np.ndarray) -> bool:
    """True if a plate point lies inside the grass layer of the terrain rasters."""
    ny, nx = r.veg_height.shape
    i = np.floor((pts[:, 0] - r.x0) / r.resolution).astype(int)
    j = np.floor((pts[:, 1] - r.y0) / r.resolution).astype(int)
    ok = (i >= 0) & (i < nx) & (j >= 0) & (j < ny) & np.isfinite(ground)
    if not ok.any():
        return False
    h = r.veg_height[j[ok], i[ok]]
    return bool(np.any(pts[ok, 2] - ground[ok] < h))

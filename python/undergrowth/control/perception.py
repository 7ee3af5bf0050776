"""What feeds the behaviours' virtual sensors in a closed-loop drive: our Pipeline, or one of
two baselines driven by the very same behaviours (for ``undergrowth sim-eval``).

    ours         ug.Pipeline: scan analysis, vegetation discrimination, short-term memory and
                 its sector maps (C++)
    naive        a height-threshold occupancy grid (0.2 m cells): a cell whose returns rise
                 more than 0.3 m above its lowest return, below the robot's top, is an
                 obstacle, critical; tall grass is a wall
    ground_only  our load-bearing surface and map, without vegetation discrimination: every
                 field holding anything above the ground (but harmless overhangs) is a
                 critical obstacle of rating 1
    truth        the simulator's truth map within 12 m, seen through walls: no sensor, no
                 perception error; the upper bound of what the behaviours can do on a course

The baselines' sector maps are filled here, in numpy, over the same regions and with the same
rules as the C++ virtual sensors (``cpp/undergrowth/sensors/sector_map.cpp``).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import Any

import numpy as np

from undergrowth import CRITICAL_OBSTACLES, Obstacle
from undergrowth.control.behaviours import to_vehicle_frame
from undergrowth.pipeline import Pipeline, SectorMap

__all__ = [
    "SYSTEMS",
    "GroundOnlyPerception",
    "NaivePerception",
    "TruthPerception",
    "OursPerception",
    "fill_sectors",
    "make_perception",
]

SYSTEMS = ("ours", "naive", "ground_only", "truth")
_CRITICAL_TYPE = int(Obstacle.INSURMOUNTABLE)  # the baselines' obstacles and bumper marks
_CRITICAL_TYPES = tuple(sorted(int(o) for o in CRITICAL_OBSTACLES))  # as Obstacle codes
_TESTED_TYPES = (int(Obstacle.VEGETATION), int(Obstacle.TACTILE))  # driven through or tested


class OursPerception:
    """Our Pipeline; ``sensors`` are its sector maps."""

    name = "ours"

    def __init__(self, config: Any) -> None:
        self.pipe = Pipeline(config)

    def update(self, scan: Any, vehicle: np.ndarray, mount: np.ndarray, column: Any, t: float):
        self.pipe.process(scan.points, vehicle, column=column,
                          sensor_pose=np.linalg.inv(vehicle) @ mount, stamp=t)  # fmt: skip

    @property
    def sensors(self) -> dict[str, SectorMap]:
        return self.pipe.sensors

    def mark_critical(self, x: float, y: float, radius: float, t: float) -> None:
        self.pipe.mark_critical(x, y, radius, t)

    def route_cells(self) -> tuple[np.ndarray, np.ndarray]:
        """World (x, y) [m] of the map's critical fields and of the fields to test with the
        bumper (rating >= 0.5, not critical), for the route planner."""
        layers = self.pipe.map.layers
        critical = layers["critical"] > 0.5
        tactile = (np.nan_to_num(layers["rating"], nan=0.0) >= 0.5) & ~critical
        return _field_centres(self.pipe, critical), _field_centres(self.pipe, tactile)

    def slow_cells(self) -> np.ndarray:
        """World (x, y) [m] of the map's fields holding an obstacle rated below 0.5 (what the
        robot drives through at slow_speed: vegetation), for the route planner."""
        layers = self.pipe.map.layers
        rating = np.nan_to_num(layers["rating"], nan=1.0)
        held = np.isin(layers["obstacle"], _TESTED_TYPES)
        slow = (layers["critical"] < 0.5) & held & (rating < 0.5)
        return _field_centres(self.pipe, slow)


def _field_centres(pipe: Pipeline, mask: np.ndarray) -> np.ndarray:
    rows, cols = np.nonzero(mask)
    x0, y0 = pipe.map.origin
    r = pipe.map.resolution
    return np.column_stack([x0 + (cols + 0.5) * r, y0 + (rows + 0.5) * r])


def fill_sectors(
    regions: list, xy: np.ndarray, types: np.ndarray, ratings: np.ndarray, pose: np.ndarray,
    vehicle: Any,
) -> dict[str, SectorMap]:  # fmt: skip
    """Sector maps (all, critical) per region from obstacle cells: world centres xy (K, 2),
    Obstacle types (K,), ratings (K,); pose: 4x4 world_T_vehicle (heading and position)."""
    yaw = math.atan2(pose[1, 0], pose[0, 0])
    local = to_vehicle_frame(xy, float(pose[0, 3]), float(pose[1, 3]), yaw)
    vx, vy = local[:, 0], local[:, 1]
    rear, hw = vehicle.front_x - vehicle.length, 0.5 * vehicle.width
    fdx = np.maximum(np.maximum(rear - vx, 0.0), vx - vehicle.front_x)
    fdy = np.maximum(np.maximum(-hw - vy, 0.0), vy - hw)
    dist = np.hypot(fdx, fdy)
    critical = np.isin(types, _CRITICAL_TYPES)
    out = {}
    for r in regions:
        k, n, extra = _sectors_of(r, vx, vy)
        for crit in (False, True):
            sel = (k >= 0) & (critical if crit else True)
            m = _sector_map(r, crit, n, extra, k[sel], dist[sel], ratings[sel], types[sel])
            out[m.name] = m
    return out


def _sectors_of(r, vx: np.ndarray, vy: np.ndarray):
    if r.kind == "cartesian":
        i = np.floor((vx - r.x0) / (r.x1 - r.x0) * r.nx).astype(int)
        j = np.floor((vy - r.y0) / (r.y1 - r.y0) * r.ny).astype(int)
        inside = (vx >= r.x0) & (vx < r.x1) & (vy >= r.y0) & (vy < r.y1)
        k = np.where(inside, np.minimum(i, r.nx - 1) * r.ny + np.minimum(j, r.ny - 1), -1)
        ii, jj = np.meshgrid(np.arange(r.nx), np.arange(r.ny), indexing="ij")
        centers = np.column_stack([r.x0 + (ii.ravel() + 0.5) * (r.x1 - r.x0) / r.nx,
                                   r.y0 + (jj.ravel() + 0.5) * (r.y1 - r.y0) / r.ny])  # fmt: skip
        return k, r.nx * r.ny, centers
    n = max(1, int(round(r.fov / r.sector_width)))
    dx, dy = vx - r.origin_x, vy - r.origin_y
    b = (np.arctan2(dy, dx) - r.heading + np.pi) % (2 * np.pi) - np.pi + 0.5 * r.fov
    ok = (dx * dx + dy * dy <= r.range**2) & (b >= 0.0) & (b < r.fov)
    k = np.where(ok, np.minimum(n - 1, np.floor(b / r.sector_width).astype(int)), -1)
    angles = r.heading - 0.5 * r.fov + (np.arange(n) + 0.5) * r.sector_width
    return k, n, angles


def _sector_map(r, critical, n, extra, k, dist, rating, types) -> SectorMap:
    distance = np.full(n, np.inf, dtype=np.float32)
    rate = np.zeros(n, dtype=np.float32)
    kind = np.zeros(n, dtype=np.uint8)
    count = np.bincount(k, minlength=n).astype(np.int32)
    if len(k):
        order = np.lexsort((-rating, dist, k))
        first = order[np.unique(k[order], return_index=True)[1]]
        distance[k[first]] = dist[first]
        rate[k[first]] = rating[first]
        kind[k[first]] = types[first]
    polar = r.kind == "polar"
    return SectorMap(
        name=r.name + ("/critical" if critical else ""), kind=r.kind, critical=critical,
        distance=distance, rating=rate, type=kind, count=count,
        angles=extra.astype(np.float32) if polar else None,
        centers=None if polar else extra.astype(np.float32),
    )  # fmt: skip


class _Baseline(ABC):
    """Refreshes its sector maps every `every` cycles around the last pose."""

    every = 5
    window = 12.0  # [m] cells farther than this from the vehicle are not read

    def __init__(self, config: Any) -> None:
        self.config = config
        self.regions = Pipeline(config).regions
        self._sensors: dict[str, SectorMap] = {}
        self._cycle = 0
        self._pose = np.eye(4)
        self._marks: list[tuple[float, float, float]] = []

    @abstractmethod
    def _obstacles(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """World (x, y), type and rating of the obstacle cells the baseline sees."""

    def _refresh(self) -> None:
        xy, types, ratings = self._obstacles()
        for mx, my, mr in self._marks:
            g = np.mgrid[-mr : mr + 1e-9 : 0.2, -mr : mr + 1e-9 : 0.2].reshape(2, -1).T
            g = g[np.hypot(g[:, 0], g[:, 1]) <= mr] + (mx, my)
            xy = np.concatenate([xy, g])
            types = np.concatenate([types, np.full(len(g), _CRITICAL_TYPE, np.uint8)])
            ratings = np.concatenate([ratings, np.ones(len(g), np.float32)])
        self._sensors = fill_sectors(
            self.regions, xy, types, ratings, self._pose, self.config.vehicle
        )

    def route_cells(self) -> tuple[np.ndarray, np.ndarray]:
        """World (x, y) [m] of the critical cells the baseline sees (marks included) and of
        the cells it would test with the bumper, for the route planner."""
        xy, types, ratings = self._obstacles()
        critical = np.isin(types, _CRITICAL_TYPES)
        marks = np.array([(mx, my) for mx, my, _ in self._marks]).reshape(-1, 2)
        return np.concatenate([xy[critical], marks]), xy[(ratings >= 0.5) & ~critical]

    def slow_cells(self) -> np.ndarray:
        """World (x, y) [m] of the cells holding an obstacle rated below 0.5 (vegetation)."""
        xy, types, ratings = self._obstacles()
        return xy[(ratings < 0.5) & ~np.isin(types, _CRITICAL_TYPES)]

    def after_update(self, vehicle: np.ndarray) -> None:
        self._pose = vehicle
        if self._cycle % self.every == 0:
            self._refresh()
        self._cycle += 1

    @property
    def sensors(self) -> dict[str, SectorMap]:
        return self._sensors

    def mark_critical(self, x: float, y: float, radius: float, t: float) -> None:
        self._marks.append((x, y, radius))
        self._refresh()


class NaivePerception(_Baseline):
    """Height-threshold occupancy over the world: per 0.2 m cell the lowest return and the
    highest return below the robot's top over it; rising more than `step` [m]: critical."""

    name = "naive"

    def __init__(self, config: Any, extent: tuple[float, float, float, float], step: float = 0.3):
        super().__init__(config)
        self.res, self.step = 0.2, float(step)
        self.x0, self.y0 = extent[0], extent[2]
        nx = int(math.ceil((extent[1] - extent[0]) / self.res))
        ny = int(math.ceil((extent[3] - extent[2]) / self.res))
        self.zmin = np.full((ny, nx), np.inf)
        self.zmax = np.full((ny, nx), -np.inf)
        self.top = config.vehicle.height

    def update(self, scan: Any, vehicle: np.ndarray, mount: np.ndarray, column: Any, t: float):
        p = scan.points @ mount[:3, :3].T + mount[:3, 3]
        p = p[np.isfinite(p).all(axis=1)]
        i = np.floor((p[:, 0] - self.x0) / self.res).astype(int)
        j = np.floor((p[:, 1] - self.y0) / self.res).astype(int)
        ny, nx = self.zmin.shape
        ok = (i >= 0) & (i < nx) & (j >= 0) & (j < ny)
        i, j, z = i[ok], j[ok], p[ok, 2]
        np.minimum.at(self.zmin, (j, i), z)
        low = z - self.zmin[j, i] < self.top
        np.maximum.at(self.zmax, (j[low], i[low]), z[low])
        self.after_update(vehicle)

    def _obstacles(self):
        ny, nx = self.zmin.shape
        cx, cy = self._pose[0, 3], self._pose[1, 3]
        w = int(self.window / self.res)
        ci, cj = int((cx - self.x0) / self.res), int((cy - self.y0) / self.res)
        i0, i1, j0, j1 = max(ci - w, 0), min(ci + w, nx), max(cj - w, 0), min(cj + w, ny)
        occ = (self.zmax[j0:j1, i0:i1] - self.zmin[j0:j1, i0:i1]) > self.step
        jj, ii = np.nonzero(occ)
        xy = np.column_stack(
            [self.x0 + (ii + i0 + 0.5) * self.res, self.y0 + (jj + j0 + 0.5) * self.res]
        )
        return xy, np.full(len(xy), _CRITICAL_TYPE, np.uint8), np.ones(len(xy), np.float32)


class GroundOnlyPerception(_Baseline):
    """Our pipeline's ground and map, every obstacle field critical with rating 1."""

    name = "ground_only"

    def __init__(self, config: Any) -> None:
        super().__init__(config)
        self.pipe = Pipeline(config)

    def update(self, scan: Any, vehicle: np.ndarray, mount: np.ndarray, column: Any, t: float):
        self.pipe.process(scan.points, vehicle, column=column,
                          sensor_pose=np.linalg.inv(vehicle) @ mount, stamp=t)  # fmt: skip
        self.after_update(vehicle)

    def _obstacles(self):
        obstacle = self.pipe.map.layers["obstacle"]
        solid = np.nan_to_num(obstacle, nan=0.0).astype(np.uint8)
        xy = _field_centres(self.pipe, (solid != 0) & (solid != 5))
        return xy, np.full(len(xy), _CRITICAL_TYPE, np.uint8), np.ones(len(xy), np.float32)


class TruthPerception(_Baseline):
    """The world's truth map, every obstacle type at its nominal rating: vegetation 0.25,
    tactile 0.75, the critical types 1. Knows what no sensor sees (behind a trunk, under
    grass), so a course it fails is a failure of the behaviours or of the course. At the
    collision referee's 0.1 m (``loop._Collisions``): a 0.2 m truth map samples its cells
    more coarsely and misses branch tips that dip below robot height for a few cm, which the
    referee then counts as a collision."""

    name = "truth"
    RATING = {1: 0.25, 2: 0.75, 3: 1.0, 4: 1.0, 6: 1.0, 7: 1.0}

    def __init__(self, config: Any, world: Any) -> None:
        super().__init__(config)
        res = 0.1
        truth = world.truth_map(resolution=res)
        obstacle = truth.layers["obstacle"]
        rows, cols = np.nonzero(np.isin(obstacle, list(self.RATING)))
        x0, y0 = truth.origin
        self.xy = np.column_stack([x0 + (cols + 0.5) * res, y0 + (rows + 0.5) * res])
        self.types = obstacle[rows, cols].astype(np.uint8)
        self.ratings = np.array([self.RATING[int(o)] for o in self.types], np.float32)

    def update(self, scan: Any, vehicle: np.ndarray, mount: np.ndarray, column: Any, t: float):
        self.after_update(vehicle)

    def _obstacles(self):
        near = np.hypot(*(self.xy - self._pose[:2, 3]).T) <= self.window
        return self.xy[near], self.types[near], self.ratings[near]


def make_perception(system: str, config: Any, world: Any):
    """The perception of a system name (see ``SYSTEMS``)."""
    if system == "ours":
        return OursPerception(config)
    if system == "naive":
        return NaivePerception(config, world.extent)
    if system == "ground_only":
        return GroundOnlyPerception(config)
    if system == "truth":
        return TruthPerception(config, world)
    raise ValueError(f"unknown system '{system}'; choose from {', '.join(SYSTEMS)}")

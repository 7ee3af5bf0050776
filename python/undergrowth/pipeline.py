"""``ug.Pipeline``: scan analysis, short-term memory and virtual sensors in one call per frame
(paper Fig. 1)."""

from __future__ import annotations

import threading
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from undergrowth import _core
from undergrowth._checks import as_columns, as_points, as_pose
from undergrowth.config import Config
from undergrowth.memory import GridMap
from undergrowth.scan import ScanResult

__all__ = ["FrameResult", "Pipeline", "SectorMap", "SectorRegion"]


@dataclass
class FrameResult(ScanResult):
    """The scan analysis of one frame (ScanResult) plus ``timing``: ms per stage."""

    timing: dict[str, float] = field(default_factory=dict)
    local_slope: np.ndarray | None = None
    local_roughness: np.ndarray | None = None


@dataclass
class SectorMap:
    """One virtual sensor (paper Sec. VII): per sector the shortest distance [m] from the
    vehicle's footprint to an obstacle (inf if none), its rating and Obstacle type, and the
    number of obstacle fields. Polar maps have ``angles`` (sector bearings [rad], vehicle
    frame), Cartesian maps ``centers`` ((S, 2) cell centres [m], vehicle frame)."""

    name: str
    kind: str
    critical: bool
    distance: np.ndarray
    rating: np.ndarray
    type: np.ndarray
    count: np.ndarray
    angles: np.ndarray | None = None
    centers: np.ndarray | None = None

    def nearest(self) -> tuple[float, int]:
        """(distance, sector) of the nearest obstacle over all sectors."""
        k = int(np.argmin(self.distance))
        return float(self.distance[k]), k


@dataclass
class SectorRegion:
    """A region of the vehicle frame for a virtual sensor. Polar: sectors of ``sector_width``
    over ``fov`` [rad] around ``heading`` [rad], seen from (origin_x, origin_y) out to ``range``
    [m]. Cartesian: the box [x0, x1) x [y0, y1) [m] in nx (along x) by ny (along y) cells."""

    name: str
    kind: str = "polar"
    origin_x: float = 0.0
    origin_y: float = 0.0
    heading: float = 0.0
    fov: float = float(np.pi)
    sector_width: float = float(np.radians(10.0))
    range: float = 10.0
    x0: float = 0.0
    x1: float = 1.0
    y0: float = 0.0
    y1: float = 1.0
    nx: int = 1
    ny: int = 1


def _sector(d: dict[str, Any]) -> SectorMap:
    polar = d["kind"] == "polar"
    return SectorMap(
        name=d["name"],
        kind=d["kind"],
        critical=bool(d["critical"]),
        distance=d["distance"],
        rating=d["rating"],
        type=d["type"],
        count=d["count"],
        angles=d["angle"] if polar else None,
        centers=None if polar else d["centres"],
    )


class Pipeline:
    """Processes frames: sensor-frame points + the vehicle pose in; per-point verdicts, the
    grid map (``map``) and the virtual sensors (``sensors``) out.

        pipe = ug.Pipeline(cfg)
        out = pipe.process(points, pose)          # points (N, 3) sensor frame; pose 4x4
        pipe.map.layers["rating"]                 # world-aligned, NaN where unknown
        pipe.sensors["front/critical"].distance   # nearest critical obstacle per sector
    """

    def __init__(self, config: Config | None = None) -> None:
        self.config = (config if config is not None else Config()).copy()
        self._core = _core.CorePipeline(self.config.to_core())
        # process() releases the GIL: calls from several threads, and map reads during a
        # frame, take turns on this lock (for parallel work, one Pipeline per thread)
        self._lock = threading.RLock()
        self.map = GridMap(_core_map=self._core.map, _lock=self._lock)
        self._frames = 0

    def process(
        self,
        points: Any,
        pose: Any,
        column: Any = None,
        sensor_pose: Any = None,
        stamp: float | None = None,
    ) -> FrameResult:
        """One frame.

        points: (N, 3) in the sensor frame. pose: 4x4 world_T_vehicle. column: (N,) column id
        per point (organised clouds; a single vertical scan: all zeros), None bins by azimuth.
        sensor_pose: 4x4 vehicle_T_sensor (default: the mount in the configuration). stamp [s]:
        default the number of frames processed so far times 0.1. A non-finite or non-rigid pose
        raises ValueError.
        """
        pts = as_points(points)
        vehicle_pose = as_pose(pose, "pose")
        mount = None if sensor_pose is None else as_pose(sensor_pose, "sensor_pose")
        cols = None if column is None else as_columns(column, pts.shape[0])
        t = 0.1 * self._frames if stamp is None else float(stamp)
        if not np.isfinite(t):
            raise ValueError(f"stamp: must be finite, got {stamp}")
        with self._lock:
            d = self._core.process(pts, vehicle_pose, cols, mount, t)
            self._frames += 1
        res = ScanResult._from_core(d)
        return FrameResult(
            **{f: getattr(res, f) for f in res.__dataclass_fields__},
            timing=dict(d["timing"]),
            local_slope=d["local_slope"],
            local_roughness=d["local_roughness"],
        )

    @property
    def sensors(self) -> dict[str, SectorMap]:
        """name -> SectorMap; name + "/critical" over critical obstacles only."""
        with self._lock:
            maps = self._core.sensors()
        return {d["name"]: _sector(d) for d in maps}

    @property
    def regions(self) -> list[SectorRegion]:
        return [SectorRegion(**d) for d in self._core.regions()]

    def set_regions(self, regions: list[SectorRegion]) -> None:
        """Replaces the virtual sensors (names must be unique)."""
        with self._lock:
            self._core.set_regions([dict(r.__dict__) for r in regions])

    def mark_critical(self, x: float, y: float, radius: float, stamp: float = 0.0) -> int:
        """Marks a hidden critical obstacle at world (x, y) [m] in the map (see
        ``GridMap.mark_critical``) and refreshes the virtual sensors at the last pose, so the
        behaviours see it before the next frame. Returns the number of fields marked."""
        marked = self.map.mark_critical(x, y, radius, stamp)
        self._core.set_regions(self._core.regions())
        return marked

    def world_points(self) -> np.ndarray:
        """(N, 3) float32 world coordinates of the last frame's points."""
        with self._lock:
            return self._core.world_points()

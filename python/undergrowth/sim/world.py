"""A simulated world: terrain, objects and materials, ready to scan (``World.scan``) and to
give its truth (``World.truth_map``).

Build one with :func:`undergrowth.sim.load_scenario`. Frames: world z up. Scans come back in
the sensor frame (x forward, z up); for the panned ``ravon_lms291_pan`` that is the pan unit's
fixed frame, with the pan of each vertical scan already applied (``Scan.pan`` holds it).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from undergrowth import _sim
from undergrowth._checks import as_pose
from undergrowth.sim.objects import SHAPES, Placed
from undergrowth.sim.poses import mount_pose, pose_from_rpy
from undergrowth.sim.results import Scan, TruthMap
from undergrowth.sim.sensor_models import Sensor
from undergrowth.sim.sensor_models import sensor as get_sensor
from undergrowth.sim.terrain import Rasters

__all__ = ["World"]


@dataclass
class World:
    """Terrain and objects of a scenario, ready to be scanned. See ``load_scenario``."""

    name: str
    description: str
    seed: int
    spec: Any = field(repr=False)  # the validated scenario (undergrowth.sim.schema.Scenario)
    materials: tuple[str, ...]
    reflectivity: np.ndarray = field(repr=False)  # per material id
    rasters: Rasters = field(repr=False)
    objects: list[Placed] = field(repr=False)
    config: Any = field(repr=False)  # ug.Config: vehicle size and sensor mount
    start: np.ndarray = field(repr=False)  # (4, 4) world_T_vehicle at the start, on the ground
    goal: np.ndarray | None = field(repr=False)  # (2,) world x, y [m]
    path: np.ndarray | None = field(repr=False)  # (K, 2) the trail's polyline [m]
    return_probability: np.ndarray = field(repr=False, default=None)  # type: ignore[assignment]
    _core: Any = field(repr=False, default=None)

    def __post_init__(self) -> None:
        r, objs = self.rasters, self.objects

        def column(f, dtype):
            return np.ascontiguousarray([f(o) for o in objs], dtype=dtype)

        self._core = _sim.World(
            x0=r.x0,
            y0=r.y0,
            resolution=r.resolution,
            height=r.height,
            truth=r.truth,
            veg_height=r.veg_height,
            veg_density=r.veg_density,
            veg_material=r.veg_material,
            shape=column(lambda o: SHAPES[o.shape], np.uint8),
            a=column(lambda o: o.a, np.float64).reshape(-1, 3),
            b=column(lambda o: o.b, np.float64).reshape(-1, 3),
            radius=column(lambda o: o.radius, np.float64),
            yaw=column(lambda o: o.yaw, np.float64),
            material=column(lambda o: o.material, np.uint8),
            density=column(lambda o: o.density, np.float32),
            truth_low=column(lambda o: o.truth_low, np.uint8),
            truth_high=column(lambda o: o.truth_high, np.uint8),
            split=column(lambda o: o.split, np.float32),
            return_probability=np.ascontiguousarray(self.return_probability, dtype=np.float32),
            ground_material=self.materials.index(self.spec.terrain.material),
        )

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """xmin, xmax, ymin, ymax [m] of the terrain."""
        return tuple(self.spec.extent)  # type: ignore[return-value]

    def height(self, x, y) -> np.ndarray:
        """Ground height [m] at world (x, y) (under any grass); NaN outside the terrain."""
        x, y = np.broadcast_arrays(np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64))
        z = self._core.height(np.ascontiguousarray(x.ravel()), np.ascontiguousarray(y.ravel()))
        return z.reshape(x.shape)

    def vehicle_pose(self, x: float, y: float, yaw_deg: float = 0.0) -> np.ndarray:
        """world_T_vehicle of the robot standing at (x, y) [m], heading yaw_deg: origin on the
        ground between the front wheels, roll and pitch from the ground under the wheels."""
        v = self.config.vehicle
        base, track = v.length - v.wheel_diameter, 0.8 * v.width
        yaw = np.radians(yaw_deg)
        fwd, left = np.array([np.cos(yaw), np.sin(yaw)]), np.array([-np.sin(yaw), np.cos(yaw)])
        o = np.array([x, y], dtype=float)
        wheels = np.array(
            [
                o + 0.5 * track * left,
                o - 0.5 * track * left,
                o - base * fwd + 0.5 * track * left,
                o - base * fwd - 0.5 * track * left,
            ]
        )
        z = self.height(wheels[:, 0], wheels[:, 1])
        if np.any(np.isnan(z)):
            raise ValueError(f"vehicle at ({x:.2f}, {y:.2f}): its wheels leave the terrain")
        pitch = -np.arctan2(0.5 * (z[0] + z[1] - z[2] - z[3]), base)
        roll = np.arctan2(0.5 * (z[0] + z[2] - z[1] - z[3]), track)
        return pose_from_rpy(x, y, 0.5 * (z[0] + z[1]), roll, pitch, yaw)

    def sensor_pose(self, vehicle_pose: Any = None) -> np.ndarray:
        """world_T_sensor of the configured mount (``config.mount``) on a vehicle pose
        (default: the start)."""
        v = self.start if vehicle_pose is None else as_pose(vehicle_pose, "vehicle_pose")
        return v @ mount_pose(self.config)

    def scan(
        self, sensor: str | Sensor, pose: Any = None, t: float = 0.0, seed: int | None = None
    ) -> Scan:
        """One frame of a spinning sensor, or one vertical scan of the panned LMS291, at t [s].

        pose: 4x4 world_T_sensor of the mount (default: ``sensor_pose()`` at the start); a
        panned sensor adds its pan at t. seed: of the beams' random draws (default: the
        world's); the same seed, pose and t give the same scan, bit for bit."""
        return self._scan(get_sensor(sensor), pose, t, seed, column_base=0)

    def sweep(
        self,
        sensor: str | Sensor,
        pose: Any = None,
        t0: float = 0.0,
        duration: float | None = None,
        seed: int | None = None,
    ) -> Scan:
        """All vertical scans of a panned sensor from t0 for duration [s] (default: one pan
        cycle, 75 scans of the LMS291), ``column`` numbering the scans; a spinning sensor
        gives its frame at t0."""
        s = get_sensor(sensor)
        if not s.panned:
            return self.scan(s, pose, t0, seed)
        count = max(1, int(round((duration or s.pan_period) / s.period)))
        return Scan.concatenate(
            [self._scan(s, pose, t0 + k * s.period, seed, column_base=k) for k in range(count)]
        )

    def _scan(self, s: Sensor, pose: Any, t: float, seed: int | None, column_base: int) -> Scan:
        m = self.sensor_pose() if pose is None else as_pose(pose, "pose")
        if not np.isfinite(t):
            raise ValueError(f"t: must be finite, got {t}")
        seed = self.seed if seed is None else int(seed)
        d = self._core.scan(
            s._model, np.ascontiguousarray(m), float(t), seed & (2**64 - 1), column_base
        )
        return Scan(**d, pose=m, sensor=s.name, materials=self.materials)

    def cast(self, origins: Any, directions: Any, max_range: float = 100.0, key: int = 0):
        """First returns of arbitrary rays (world frame): dict of t [m] (inf: none), object,
        material, truth. Random draws of ray i are keyed by (key, i)."""
        o = np.ascontiguousarray(origins, dtype=np.float64).reshape(-1, 3)
        d = np.ascontiguousarray(directions, dtype=np.float64).reshape(-1, 3)
        out = self._core.cast(o, d, float(max_range), int(key) & (2**64 - 1))
        out["object"] = out.pop("source")
        return out

    def truth_map(
        self,
        resolution: float = 0.2,
        samples: int = 4,
        extent: tuple[float, float, float, float] | None = None,
    ) -> TruthMap:
        """Truth per cell of `resolution` [m] over extent (default: the world's), each cell
        sampled at samples x samples points."""
        if not resolution > 0.0:
            raise ValueError(f"resolution: must be > 0 m, got {resolution}")
        x0, x1, y0, y1 = self.extent if extent is None else extent
        nx, ny = (
            int(np.ceil((x1 - x0) / resolution - 1e-9)),
            int(np.ceil((y1 - y0) / resolution - 1e-9)),
        )
        layers = self._core.truth(x0, y0, float(resolution), nx, ny, int(samples))
        return TruthMap(dict(layers), np.array([x0, y0]), float(resolution))

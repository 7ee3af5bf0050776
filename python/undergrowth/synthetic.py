"""Built-in synthetic vertical scans with known answers (flat, ramp, rock, ditch, grass, ...).

A small ray caster in the vertical plane of one column: the scene is a set of solid line
segments and permeable rectangles (grass, bushes) in (s, z); each beam of a vertical line scanner
returns its nearest solid hit, or stops inside a permeable volume after an exponentially
distributed path (Beer-Lambert, density per metre). Every return carries its material, so the
analysis can be scored. The full 3D simulator (``undergrowth.sim``) supersedes this for worlds;
these scans are the quick, exact fixtures of tests and the first demo.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["MATERIALS", "Scene2D", "SyntheticScan", "scan_names", "synthetic_scan"]

#: Material codes of synthetic returns.
MATERIALS = ("terrain", "rock", "grass", "wood", "branch", "canopy", "wall")

# RAVON's LMS291 on its mount, in the gravity-aligned vehicle frame.
_SENSOR = np.array([0.5, 0.0, 1.4])
_ANGLES_DEG = np.linspace(-90.0, 90.0, 361)  # straight down to straight up, 0.5 degree apart


@dataclass
class Scene2D:
    """Solid segments and permeable boxes in the (s, z) plane of one column."""

    segments: list[tuple[float, float, float, float, int]] = field(default_factory=list)
    volumes: list[tuple[float, float, float, float, float, int]] = field(default_factory=list)

    def segment(self, s0: float, z0: float, s1: float, z1: float, material: str) -> Scene2D:
        self.segments.append((s0, z0, s1, z1, MATERIALS.index(material)))
        return self

    def terrain(self, nodes: list[tuple[float, float]]) -> Scene2D:
        for (s0, z0), (s1, z1) in zip(nodes[:-1], nodes[1:], strict=True):
            self.segment(s0, z0, s1, z1, "terrain")
        return self

    def box(self, s0: float, s1: float, base: float, height: float, material: str) -> Scene2D:
        top = base + height
        self.segment(s0, base, s0, top, material)
        self.segment(s0, top, s1, top, material)
        self.segment(s1, top, s1, base, material)
        return self

    def volume(
        self, s0: float, s1: float, z0: float, z1: float, density: float, material: str
    ) -> Scene2D:
        """A permeable box; density [1/m]: mean free path of a beam inside is 1 / density."""
        self.volumes.append((s0, s1, z0, z1, density, MATERIALS.index(material)))
        return self

    def cast(
        self, sensor_z: float, angles_rad: np.ndarray, rng: np.random.Generator, max_range=80.0
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Beams from (0, sensor_z) at elevation angles; returns s, z, material of the hits."""
        ds = np.cos(angles_rad)[:, None]
        dz = np.sin(angles_rad)[:, None]
        t_hit = np.full(angles_rad.shape, np.inf)
        mat = np.full(angles_rad.shape, -1, dtype=np.int64)
        if self.segments:
            seg = np.asarray(self.segments, dtype=np.float64)
            s0, z0 = seg[:, 0], seg[:, 1] - sensor_z
            es, ez = seg[:, 2] - seg[:, 0], seg[:, 3] - seg[:, 1]
            den = ds * ez - dz * es
            with np.errstate(divide="ignore", invalid="ignore"):
                t = (s0 * ez - z0 * es) / den
                u = (s0 * dz - z0 * ds) / den
            ok = (np.abs(den) > 1e-12) & (t > 1e-9) & (u >= 0.0) & (u <= 1.0) & (t <= max_range)
            t = np.where(ok, t, np.inf)
            k = np.argmin(t, axis=1)
            t_hit = t[np.arange(t.shape[0]), k]
            mat = np.where(np.isfinite(t_hit), seg[k, 4].astype(np.int64), -1)
        for s0, s1, z0, z1, density, material in self.volumes:
            t0, t1 = _clip(0.0, ds[:, 0], s0, s1, np.zeros_like(t_hit), t_hit.copy())
            t0, t1 = _clip(sensor_z, dz[:, 0], z0, z1, t0, t1)
            stop = t0 + rng.exponential(1.0 / density, size=t0.shape)
            inside = (t0 < t1) & (stop < t1)
            t_hit = np.where(inside, stop, t_hit)
            mat = np.where(inside, material, mat)
        hit = np.isfinite(t_hit)
        t = t_hit[hit]
        return t * ds[hit, 0], sensor_z + t * dz[hit, 0], mat[hit]


def _clip(p, d, lo, hi, t0, t1):
    """Clips ray parameter intervals [t0, t1] to lo <= p + t d <= hi (empty: t0 >= t1)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        a = (lo - p) / d
        b = (hi - p) / d
    parallel = np.abs(d) < 1e-12
    inside = (p >= lo) & (p <= hi)
    enter = np.where(parallel, np.where(inside, -np.inf, np.inf), np.minimum(a, b))
    leave = np.where(parallel, np.where(inside, np.inf, -np.inf), np.maximum(a, b))
    return np.maximum(t0, enter), np.minimum(t1, leave)


@dataclass
class SyntheticScan:
    """One vertical scan in the gravity-aligned vehicle frame, with the material of each point."""

    name: str
    description: str
    points: np.ndarray  # (N, 3) float64
    sensor: np.ndarray  # (3,)
    material: np.ndarray  # (N,) int, index into MATERIALS
    s: np.ndarray  # (N,) in-plane distance from the sensor foot [m]

    def is_material(self, *names: str) -> np.ndarray:
        return np.isin(self.material, [MATERIALS.index(n) for n in names])


def _flat() -> Scene2D:
    return Scene2D().terrain([(-3.0, 0.0), (60.0, 0.0)])


def _scenes() -> dict[str, tuple[str, Scene2D]]:
    t20 = np.tan(np.radians(20.0))
    t70 = np.tan(np.radians(70.0))
    return {
        "flat": ("flat ground", _flat()),
        "ramp": (
            "flat, then a 20 degree ramp from 4 m (climbable: ground)",
            Scene2D().terrain([(-3.0, 0.0), (4.0, 0.0), (12.0, 8.0 * t20), (60.0, 8.0 * t20)]),
        ),
        "wall": (
            "a 70 degree wall at 6 m (too steep: not ground)",
            _flat().segment(6.0, 0.0, 6.0 + 3.0 / t70, 3.0, "wall"),
        ),
        "rock": ("a 0.6 m rock, 0.5 m long, at 5 m", _flat().box(5.0, 5.5, 0.0, 0.6, "rock")),
        "ditch": (
            "a ditch 1.2 m wide and 1 m deep at 6 m",
            Scene2D().terrain(
                [(-3.0, 0.0), (6.0, 0.0), (6.0, -1.0), (7.2, -1.0), (7.2, 0.0), (60.0, 0.0)]
            ),
        ),
        "grass": (
            "0.6 m grass from 2 m to 14 m that beams partly penetrate",
            _flat().volume(2.0, 14.0, 0.0, 0.6, 0.8, "grass"),
        ),
        "overhang": (
            "a branch 2.6 m up, above the 2.0 m robot, from 4 m to 7 m",
            _flat().segment(4.0, 2.6, 7.0, 2.6, "branch"),
        ),
    }


def scan_names() -> list[str]:
    """Names of the built-in synthetic scans."""
    return list(_scenes())


def synthetic_scan(name: str, seed: int = 0, yaw_deg: float = 0.0) -> SyntheticScan:
    """A built-in scan from RAVON's LMS291 (361 beams, 0.5 degree) at pan angle yaw_deg."""
    scenes = _scenes()
    if name not in scenes:
        raise ValueError(f"unknown synthetic scan '{name}'; choose from {', '.join(scenes)}")
    description, scene = scenes[name]
    rng = np.random.default_rng(seed)
    s, z, mat = scene.cast(_SENSOR[2], np.radians(_ANGLES_DEG), rng)
    yaw = np.radians(yaw_deg)
    pts = np.column_stack([_SENSOR[0] + s * np.cos(yaw), s * np.sin(yaw), z])
    return SyntheticScan(name, description, pts, _SENSOR.copy(), mat, s)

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

# RAVON's scanner mount, in the gravity-aligned vehicle frame.
_SENSOR = np.array([0.5, 0.0, 1.4])

#: Elevation angles [deg] of one column of each sensor model (data-sheet beam tables).
BEAM_TABLES = {
    # SICK LMS291 in RAVON's vertical mount: straight down to straight up, 0.5 degree apart.
    "lms291": np.linspace(-90.0, 90.0, 361),
    # Velodyne HDL-64E: upper block +2 to -8.33 deg (1/3 deg), lower block -8.83 to -24.33 deg.
    "hdl64": np.r_[np.linspace(2.0, -8.33, 32), np.linspace(-8.83, -24.33, 32)],
    # Ouster OS1-64 (uniform, 33.2 deg field of view).
    "os1_64": np.linspace(-16.6, 16.6, 64),
    # Velodyne VLP-16: -15 to +15 deg, 2 deg apart.
    "vlp16": np.linspace(-15.0, 15.0, 16),
}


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


def _rough(seed: int = 5) -> Scene2D:
    rng = np.random.default_rng(seed)
    s = np.arange(-3.0, 60.0, 0.25)
    z = rng.normal(0.0, 0.06, s.shape)
    z[s < 1.0] = 0.0
    return Scene2D().terrain(list(zip(s.tolist(), z.tolist(), strict=True)))


def _scenes() -> dict[str, tuple[str, Scene2D]]:
    t20 = np.tan(np.radians(20.0))
    t70 = np.tan(np.radians(70.0))
    return {
        "flat": ("flat ground", _flat()),
        "rough": ("rough ground: bumps of 6 cm standard deviation every 25 cm", _rough()),
        "ramp": (
            "flat, then a 20 degree ramp from 4 m (climbable: ground)",
            Scene2D().terrain([(-3.0, 0.0), (4.0, 0.0), (12.0, 8.0 * t20), (60.0, 8.0 * t20)]),
        ),
        "wall": (
            "a 70 degree wall at 6 m (too steep: not ground)",
            _flat().segment(6.0, 0.0, 6.0 + 3.0 / t70, 3.0, "wall"),
        ),
        "rock": ("a 0.6 m rock, 0.5 m long, at 5 m", _flat().box(5.0, 5.5, 0.0, 0.6, "rock")),
        "wide_rock": (
            "a 0.6 m rock with a flat top 1 m long at 5 m (Eq. 1 climbs onto its top)",
            _flat().box(5.0, 6.0, 0.0, 0.6, "rock"),
        ),
        "ledge": (
            "a 0.5 m step up at 6 m; the ground stays up",
            Scene2D().terrain([(-3.0, 0.0), (6.0, 0.0), (6.0, 0.5), (60.0, 0.5)]),
        ),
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
        "hidden_rock": (
            "a 0.35 m rock hidden in 0.6 m grass at 6 m",
            _flat().volume(2.0, 14.0, 0.0, 0.6, 0.8, "grass").box(6.0, 6.4, 0.0, 0.35, "rock"),
        ),
        "tree": (
            "a 0.4 m trunk at 8 m under a canopy from 2.5 m to 6 m",
            _flat().box(8.0, 8.4, 0.0, 6.0, "wood").volume(5.5, 11.0, 2.5, 6.0, 1.5, "canopy"),
        ),
        "branch": (
            "a branch 10 cm thick crossing the path 1.0 m up at 5 m: no ground contact",
            _flat().box(5.0, 5.1, 0.95, 0.1, "branch"),
        ),
        "high_branch": (
            "a branch 10 cm thick crossing the path 2.7 m up at 5 m: above the 2.0 m robot",
            _flat().box(5.0, 5.1, 2.65, 0.1, "branch"),
        ),
    }


#: What the analysis should find in each scene: (material, expected obstacle name) pairs;
#: the demo and the tests check them. "critical-free" scenes must have no critical point.
EXPECTED = {
    "flat": [("terrain", "NONE")],
    "rough": [("terrain", "NONE")],
    "ramp": [("terrain", "NONE")],
    "wall": [("wall", "INSURMOUNTABLE")],
    "rock": [("rock", "TACTILE")],
    "wide_rock": [("rock", "TACTILE")],
    "ledge": [("terrain", "STEP")],
    "ditch": [("terrain", "NEGATIVE")],
    "grass": [("grass", "VEGETATION")],
    "hidden_rock": [("grass", "VEGETATION")],
    "tree": [("wood", "INSURMOUNTABLE"), ("canopy", "HARMLESS_OVERHANG")],
    "branch": [("branch", "OVERHANGING")],
    "high_branch": [("branch", "HARMLESS_OVERHANG")],
}


def scan_names() -> list[str]:
    """Names of the built-in synthetic scans."""
    return list(_scenes())


def synthetic_scan(
    name: str, seed: int = 0, yaw_deg: float = 0.0, beams: str = "lms291"
) -> SyntheticScan:
    """A built-in scene seen by one column of a sensor on RAVON's mount, at azimuth yaw_deg.

    beams: "lms291" (the paper's vertical line scanner, 361 beams at 0.5 degree) or one column
    of a spinning LiDAR: "hdl64", "os1_64", "vlp16" (see BEAM_TABLES).
    """
    scenes = _scenes()
    if name not in scenes:
        raise ValueError(f"unknown synthetic scan '{name}'; choose from {', '.join(scenes)}")
    if beams not in BEAM_TABLES:
        raise ValueError(f"unknown beam table '{beams}'; choose from {', '.join(BEAM_TABLES)}")
    description, scene = scenes[name]
    rng = np.random.default_rng(seed)
    s, z, mat = scene.cast(_SENSOR[2], np.radians(BEAM_TABLES[beams]), rng)
    yaw = np.radians(yaw_deg)
    pts = np.column_stack([_SENSOR[0] + s * np.cos(yaw), s * np.sin(yaw), z])
    return SyntheticScan(name, description, pts, _SENSOR.copy(), mat, s)

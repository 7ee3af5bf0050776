"""The terrain rasters of a scenario: fractal heightfield, slope, trail, carved features, grass.

Heights live on the nodes of a regular grid (row = y); truth and the grass layer per cell
(between four nodes). The C++ caster triangulates each cell along its (i, j)-(i+1, j+1)
diagonal; :meth:`Rasters.height_at` interpolates the same way.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from undergrowth._core import Obstacle
from undergrowth.sim.geometry2d import area_mask, polyline_distance
from undergrowth.sim.schema import Noise, Scenario
from undergrowth.sim.schema_objects import Ditch, Grass, Hole, Puddle, Step

__all__ = ["Rasters", "build_terrain", "fractal_noise"]

_MARK_DEPTH = 0.05  # [m] carved deeper than this, a cell belongs to its ditch or hole


@dataclass
class Rasters:
    """x0, y0: world position of node (0, 0) [m]; height (ny, nx) [m] per node; the rest
    (ny - 1, nx - 1) per cell."""

    x0: float
    y0: float
    resolution: float
    height: np.ndarray  # float32
    truth: np.ndarray  # uint8 Obstacle
    veg_height: np.ndarray  # float32 [m]
    veg_density: np.ndarray  # float32 [1/m]
    veg_material: np.ndarray  # uint8

    def nodes(self) -> tuple[np.ndarray, np.ndarray]:
        ny, nx = self.height.shape
        return self.x0 + self.resolution * np.arange(nx), self.y0 + self.resolution * np.arange(ny)

    def cell_centers(self) -> tuple[np.ndarray, np.ndarray]:
        xs, ys = self.nodes()
        return np.meshgrid(0.5 * (xs[1:] + xs[:-1]), 0.5 * (ys[1:] + ys[:-1]))

    def height_at(self, x, y) -> np.ndarray:
        """Ground height [m] at world (x, y), as the caster sees it; NaN outside."""
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        ny, nx = self.height.shape
        gx, gy = (x - self.x0) / self.resolution, (y - self.y0) / self.resolution
        inside = (gx >= 0) & (gx <= nx - 1) & (gy >= 0) & (gy <= ny - 1)
        i = np.clip(np.floor(gx).astype(int), 0, nx - 2)
        j = np.clip(np.floor(gy).astype(int), 0, ny - 2)
        u, v = np.clip(gx - i, 0, 1), np.clip(gy - j, 0, 1)
        h = self.height.astype(float)
        z00, z10, z01, z11 = h[j, i], h[j, i + 1], h[j + 1, i], h[j + 1, i + 1]
        lower = z00 + u * (z10 - z00) + v * (z11 - z10)
        upper = z00 + v * (z01 - z00) + u * (z11 - z01)
        return np.where(inside, np.where(u >= v, lower, upper), np.nan)


def fractal_noise(xs: np.ndarray, ys: np.ndarray, spec: Noise, rng: np.random.Generator):
    """Value noise summed over octaves on the grid xs x ys: (len(ys), len(xs)) [m]."""
    out = np.zeros((len(ys), len(xs)))
    amplitude, wavelength = spec.amplitude, spec.wavelength
    for _ in range(spec.octaves):
        out += amplitude * _value_noise(xs, ys, wavelength, rng)
        amplitude *= spec.persistence
        wavelength *= 0.5
    return out


def _value_noise(xs: np.ndarray, ys: np.ndarray, wavelength: float, rng: np.random.Generator):
    gx = (xs - xs[0]) / wavelength + rng.uniform(0.0, 1.0)
    gy = (ys - ys[0]) / wavelength + rng.uniform(0.0, 1.0)
    i, j = np.floor(gx).astype(int), np.floor(gy).astype(int)
    lattice = rng.uniform(-1.0, 1.0, size=(j.max() + 2, i.max() + 2))
    fx = _smooth(gx - i)[None, :]
    fy = _smooth(gy - j)[:, None]
    top = lattice[np.ix_(j, i)] * (1 - fx) + lattice[np.ix_(j, i + 1)] * fx
    bottom = lattice[np.ix_(j + 1, i)] * (1 - fx) + lattice[np.ix_(j + 1, i + 1)] * fx
    return top * (1 - fy) + bottom * fy


def _smooth(f: np.ndarray) -> np.ndarray:
    return f * f * (3.0 - 2.0 * f)


def _cell_max(node_values: np.ndarray) -> np.ndarray:
    v = node_values
    return np.maximum(np.maximum(v[:-1, :-1], v[1:, :-1]), np.maximum(v[:-1, 1:], v[1:, 1:]))


def _cell_min(node_values: np.ndarray) -> np.ndarray:
    return -_cell_max(-node_values)


def _carve(feature: Ditch | Hole, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Depth [m] a ditch or hole removes at each node: full depth inside, walls at wall_deg."""
    if isinstance(feature, Ditch):
        d = polyline_distance(np.asarray(feature.points), x, y)
        half = 0.5 * feature.width
    else:
        d = np.hypot(x - feature.center[0], y - feature.center[1])
        half = feature.radius
    wall = np.tan(np.radians(feature.wall_deg)) if feature.wall_deg < 90.0 else 1e6
    return np.minimum(feature.depth, np.maximum(0.0, (half - d) * wall))


def _default_truth(feature: Ditch | Hole | Step, vehicle) -> str:
    if isinstance(feature, Step):
        return "step" if feature.height > vehicle.max_step else "none"
    gap = feature.width if isinstance(feature, Ditch) else 2.0 * feature.radius
    deep = feature.depth > vehicle.max_step and gap >= 0.5 * vehicle.wheel_diameter
    return "negative" if deep else "none"


def _apply_features(spec: Scenario, x, y, z, truth: np.ndarray, vehicle) -> None:
    for f in spec.features:
        if isinstance(f, Puddle):
            d = np.hypot(x - f.center[0], y - f.center[1])
            z -= np.where(d < f.radius, f.depth * (1.0 - (d / f.radius) ** 2), 0.0)
            continue
        if isinstance(f, Step):
            c, s = np.cos(np.radians(f.yaw_deg)), np.sin(np.radians(f.yaw_deg))
            u = c * (x - f.center[0]) + s * (y - f.center[1])
            v = -s * (x - f.center[0]) + c * (y - f.center[1])
            raise_ = np.where(
                (np.abs(u) <= 0.5 * f.size[0]) & (np.abs(v) <= 0.5 * f.size[1]), 1.0, 0.0
            )
            z += f.height * raise_
            marked = _cell_max(raise_) - _cell_min(raise_) > 0.5
        else:
            carve = _carve(f, x, y)
            z -= carve
            marked = _cell_max(carve) > _MARK_DEPTH
        code = int(Obstacle.__members__[(f.truth or _default_truth(f, vehicle)).upper()])
        if code:
            truth[marked] = code


def _apply_grass(grass: list[Grass], r: Rasters, ids: dict[str, int], densities, rng) -> None:
    cx, cy = r.cell_centers()
    xs, ys = r.nodes()
    if not grass:
        return
    wobble = fractal_noise(xs, ys, Noise(amplitude=1.0, wavelength=3.0, octaves=2), rng)
    for g in grass:
        inside = area_mask(g.area, cx, cy)
        h = g.height * (1.0 + g.height_noise * np.clip(wobble[:-1, :-1], -1.0, 1.0))
        density = g.density if g.density is not None else densities[g.material]
        r.veg_height[inside] = h[inside]
        r.veg_density[inside] = density
        r.veg_material[inside] = ids[g.material]


def build_terrain(
    spec: Scenario,
    grass: list[Grass],
    ids: dict[str, int],
    densities,
    vehicle,
    rng: np.random.Generator,
) -> Rasters:
    """The rasters of spec.terrain with its trail, features and the grass areas applied."""
    t = spec.terrain
    xmin, xmax, ymin, ymax = spec.extent
    nx = int(round((xmax - xmin) / t.resolution)) + 1
    ny = int(round((ymax - ymin) / t.resolution)) + 1
    xs, ys = xmin + t.resolution * np.arange(nx), ymin + t.resolution * np.arange(ny)
    x, y = np.meshgrid(xs, ys)
    a = np.radians(t.slope_direction_deg)
    z = t.base + np.tan(np.radians(t.slope_deg)) * (np.cos(a) * x + np.sin(a) * y)
    noise = fractal_noise(xs, ys, t.noise, rng)
    if spec.trail is not None:
        d = polyline_distance(np.asarray(spec.trail.points), x, y)
        on = np.clip((0.5 * spec.trail.width + 1.0 - d) / 1.0, 0.0, 1.0)  # 1 m banks
        on = _smooth(on)
        z -= on * spec.trail.sink
        noise *= 1.0 - spec.trail.flatten * on
    z += noise
    cells = (ny - 1, nx - 1)
    truth = np.zeros(cells, dtype=np.uint8)
    _apply_features(spec, x, y, z, truth, vehicle)
    r = Rasters(
        xmin,
        ymin,
        t.resolution,
        z.astype(np.float32),
        truth,
        np.zeros(cells, np.float32),
        np.zeros(cells, np.float32),
        np.full(cells, ids["grass"], dtype=np.uint8),
    )
    _apply_grass(grass, r, ids, densities, rng)
    return r

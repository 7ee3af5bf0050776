"""Plane geometry of scenario files: areas, polylines, and sampling in them (world x, y [m])."""

from __future__ import annotations

import numpy as np

from undergrowth.sim.schema_base import Area

__all__ = ["area_bounds", "area_mask", "polyline_distance", "sample_in_area"]


def _local(area: Area, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Coordinates in the area's own frame (centred, yaw undone)."""
    cx, cy = area.center  # type: ignore[misc]
    c, s = np.cos(np.radians(area.yaw_deg)), np.sin(np.radians(area.yaw_deg))
    dx, dy = x - cx, y - cy
    return c * dx + s * dy, -s * dx + c * dy


def area_mask(area: Area, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """True where (x, y) lies inside the area (arrays of any equal shape)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if area.polygon is not None:
        return _in_polygon(np.asarray(area.polygon, dtype=float), x, y)
    u, v = _local(area, x, y)
    if area.radius is not None:
        return u * u + v * v <= area.radius**2
    sx, sy = area.size  # type: ignore[misc]
    return (np.abs(u) <= 0.5 * sx) & (np.abs(v) <= 0.5 * sy)


def _in_polygon(poly: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Even-odd rule, vectorised over the points."""
    inside = np.zeros(np.broadcast(x, y).shape, dtype=bool)
    for (x0, y0), (x1, y1) in zip(poly, np.roll(poly, -1, axis=0), strict=True):
        crosses = (y0 > y) != (y1 > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            x_cross = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
        inside ^= crosses & (x < x_cross)
    return inside


def area_bounds(area: Area) -> tuple[float, float, float, float]:
    """xmin, xmax, ymin, ymax [m] of the area."""
    if area.polygon is not None:
        p = np.asarray(area.polygon, dtype=float)
        return (
            float(p[:, 0].min()),
            float(p[:, 0].max()),
            float(p[:, 1].min()),
            float(p[:, 1].max()),
        )
    cx, cy = area.center  # type: ignore[misc]
    r = area.radius if area.radius is not None else 0.5 * float(np.hypot(*area.size))  # type: ignore[misc]
    return cx - r, cx + r, cy - r, cy + r


def sample_in_area(area: Area, n: int, rng: np.random.Generator) -> np.ndarray:
    """n uniform points (n, 2) in the area, by rejection from its bounds."""
    x0, x1, y0, y1 = area_bounds(area)
    out = np.empty((0, 2))
    for _ in range(100):
        if len(out) >= n:
            break
        m = max(16, 4 * (n - len(out)))
        p = np.column_stack([rng.uniform(x0, x1, m), rng.uniform(y0, y1, m)])
        out = np.vstack([out, p[area_mask(area, p[:, 0], p[:, 1])]])
    return out[:n]


def polyline_distance(points: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Distance [m] from each (x, y) to the polyline through points (K, 2)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    best = np.full(np.broadcast(x, y).shape, np.inf)
    pts = np.asarray(points, dtype=float)
    for (x0, y0), (x1, y1) in zip(pts[:-1], pts[1:], strict=True):
        dx, dy = x1 - x0, y1 - y0
        length2 = max(dx * dx + dy * dy, 1e-12)
        f = np.clip(((x - x0) * dx + (y - y0) * dy) / length2, 0.0, 1.0)
        best = np.minimum(best, np.hypot(x - (x0 + f * dx), y - (y0 + f * dy)))
    return best

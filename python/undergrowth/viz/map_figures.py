"""Pictures of the short-term memory and the virtual sensors, after the paper's Fig. 9 and 10.

Fig. 9 splits the map into (a) ground and objects near the ground (traversable), (b) obstacles
with ground contact (tactile), (c) overhanging and insurmountable obstacles, (d) harmless
overhangs. Fig. 10 shows polar and Cartesian sector maps over all obstacles and over critical
ones.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from undergrowth.viz.colors import OBSTACLE_COLORS
from undergrowth.viz.figures import _pyplot, _save

if TYPE_CHECKING:
    from undergrowth.memory import GridMap
    from undergrowth.pipeline import SectorMap

# (title, [(obstacle value, marker, label)]) per panel of Fig. 9.
_PANELS = [
    ("(a) ground and objects near the ground", [(1, "o", "vegetation")]),
    ("(b) obstacles with ground contact: tactile", [(2, "o", "tactile"), (7, "s", "step")]),
    (
        "(c) overhanging and insurmountable",
        [(4, "o", "overhanging"), (3, "s", "insurmountable"), (6, "x", "negative")],
    ),  # fmt: skip
    ("(d) harmless overhangs (above the robot)", [(5, "o", "harmless overhang")]),
]


def _footprint(ax, pose: np.ndarray, vehicle=None):
    front, length, width = (0.4, 2.4, 1.4) if vehicle is None else (
        vehicle.front_x, vehicle.length, vehicle.width)  # fmt: skip
    corners = np.array(
        [[front, width / 2], [front, -width / 2], [front - length, -width / 2],
         [front - length, width / 2], [front, width / 2]]
    )  # fmt: skip
    world = corners @ pose[:2, :2].T + pose[:2, 3]
    ax.plot(world[:, 0], world[:, 1], "-", color="black", lw=1.2)


def _field_centres(grid: GridMap, mask: np.ndarray) -> np.ndarray:
    rows, cols = np.nonzero(mask)
    x0, y0 = grid.origin
    r = grid.resolution
    return np.column_stack([x0 + (cols + 0.5) * r, y0 + (rows + 0.5) * r])


def map_figure(
    path: Path,
    grid: GridMap,
    pose: np.ndarray,
    path_xy: np.ndarray | None = None,
    half_extent: float = 14.0,
    title: str = "",
    vehicle=None,
) -> Path:
    """Fig. 9: the map around the vehicle split into four panels by what the robot may do.
    vehicle: the configuration's vehicle section, for the footprint (default RAVON's)."""
    plt = _pyplot()
    layers = grid.layers
    kinds = np.nan_to_num(layers["kinds"], nan=0.0).astype(np.uint32)
    ground = layers["ground"] == 1.0
    rating = layers["rating"]
    fig, axes = plt.subplots(1, 4, figsize=(18, 4.9), squeeze=False)
    cx, cy = pose[0, 3], pose[1, 3]
    for ax, (panel_title, entries) in zip(axes[0], _PANELS, strict=True):
        if panel_title.startswith("(a)"):
            xy = _field_centres(grid, ground)
            rr = rating[ground]
            ax.scatter(xy[:, 0], xy[:, 1], s=6, facecolors="none",
                       edgecolors=plt.cm.Greys(0.25 + np.nan_to_num(rr)), lw=0.5,
                       label="ground (darker: rougher)")  # fmt: skip
        for value, marker, label in entries:
            xy = _field_centres(grid, (kinds & (1 << value)) != 0)
            colour = OBSTACLE_COLORS[value][1]
            if marker == "o":
                ax.scatter(xy[:, 0], xy[:, 1], s=10, color=colour, lw=0, label=label)
            else:
                ax.scatter(xy[:, 0], xy[:, 1], s=12, color=colour, marker=marker, lw=1,
                           label=label)  # fmt: skip
        if path_xy is not None and len(path_xy):
            ax.plot(path_xy[:, 0], path_xy[:, 1], "-", color="#1565c0", lw=1.0, label="path")
        _footprint(ax, pose, vehicle)
        ax.set_xlim(cx - half_extent, cx + half_extent)
        ax.set_ylim(cy - half_extent, cy + half_extent)
        ax.set_aspect("equal")
        ax.grid(alpha=0.25)
        ax.set_title(panel_title, fontsize=9)
        ax.tick_params(labelsize=7)
        ax.legend(loc="upper right", fontsize=7, markerscale=1.5, framealpha=0.85)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    out = _save(fig, path)
    plt.close(fig)
    return out


def _shade(rating: float, critical: bool) -> str:
    if critical:
        return "#000000"
    return "#616161" if rating >= 0.5 else "#bdbdbd"


def _draw_polar(ax, m: SectorMap, origin: tuple[float, float], reach: float) -> None:
    from matplotlib.patches import Wedge

    width = float(np.mean(np.diff(m.angles))) if len(m.angles) > 1 else np.pi
    for a, d, r, t in zip(m.angles, m.distance, m.rating, m.type, strict=True):
        lo, hi = np.degrees(a - width / 2), np.degrees(a + width / 2)
        ax.add_patch(Wedge(origin, reach, lo, hi, fc="none", ec="#e0e0e0", lw=0.5))
        if np.isfinite(d):
            critical = int(t) in (3, 4, 6, 7)
            shade = _shade(r, critical)
            ax.add_patch(Wedge(origin, min(d, reach), lo, hi, fc=shade, ec="none", alpha=0.35))
            # the nearest obstacle itself, as a band at its distance (visible even at 0 m)
            ax.add_patch(Wedge(origin, min(d, reach) + 0.4, lo, hi, width=0.4, fc=shade,
                               ec="white", lw=0.3))  # fmt: skip


def _draw_cartesian(ax, m: SectorMap, cells: list[tuple[float, float, float, float]]) -> None:
    from matplotlib.patches import Rectangle

    for (x0, x1, y0, y1), d, r, t in zip(cells, m.distance, m.rating, m.type, strict=True):
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fc="none", ec="#e0e0e0", lw=0.5))
        if np.isfinite(d):
            critical = int(t) in (3, 4, 6, 7)
            ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fc=_shade(r, critical),
                                   ec="white", lw=0.5, alpha=0.85))  # fmt: skip
            ax.text((x0 + x1) / 2, (y0 + y1) / 2, f"{d:.1f}", fontsize=6, ha="center",
                    va="center", color="white" if critical or r >= 0.5 else "black")  # fmt: skip


def _cells(region) -> list[tuple[float, float, float, float]]:
    out = []
    for i in range(region.nx):
        for j in range(region.ny):
            x0 = region.x0 + i * (region.x1 - region.x0) / region.nx
            y0 = region.y0 + j * (region.y1 - region.y0) / region.ny
            out.append((x0, x0 + (region.x1 - region.x0) / region.nx, y0,
                        y0 + (region.y1 - region.y0) / region.ny))  # fmt: skip
    return out


def sector_figure(path: Path, sensors: dict, regions: list, title: str = "", vehicle=None) -> Path:
    """Fig. 10: polar and Cartesian sector maps in the vehicle frame, all obstacles (top) and
    critical ones (bottom). Light grey: rated below 0.5 (drive slowly); dark grey: 0.5 or more
    (tactile test only); black: critical (evade)."""
    plt = _pyplot()
    polar = [r for r in regions if r.kind == "polar"]
    cartesian = [r for r in regions if r.kind == "cartesian"]
    fig, axes = plt.subplots(2, 2, figsize=(11, 10), squeeze=False)
    for row, suffix in enumerate(("", "/critical")):
        for col, group in enumerate((polar, cartesian)):
            ax = axes[row, col]
            for region in group:
                m = sensors[region.name + suffix]
                if region.kind == "polar":
                    _draw_polar(ax, m, (region.origin_x, region.origin_y), region.range)
                else:
                    _draw_cartesian(ax, m, _cells(region))
            _footprint(ax, np.eye(4), vehicle)
            kind = "polar" if col == 0 else "Cartesian"
            which = "critical obstacles" if suffix else "all obstacles"
            ax.set_title(f"({'abcd'[2 * row + col]}) {kind} sector maps: {which}", fontsize=9)
            ax.set_xlim(-8, 12)
            ax.set_ylim(-10, 10)
            ax.set_aspect("equal")
            ax.grid(alpha=0.25)
            ax.set_xlabel("x [m] (vehicle frame, forward)", fontsize=8)
            ax.set_ylabel("y [m] (left)", fontsize=8)
            ax.tick_params(labelsize=7)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    out = _save(fig, path)
    plt.close(fig)
    return out

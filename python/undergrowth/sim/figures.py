"""Pictures of simulated worlds and scans (matplotlib, Agg): PNG files.

``world_figure``: the truth map from above (obstacle classes, ``viz.colors.OBSTACLE_COLORS``)
and the ground height with the vegetation on it, with the trail, start, goal and sensor.
``scan_figure``: the returns coloured by truth class and by material, from above (a frame or
a sweep) or from the side (one vertical scan of the panned LMS291).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from undergrowth.sim.results import Scan, TruthMap
from undergrowth.viz.colors import OBSTACLE_COLORS, colors_of
from undergrowth.viz.figures import _pyplot, _save

__all__ = ["MATERIAL_COLORS", "scan_figure", "world_figure"]

#: Material name -> hex colour; materials a scenario adds cycle through _EXTRA.
MATERIAL_COLORS = {
    "soil": "#8d6e63",
    "rock": "#616161",
    "wood": "#4e342e",
    "leaves": "#2e7d32",
    "bush": "#9e9d24",
    "grass": "#9ccc65",
    "water": "#1e88e5",
}
_EXTRA = ("#ab47bc", "#26c6da", "#ff7043", "#5c6bc0", "#d4e157")


def _material_table(names: tuple[str, ...]) -> dict[int, tuple[str, str]]:
    return {i: (n, MATERIAL_COLORS.get(n, _EXTRA[i % len(_EXTRA)])) for i, n in enumerate(names)}


def _legend(ax, values: np.ndarray, table: dict[int, tuple[str, str]], loc="upper right"):
    from matplotlib.patches import Patch

    present = sorted(set(np.unique(values).tolist()) & set(table))
    handles = [Patch(color=table[v][1], label=table[v][0]) for v in present]
    ax.legend(handles=handles, loc=loc, fontsize=7, framealpha=0.85)


def _route(ax, world, sensor_xy=None) -> None:
    """Trail, start (arrow), goal (star) and the sensor's position."""
    if world.path is not None:
        ax.plot(world.path[:, 0], world.path[:, 1], "--", color="white", lw=1.4)
        ax.plot(world.path[:, 0], world.path[:, 1], "--", color="black", lw=0.7)
    x, y = world.start[0, 3], world.start[1, 3]
    hx, hy = world.start[0, 0], world.start[1, 0]
    ax.annotate(
        "",
        xy=(x + 2.5 * hx, y + 2.5 * hy),
        xytext=(x, y),
        arrowprops={"arrowstyle": "-|>", "color": "black", "lw": 1.5},
    )
    if world.goal is not None:
        ax.plot(*world.goal, marker="*", ms=14, color="gold", mec="black")
    if sensor_xy is not None:
        ax.plot(*sensor_xy, marker="o", ms=6, color="red", mec="black")


def world_figure(
    path: Path,
    world,
    truth: TruthMap,
    sensor_pose: np.ndarray | None = None,
    title: str | None = None,
) -> Path:
    """Truth classes and ground height of the world, from above (x right, y up)."""
    from matplotlib.colors import BoundaryNorm, ListedColormap

    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(14, 6.4))
    cmap = ListedColormap([OBSTACLE_COLORS[i][1] for i in range(8)])
    norm = BoundaryNorm(np.arange(-0.5, 8.5), cmap.N)
    obstacle = truth.layers["obstacle"]
    axes[0].imshow(
        obstacle, origin="lower", extent=truth.extent, cmap=cmap, norm=norm, interpolation="nearest"
    )
    _legend(axes[0], obstacle, OBSTACLE_COLORS)
    axes[0].set_title("truth: worst obstacle class per 0.2 m cell", fontsize=9)
    ground = truth.layers["ground_height"]
    im = axes[1].imshow(
        ground, origin="lower", extent=truth.extent, cmap="copper", interpolation="bilinear"
    )
    axes[1].contour(
        ground,
        levels=12,
        colors="black",
        linewidths=0.3,
        alpha=0.5,
        extent=truth.extent,
        origin="lower",
    )
    veg = np.ma.masked_less_equal(truth.layers["vegetation_height"], 0.0)
    axes[1].imshow(
        veg,
        origin="lower",
        extent=truth.extent,
        cmap="Greens",
        alpha=0.45,
        vmin=0.0,
        vmax=2.0,
        interpolation="nearest",
    )
    fig.colorbar(im, ax=axes[1], shrink=0.8, label="ground height [m]")
    axes[1].set_title("ground height (contours), vegetation standing on it (green)", fontsize=9)
    sensor_xy = None if sensor_pose is None else sensor_pose[:2, 3]
    for ax in axes:
        _route(ax, world, sensor_xy)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_aspect("equal")
    fig.suptitle(title or f"{world.name}: {world.description}", fontsize=10)
    fig.tight_layout()
    out = _save(fig, path)
    plt.close(fig)
    return out


def scan_figure(
    path: Path, world, scan: Scan, title: str | None = None, extent: float = 40.0
) -> Path:
    """Returns coloured by truth (left) and material (right)."""
    plt = _pyplot()
    materials = _material_table(scan.materials)
    single = len(scan) > 0 and np.all(scan.column == scan.column[0]) and np.ptp(scan.pan) == 0
    fig, axes = plt.subplots(1, 2, figsize=(14, 4.6 if single else 6.6))
    if single:  # one vertical scan: its own plane, s along the pan direction
        c, s = np.cos(scan.pan[0]), np.sin(scan.pan[0])
        u = scan.points[:, 0] * c + scan.points[:, 1] * s
        xy = np.column_stack([u, scan.points[:, 2]])
        labels = ("s [m] (along the scan)", "z [m] (sensor frame)")
    else:
        xy = scan.world_points()[:, :2]
        labels = ("x [m]", "y [m]")
    for ax, values, table, name in (
        (axes[0], scan.truth, OBSTACLE_COLORS, "truth class"),
        (axes[1], scan.material, materials, "material"),
    ):
        order = np.argsort(values, kind="stable")
        ax.scatter(
            xy[order, 0],
            xy[order, 1],
            c=colors_of(values[order], table),
            s=4 if single else 0.5,
            linewidths=0,
        )
        _legend(ax, values, table)
        ax.set_xlabel(labels[0])
        ax.set_ylabel(labels[1])
        ax.set_title(f"{scan.sensor}: {len(scan)} returns by {name}", fontsize=9)
        if not single:
            x0, y0 = scan.pose[0, 3], scan.pose[1, 3]
            xmin, xmax, ymin, ymax = world.extent
            ax.set_xlim(max(xmin, x0 - extent), min(xmax, x0 + extent))
            ax.set_ylim(max(ymin, y0 - extent), min(ymax, y0 + extent))
            _route(ax, world, scan.pose[:2, 3])
        ax.set_aspect("equal")
        ax.grid(alpha=0.3)
    fig.suptitle(title or f"{world.name}, {scan.sensor}", fontsize=10)
    fig.tight_layout()
    out = _save(fig, path)
    plt.close(fig)
    return out

"""Pictures of a closed-loop drive, after the paper's Fig. 11 (the path of the autonomous drive
over the terrain) and Fig. 12 (the obstacle map and the affected sectors at checkpoints)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from undergrowth.viz.figures import _pyplot, _save
from undergrowth.viz.map_figures import _cells, _draw_cartesian, _draw_polar, _footprint

__all__ = ["MODE_COLORS", "checkpoint_figure", "drive_figure"]

#: Colour of the driven path per network mode.
MODE_COLORS = {
    "follow": "#1565c0",
    "slow": "#42a5f5",
    "evade": "#8e24aa",
    "squeeze": "#f9a825",
    "creep": "#ef6c00",
    "stop": "#b71c1c",
    "back_off": "#e53935",
    "turn_around": "#6d4c41",
    "done": "#1565c0",
}
_CRITICAL = (3, 4, 6, 7)


def _truth_image(ax, truth, extent) -> None:
    ob = truth.layers["obstacle"]
    rgb = np.ones(ob.shape + (3,))
    rgb[ob == 1] = (0.75, 0.88, 0.72)  # vegetation
    rgb[ob == 2] = (0.72, 0.6, 0.5)  # tactile
    rgb[np.isin(ob, _CRITICAL)] = (0.25, 0.25, 0.25)  # critical
    ax.imshow(rgb, origin="lower", extent=truth.extent, interpolation="nearest")
    ax.set_xlim(extent[0], extent[1])
    ax.set_ylim(extent[2], extent[3])


def drive_figure(path: Path, world: Any, result: Any, checkpoints: list | None = None,
                 title: str = "") -> Path:  # fmt: skip
    """Fig. 11: the truth from above (green vegetation, brown tactile, dark critical), the
    trail (dashed), the driven path coloured by mode, contacts (x), collisions (!) and the
    numbered checkpoints (x, y)."""
    plt = _pyplot()
    truth = world.truth_map(resolution=0.2)
    xs, ys = result.path[:, 0], result.path[:, 1]
    pad = 6.0
    extent = (xs.min() - pad, max(xs.max(), result.goal[0]) + pad, ys.min() - pad, ys.max() + pad)
    fig, ax = plt.subplots(figsize=(14, 14 * (extent[3] - extent[2]) / (extent[1] - extent[0]) + 1))
    _truth_image(ax, truth, extent)
    if world.path is not None:
        ax.plot(world.path[:, 0], world.path[:, 1], "--", color="#757575", lw=1, label="trail")
    modes = np.array(result.mode)
    for mode, colour in MODE_COLORS.items():
        sel = modes == mode
        if sel.any() and mode != "done":
            ax.scatter(xs[sel], ys[sel], s=2, color=colour, label=mode, zorder=3)
    for _t, kind, x, y in result.events:
        if kind == "contact":
            ax.plot(x, y, "x", color="red", ms=12, mew=2.5, zorder=4)
        elif kind == "collision":
            ax.plot(x, y, "o", mfc="none", mec="red", ms=14, mew=2, zorder=4)
    for k, (x, y) in enumerate(checkpoints or [], start=1):
        ax.annotate(f"({k})", (x, y), xytext=(0, 14), textcoords="offset points", fontsize=12,
                    ha="center", weight="bold", zorder=5)  # fmt: skip
        ax.plot(x, y, "o", color="black", ms=5, zorder=5)
    ax.plot(*result.goal, "*", color="gold", mec="black", ms=16, zorder=5)
    ax.set_aspect("equal")
    ax.grid(alpha=0.2)
    ax.legend(loc="upper left", fontsize=8, markerscale=4, ncol=4, framealpha=0.9)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    s = result.summary()
    ax.set_title(title or (
        f"{s['scenario']}: {'reached' if s['reached'] else 'not reached'} in {s['time_s']} s, "
        f"mean {s['mean_speed_mps']} m/s, creep {s['creep_time_s']} s, contacts "
        f"{s['tactile_contacts']}, back-offs {s['back_offs']}, collisions {s['collisions']}"
    ), fontsize=10)  # fmt: skip
    fig.tight_layout()
    out = _save(fig, path)
    plt.close(fig)
    return out


def _map_panel(ax, grid, pose, path_xy, half: float, vehicle) -> None:
    layers = grid.layers
    rating = np.nan_to_num(layers["rating"], nan=-1.0)
    critical = np.nan_to_num(layers["critical"]) == 1.0
    known = layers["known"] == 1.0
    x0, y0 = grid.origin
    r = grid.resolution
    for mask, colour, size, label in (
        (known & (rating < 0.5) & ~critical & (rating <= 0.0), "#eeeeee", 3, "ground"),
        (known & (rating > 0.0) & (rating < 0.5) & ~critical, "#bdbdbd", 5, "rated < 0.5"),
        (known & (rating >= 0.5) & ~critical, "#616161", 6, "rated >= 0.5"),
        (critical, "#000000", 7, "critical"),
    ):
        rows, cols = np.nonzero(mask)
        ax.scatter(x0 + (cols + 0.5) * r, y0 + (rows + 0.5) * r, s=size, color=colour, lw=0,
                   label=label)  # fmt: skip
    if path_xy is not None and len(path_xy):
        ax.plot(path_xy[:, 0], path_xy[:, 1], "-", color="#1565c0", lw=1.2, label="path")
    _footprint(ax, pose, vehicle)
    cx, cy = pose[0, 3], pose[1, 3]
    ax.set_xlim(cx - half, cx + half)
    ax.set_ylim(cy - half, cy + half)
    ax.set_aspect("equal")
    ax.grid(alpha=0.2)
    ax.tick_params(labelsize=7)


def checkpoint_figure(path: Path, snapshots: list[dict], vehicle=None, title: str = "") -> Path:
    """Fig. 12: per checkpoint (a row) the obstacle map around the robot (light grey rated
    < 0.5, dark grey >= 0.5, black critical) with the path so far, and the front sector maps
    in the vehicle frame (grey: all obstacles, black: critical). snapshots: dicts with grid,
    pose, path, sensors, regions, label, as ``demo.forest_trail_drive`` collects them."""
    plt = _pyplot()
    n = len(snapshots)
    fig, axes = plt.subplots(n, 3, figsize=(15, 5 * n), squeeze=False)
    for row, snap in enumerate(snapshots):
        ax = axes[row, 0]
        _map_panel(ax, snap["grid"], snap["pose"], snap["path"], 10.0, vehicle)
        ax.set_title(f"{snap['label']}: short-term memory", fontsize=9)
        if row == 0:
            ax.legend(loc="upper right", fontsize=7, markerscale=2, framealpha=0.85)
        for col, suffix in ((1, ""), (2, "/critical")):
            ax = axes[row, col]
            for region in snap["regions"]:
                m = snap["sensors"][region.name + suffix]
                if region.kind == "polar":
                    _draw_polar(ax, m, (region.origin_x, region.origin_y), region.range)
                elif region.name == "lanes":
                    _draw_cartesian(ax, m, _cells(region))
            _footprint(ax, np.eye(4), vehicle)
            which = "critical obstacles" if suffix else "all obstacles"
            ax.set_title(f"{snap['label']}: front sector maps, {which}", fontsize=9)
            ax.set_xlim(-3, 11)
            ax.set_ylim(-7, 7)
            ax.set_aspect("equal")
            ax.grid(alpha=0.2)
            ax.tick_params(labelsize=7)
    if title:
        fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    out = _save(fig, path)
    plt.close(fig)
    return out

"""PNG figures with matplotlib (Agg, no display needed)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from undergrowth.viz.colors import CLASS_COLORS, OBSTACLE_COLORS, colors_of


def _pyplot():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def _legend(ax, values: np.ndarray, table: dict[int, tuple[str, str]]) -> None:
    from matplotlib.lines import Line2D

    present = sorted(set(np.unique(values).tolist()))
    handles = [
        Line2D([], [], marker="o", ls="", color=table[v][1], label=table[v][0])
        for v in present
        if v in table
    ]
    ax.legend(handles=handles, loc="upper right", fontsize=7, framealpha=0.85)


def _save(fig, path: Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp.png")
    fig.savefig(tmp, dpi=110, bbox_inches="tight")
    tmp.replace(path)
    return path


def side_view(
    path: Path,
    s: np.ndarray,
    z: np.ndarray,
    label: np.ndarray,
    ground: np.ndarray | None = None,
    obstacle: np.ndarray | None = None,
    title: str = "",
    sensor_z: float | None = None,
    s_range: tuple[float, float] | None = (-1.0, 21.0),
) -> Path:
    """Side view of one vertical scan: points (s, z) coloured by class (and, if given, a second
    panel by obstacle type), with the ground polyline."""
    plt = _pyplot()
    panels = 2 if obstacle is not None else 1
    fig, axes = plt.subplots(panels, 1, figsize=(10, 2.4 * panels + 0.4), squeeze=False)
    for ax, values, table, name in zip(
        axes[:, 0],
        [label, obstacle],
        [CLASS_COLORS, OBSTACLE_COLORS],
        ["point class", "obstacle"],
        strict=True,
    ):
        if values is None:
            continue
        ax.scatter(s, z, c=colors_of(values, table), s=7, linewidths=0)
        if ground is not None and len(ground):
            ax.plot(ground[:, 0], ground[:, 1], "-", color="#3e2723", lw=0.9, label="surface")
        if sensor_z is not None:
            ax.plot([0.0], [sensor_z], marker="v", color="black", ms=6)
        ax.set_xlabel("s [m] (along the column)")
        ax.set_ylabel("z [m]")
        if s_range is not None:
            ax.set_xlim(*s_range)
            inside = (s >= s_range[0]) & (s <= s_range[1])
            if inside.any():
                lo, hi = float(z[inside].min()), float(z[inside].max())
                ax.set_ylim(min(lo, 0.0) - 0.3, max(hi, sensor_z or 0.0) + 0.5)
        ax.grid(alpha=0.3)
        ax.set_title(f"{title} - {name}" if title else name, fontsize=9)
        _legend(ax, values, table)
    fig.tight_layout()
    out = _save(fig, path)
    plt.close(fig)
    return out


def top_view(
    path: Path,
    xy: np.ndarray,
    values: np.ndarray,
    table: dict[int, tuple[str, str]] | None = None,
    title: str = "",
    extent: float | None = None,
) -> Path:
    """Top view of a cloud (x forward, y left), coloured by class or obstacle values."""
    plt = _pyplot()
    table = CLASS_COLORS if table is None else table
    fig, ax = plt.subplots(figsize=(7, 7))
    order = np.argsort(values, kind="stable")  # draw ground first, obstacles on top
    ax.scatter(xy[order, 1], xy[order, 0], c=colors_of(values[order], table), s=0.6, linewidths=0)
    ax.invert_xaxis()  # y to the left, as seen from above with x up
    ax.set_xlabel("y [m] (left)")
    ax.set_ylabel("x [m] (forward)")
    if extent is not None:
        ax.set_xlim(extent, -extent)
        ax.set_ylim(-extent, extent)
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.set_title(title, fontsize=9)
    _legend(ax, values, table)
    fig.tight_layout()
    out = _save(fig, path)
    plt.close(fig)
    return out


def scan_gallery(
    path: Path,
    panels: list[tuple[str, np.ndarray, np.ndarray, np.ndarray, np.ndarray]],
    columns: int = 2,
    s_range: tuple[float, float] = (0.0, 14.0),
    sensor_z: float = 1.4,
) -> Path:
    """Several vertical scans side by side, coloured by obstacle type.

    panels: (title, s, z, obstacle, ground nodes) per scan.
    """
    plt = _pyplot()
    rows = (len(panels) + columns - 1) // columns
    fig, axes = plt.subplots(rows, columns, figsize=(6.2 * columns, 2.3 * rows), squeeze=False)
    for ax in axes.ravel()[len(panels) :]:
        ax.axis("off")
    for ax, (title, s, z, obstacle, ground) in zip(axes.ravel(), panels, strict=False):
        order = np.argsort(obstacle, kind="stable")
        ax.scatter(s[order], z[order], c=colors_of(obstacle[order], OBSTACLE_COLORS), s=6, lw=0)
        if len(ground):
            ax.plot(ground[:, 0], ground[:, 1], "-", color="#3e2723", lw=0.8)
        ax.plot([0.0], [sensor_z], marker="v", color="black", ms=5)
        ax.set_xlim(*s_range)
        ax.set_ylim(-1.2, 3.2)
        ax.set_title(title, fontsize=8)
        ax.grid(alpha=0.3)
        ax.tick_params(labelsize=7)
    from matplotlib.lines import Line2D

    present = np.unique(np.concatenate([p[3] for p in panels])).tolist()
    handles = [
        Line2D([], [], marker="o", ls="", color=OBSTACLE_COLORS[v][1], label=OBSTACLE_COLORS[v][0])
        for v in present
    ]
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=8, frameon=False)
    out = _save(fig, path)
    plt.close(fig)
    return out

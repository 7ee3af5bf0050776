"""Makes the explanatory figures of docs/ and the README: python docs/figures.py"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import undergrowth as ug
from undergrowth.synthetic import synthetic_scan
from undergrowth.viz.colors import CLASS_COLORS, colors_of
from undergrowth.viz.figures import _pyplot

OUT = Path(__file__).resolve().parent / "images"
DATA = Path(__file__).resolve().parents[2] / "shared" / "data"


def conventions() -> Path:
    """The in-plane frame of one column: s, z, gr_0, the surface and the class bands."""
    plt = _pyplot()
    cfg = ug.Config()
    scan = synthetic_scan("rock")
    res = ug.ScanAnalyzer(cfg).analyze_scan(scan.points, scan.sensor)
    fig, ax = plt.subplots(figsize=(10, 4.2))
    keep = scan.s < 11.0
    ax.scatter(scan.s[keep], scan.points[keep, 2], c=colors_of(res.label[keep], CLASS_COLORS), s=10)
    g = res.ground[res.ground[:, 0] < 11.0]
    ax.plot(g[:, 0], g[:, 1], "-", color="#3e2723", lw=1.0)
    s = np.linspace(-2.6, 11.0, 2)
    band = cfg.scan.ground_band
    for lo, hi, value in [
        (-0.6, -band, 2),
        (-band, band, 1),
        (band, cfg.vehicle.ground_clearance, 3),
        (cfg.vehicle.ground_clearance, cfg.vehicle.height, 4),
        (cfg.vehicle.height, 2.6, 5),
    ]:
        ax.fill_between(s, lo, hi, color=CLASS_COLORS[value][1], alpha=0.12, lw=0)
        ax.text(10.9, 0.5 * (lo + hi), CLASS_COLORS[value][0], ha="right", va="center", fontsize=8)
    # the vehicle: footprint from x = -2.0 to 0.4, sensor at x = 0.5 (s = x - 0.5)
    rear = cfg.vehicle.front_x - cfg.vehicle.length - cfg.mount.x
    front = cfg.vehicle.front_x - cfg.mount.x
    ax.add_patch(plt.Rectangle((rear, 0.3), front - rear, 1.2, fc="#cfd8dc", ec="#455a64", lw=1))
    for wx in (rear + 0.4, -cfg.mount.x):
        ax.add_patch(plt.Circle((wx, 0.4), 0.4, fc="#546e7a", ec="none"))
    ax.plot([0, 0], [0, cfg.mount.z], ":", color="black", lw=0.8)
    ax.plot([0.0], [cfg.mount.z], "v", color="black", ms=8)
    ax.annotate(
        "sensor", (0.0, cfg.mount.z), (0.4, 2.3), fontsize=8, arrowprops={"arrowstyle": "-"}
    )
    ax.plot([front], [0.0], "D", color="#d84315", ms=6)
    ax.annotate(
        "gr_0 (front edge of the footprint)",
        (front, 0.0),
        (-2.4, -0.45),
        fontsize=8,
        arrowprops={"arrowstyle": "-"},
    )
    ax.annotate("", (3.0, -0.25), (0.0, -0.25), arrowprops={"arrowstyle": "->"})
    ax.text(1.5, -0.22, "s", fontsize=9, ha="center", va="bottom")
    ax.text(5.25, 0.75, "0.6 m rock", fontsize=8, ha="center")
    ax.set_xlim(-2.7, 11.0)
    ax.set_ylim(-0.6, 2.6)
    ax.set_aspect("equal")
    ax.set_xlabel("s [m]: horizontal distance from the sensor's foot along the column")
    ax.set_ylabel("z [m] over the wheel contact plane")
    ax.set_title(
        "One column in its own plane: classes by height over the load-bearing surface", fontsize=9
    )
    fig.tight_layout()
    OUT.mkdir(parents=True, exist_ok=True)
    path = OUT / "conventions.png"
    fig.savefig(path, dpi=100, bbox_inches="tight")
    plt.close(fig)
    return path


def kitti_obstacles() -> Path | None:
    """Top view of SemanticKITTI 00/000000 by obstacle type (needs ../shared/data)."""
    from undergrowth.io.kitti import read_bin
    from undergrowth.viz.colors import OBSTACLE_COLORS
    from undergrowth.viz.figures import top_view

    scan = DATA / "semantickitti/sequences/00/velodyne/000000.bin"
    if not scan.exists():
        print(f"{scan} not found; skipped")
        return None
    raw = read_bin(scan)
    cfg = ug.Config()
    cfg.mount.z = 1.73
    sensor = np.array([cfg.mount.x, cfg.mount.y, cfg.mount.z])
    res = ug.ScanAnalyzer(cfg).analyze_cloud(raw[:, :3].astype(np.float64) + sensor, sensor)
    return top_view(
        OUT / "kitti_000000_obstacles.png",
        raw[:, :2],
        res.obstacle,
        OBSTACLE_COLORS,
        title="SemanticKITTI 00/000000: obstacle types",
        extent=22,
    )


if __name__ == "__main__":
    print(conventions())
    print(kitti_obstacles())

"""The demo: the built-in synthetic scans, RAVON driving to the border of a forest in the
simulator (the paper's Sec. VIII-A) with the map and the sector maps it builds on the way, and
RAVON driving the forest trail on its own, closed loop (Sec. VIII-B, Fig. 11 and 12)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from undergrowth import Config, Obstacle, PointClass, ScanAnalyzer
from undergrowth.config import atomic_write_text
from undergrowth.synthetic import EXPECTED, MATERIALS, scan_names, synthetic_scan
from undergrowth.viz.figures import scan_gallery, side_view

GALLERY = ["rock", "grass", "tree", "branch", "ditch", "ledge"]


def _verdicts(scan, res) -> dict[str, dict[str, int]]:
    """Obstacle counts per material of the scene."""
    out = {}
    for i, m in enumerate(MATERIALS):
        sel = scan.material == i
        if sel.any():
            values, counts = np.unique(res.obstacle[sel], return_counts=True)
            out[m] = {Obstacle(v).name: int(c) for v, c in zip(values, counts, strict=True)}
    return out


def _found(name: str, verdicts: dict[str, dict[str, int]]) -> bool:
    """True if every expected (material, obstacle) is that material's most common obstacle
    among its judged points (NONE counts only where NONE is expected)."""
    for material, wanted in EXPECTED.get(name, []):
        counts = dict(verdicts.get(material, {}))
        if wanted != "NONE":
            counts.pop("NONE", None)
        if not counts or max(counts, key=counts.get) != wanted:
            return False
    return True


def forest_edge_drive(output: Path, config: Config | None = None) -> dict:
    """Drives RAVON 9 m towards the forest in ``forest_edge`` with its panned LMS291; writes
    the paper's Fig. 9 (map) and Fig. 10 (sector maps) for it, the world seen from above and
    the truth map; returns a summary."""
    from undergrowth import sim
    from undergrowth.sim.figures import world_figure
    from undergrowth.simdrive import drive, map_agreement
    from undergrowth.viz.map_figures import map_figure, sector_figure

    world = sim.load_scenario("forest_edge", seed=0, config=config)
    pipe, log = drive(world, [[0.0, 0.0], [9.0, 0.0]], sensor="ravon_lms291_pan", speed=1.0)
    pose = log.poses[-1]
    cfg = pipe.config
    map_figure(output / "forest_edge_map.png", pipe.map, pose, log.path, vehicle=cfg.vehicle,
               title="forest_edge: the short-term memory after driving 9 m (Fig. 9)")  # fmt: skip
    sector_figure(output / "forest_edge_sensors.png", pipe.sensors, pipe.regions,
                  title="forest_edge: virtual sensors at the end of the drive (Fig. 10)",
                  vehicle=cfg.vehicle)  # fmt: skip
    truth = world.truth_map(resolution=cfg.map.field_size)
    world_figure(output / "forest_edge_world.png", world, truth, world.sensor_pose(pose),
                 title="forest_edge: truth classes and ground, from above")  # fmt: skip
    agreement = map_agreement(pipe, truth, pose[:2, 3], radius=12.0)
    return {
        "scenario": "forest_edge",
        "sensor": "ravon_lms291_pan",
        "scans": len(log.poses),
        "points": log.points,
        "distance_m": round(float(np.linalg.norm(log.path[-1] - log.path[0])), 2),
        "pipeline_ms_median": round(float(np.median(log.ms)), 3),
        "map_vs_truth_within_12m": agreement,
        "pictures": ["forest_edge_map.png", "forest_edge_sensors.png", "forest_edge_world.png"],
    }


#: Checkpoints of the forest trail drive [m along the trail] (paper Fig. 12): the start, the
#: bushes that squeeze the path, the end.
TRAIL_CHECKPOINTS = (1.0, 14.0, 34.5)


def _snapshot(label: str, perception, pose: np.ndarray, path: np.ndarray) -> dict:
    """What Fig. 12 needs of one checkpoint, copied (the map moves on)."""
    from types import SimpleNamespace

    grid = perception.pipe.map
    layers = {k: np.array(grid.layers[k]) for k in ("rating", "critical", "known")}
    return {
        "label": label,
        "grid": SimpleNamespace(layers=layers, origin=grid.origin, resolution=grid.resolution),
        "pose": pose.copy(),
        "path": path,
        "sensors": perception.sensors,
        "regions": perception.pipe.regions,
    }


def forest_trail_drive(
    output: Path, config: Config | None = None, sensor: str = "ravon_lms291_pan",
    max_time: float = 300.0,
) -> tuple[dict, Any]:  # fmt: skip
    """RAVON drives ``forest_trail`` closed loop with its panned LMS291 (paper Sec. VIII-B);
    writes the path over the terrain (Fig. 11, forest_trail_drive.png) and the map and front
    sector maps at three checkpoints (Fig. 12, forest_trail_checkpoints.png); returns the
    drive's summary and the DriveResult."""
    from undergrowth import control, sim
    from undergrowth.viz.drive_figures import checkpoint_figure, drive_figure

    world = sim.load_scenario("forest_trail", seed=0, config=config)
    snaps: list[dict] = []
    trail: list[np.ndarray] = []

    def on_checkpoint(k: int, perception, pose: np.ndarray) -> None:
        label = f"checkpoint ({k + 1})"
        trail.append(pose[:2, 3].copy())
        snaps.append(_snapshot(label, perception, pose, np.array(trail)))

    res = control.drive(world, config, sensor=sensor, max_time=max_time,
                        checkpoints=list(TRAIL_CHECKPOINTS),
                        on_checkpoint=on_checkpoint)  # fmt: skip
    for snap in snaps:  # the path driven up to each checkpoint
        end = int(np.argmin(np.hypot(*(res.path - snap["pose"][:2, 3]).T)))
        snap["path"] = res.path[: end + 1]
    cfg = world.config
    drive_figure(output / "forest_trail_drive.png", world, res,
                 checkpoints=[s["pose"][:2, 3] for s in snaps])  # fmt: skip
    checkpoint_figure(output / "forest_trail_checkpoints.png", snaps, vehicle=cfg.vehicle,
                      title="forest_trail: map and front sector maps at the checkpoints "
                      "(Fig. 12)")  # fmt: skip
    summary = res.summary()
    summary["pictures"] = ["forest_trail_drive.png", "forest_trail_checkpoints.png"]
    return summary, res


def run_demo(
    output: Path, config: Config | None = None, closed_loop: bool = True, max_time: float = 300.0
) -> tuple[list[dict], dict, dict | None]:
    """Analyses every synthetic scan, drives to the forest edge and (closed_loop) drives the
    forest trail; returns the scan rows, the forest-edge summary and the trail's summary."""
    output = Path(output)
    output.mkdir(parents=True, exist_ok=True)
    for old in output.glob("scan_*.png"):
        old.unlink()
    analyzer = ScanAnalyzer(config)
    rows = []
    gallery = []
    for name in scan_names():
        scan = synthetic_scan(name, seed=0)
        res = analyzer.analyze_scan(scan.points, scan.sensor)
        z = scan.points[:, 2]
        title = f"{name}: {scan.description}"
        png = side_view(
            output / f"scan_{name}.png",
            scan.s,
            z,
            res.label,
            res.ground,
            res.obstacle,
            title,
            float(scan.sensor[2]),
        )
        if name in GALLERY:
            gallery.append((title, scan.s, z, res.obstacle, res.ground))
        verdicts = _verdicts(scan, res)
        rows.append(
            {
                "scan": name,
                "description": scan.description,
                "points": len(res),
                "classes": {c.name.lower(): int(np.sum(res.label == c)) for c in PointClass},
                "obstacles": verdicts,
                "expected": [f"{m}: {o}" for m, o in EXPECTED.get(name, [])],
                "found": _found(name, verdicts),
                "critical_points": int(res.critical.sum()),
                "ground_nodes": int(res.ground.shape[0]),
                "picture": png.name,
            }
        )
    gallery.sort(key=lambda g: GALLERY.index(g[0].split(":")[0]))
    scan_gallery(output / "gallery.png", gallery)
    drive_summary = forest_edge_drive(output, config)
    trail = forest_trail_drive(output, config, max_time=max_time)[0] if closed_loop else None
    atomic_write_text(
        output / "summary.json",
        json.dumps({"scans": rows, "drive": drive_summary, "closed_loop": trail}, indent=2) + "\n",
    )
    return rows, drive_summary, trail

"""``undergrowth run``: a recording in, per-frame labels, map pictures, timings and a summary out.

    results/<timestamp>/
        labels/<frame>.label    PointClass in the low 16 bits, Obstacle in the high 16
        map.png, sensors.png    the last frame's map (Fig. 9) and sector maps (Fig. 10)
        map_<frame>.png ...     snapshots every --snapshot-every frames
        timings.csv             ms per stage per frame
        config.yaml             the configuration used
        summary.json            what the summary table shows
        run.rrd / run.mcap      with --rerun / --mcap
    results/latest -> <timestamp>

The folder is written as <timestamp>.incomplete and renamed only when the run finishes, so a
folder without that suffix is always complete.
"""

from __future__ import annotations

import csv
import json
import logging
import os
import shutil
import statistics
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from undergrowth.config import Config, atomic_write_text
from undergrowth.pipeline import Pipeline

log = logging.getLogger(__name__)

#: The preset a loader's data usually comes from.
PRESET_OF_LOADER = {"kitti": "kitti", "semantickitti": "kitti", "rellis": "rellis"}


@dataclass
class RunSummary:
    output: Path
    loader: str
    frames: int = 0
    points: int = 0
    pose_source: str = "none"
    preset: str = ""
    ms: dict[str, float] = field(default_factory=dict)  # median per stage
    classes: dict[str, float] = field(default_factory=dict)  # share of points
    obstacles: dict[str, float] = field(default_factory=dict)
    critical_share: float = 0.0
    travelled: float = 0.0  # [m]
    seconds: float = 0.0

    def as_dict(self) -> dict[str, Any]:
        d = dict(self.__dict__)
        d["output"] = str(self.output)
        return d


def parse_frames(text: str | None, n: int) -> range:
    """'A:B' (Python slice syntax, either side may be empty) -> the frame indices."""
    if not text:
        return range(n)
    parts = text.split(":")
    if len(parts) != 2:
        raise ValueError(f"--frames: expected A:B (e.g. 0:10 or 5:), got {text!r}")
    try:
        a = int(parts[0]) if parts[0] else None
        b = int(parts[1]) if parts[1] else None
    except ValueError:
        raise ValueError(f"--frames: A and B must be integers, got {text!r}") from None
    r = range(n)[slice(a, b)]
    if len(r) == 0:
        raise ValueError(f"--frames {text}: selects no frame of {n}")
    return r


def choose_config(loader_name: str, config: Path | None, preset: str | None) -> tuple[Config, str]:
    if config is not None:
        return Config.from_yaml(config), str(config)
    name = preset or PRESET_OF_LOADER.get(loader_name, "ravon")
    return Config.preset(name), name


def _mount(cfg: Config) -> np.ndarray:
    m = cfg.mount
    r, p, y = np.radians([m.roll_deg, m.pitch_deg, m.yaw_deg])
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    t = np.eye(4)
    t[:3, :3] = [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
    t[:3, 3] = [m.x, m.y, m.z]
    return t


def _timestamp_dir(root: Path) -> Path:
    stamp = time.strftime("%Y-%m-%d_%H-%M-%S")
    out = root / stamp
    k = 1
    while out.exists() or out.with_name(out.name + ".incomplete").exists():
        out = root / f"{stamp}_{k}"
        k += 1
    return out


def _link_latest(root: Path, out: Path) -> None:
    latest = root / "latest"
    tmp = root / ".latest.tmp"
    if tmp.is_symlink() or tmp.exists():
        tmp.unlink()
    os.symlink(out.name, tmp)
    os.replace(tmp, latest)


def run(
    path: Path,
    dataloader: str | None = None,
    config: Path | None = None,
    preset: str | None = None,
    frames: str | None = None,
    output: Path = Path("results"),
    rerun: bool = False,
    mcap: bool = False,
    odometry: str = "auto",
    snapshot_every: int = 0,
    progress: Any = None,
) -> RunSummary:
    """Runs the pipeline over a recording; see the module docstring for what it writes."""
    from undergrowth import io
    from undergrowth.io.kitti import encode_labels, write_label
    from undergrowth.io.odometry import with_poses

    loader_name = dataloader or io.guess(path)
    loader = with_poses(io.open(path, dataloader=loader_name), method=odometry)
    indices = parse_frames(frames, len(loader))
    cfg, preset_name = choose_config(loader_name, config, preset)
    out = _timestamp_dir(Path(output))
    work = out.with_name(out.name + ".incomplete")
    (work / "labels").mkdir(parents=True)
    cfg.to_yaml(work / "config.yaml")
    summary = RunSummary(output=out, loader=loader_name, preset=preset_name)
    try:
        _process(loader, indices, cfg, work, summary, rerun, mcap, snapshot_every, progress,
                 encode_labels, write_label)  # fmt: skip
    except BaseException:
        log.error("run failed; partial output left in %s", work)
        raise
    atomic_write_text(work / "summary.json", json.dumps(summary.as_dict(), indent=2) + "\n")
    os.replace(work, out)
    _link_latest(Path(output), out)
    return summary


def _process(loader, indices, cfg, work, summary, rerun, mcap, snapshot_every, progress,
             encode_labels, write_label) -> None:  # fmt: skip
    from undergrowth.viz.map_figures import map_figure, sector_figure
    from undergrowth.viz.visualizer import NullVisualizer, open_visualizer

    pipe = Pipeline(cfg)
    mount = _mount(cfg)
    vehicle_from_sensor = np.linalg.inv(mount)
    viz = open_visualizer("rerun", work / "run.rrd") if rerun else NullVisualizer()
    mc = open_visualizer("mcap", work / "run.mcap") if mcap else None
    t_start = time.perf_counter()
    path_xy: list[np.ndarray] = []
    stages: dict[str, list[float]] = {}
    labels_count = np.zeros(6)
    obstacle_count = np.zeros(8)
    critical = 0
    pose = np.eye(4)
    with open(work / "timings.csv", "w", newline="") as timings:
        writer = csv.writer(timings)
        writer.writerow(["frame", "points", "transform", "analysis", "map", "sensors", "total"])
        for k, i in enumerate(indices):
            frame = loader[i]
            sensor_pose = frame.pose if frame.pose is not None else np.eye(4)
            pose = sensor_pose @ vehicle_from_sensor  # world_T_vehicle
            res = pipe.process(frame.points, pose, column=frame.column, stamp=frame.stamp)
            name = frame.name or f"{i:06d}"
            write_label(work / "labels" / f"{name}.label", encode_labels(res.label, res.obstacle))
            writer.writerow([name, len(res)] + [f"{res.timing[s]:.3f}" for s in
                            ("transform", "analysis", "map", "sensors", "total")])  # fmt: skip
            for s, v in res.timing.items():
                stages.setdefault(s, []).append(v)
            labels_count += np.bincount(res.label, minlength=6)[:6]
            obstacle_count += np.bincount(res.obstacle, minlength=8)[:8]
            critical += int(res.critical.sum())
            summary.points += len(res)
            summary.pose_source = frame.pose_source
            path_xy.append(pose[:2, 3].copy())
            for v in (viz, mc):
                if v is not None:
                    v.log_frame(frame.stamp, frame.points, res.obstacle, pose=sensor_pose)
                    v.log_pose(frame.stamp, sensor_pose)
            if snapshot_every and k % snapshot_every == 0:
                map_figure(work / f"map_{name}.png", pipe.map, pose, np.array(path_xy),
                           vehicle=cfg.vehicle)  # fmt: skip
            if progress is not None:
                progress(k + 1, len(indices))
    layers = pipe.map.layers
    for v in (viz, mc):
        if v is not None:
            v.log_map(0.0, {n: layers[n] for n in ("rating", "obstacle", "elevation")},
                      tuple(pipe.map.origin), pipe.map.resolution)  # fmt: skip
            v.close()
    xy = np.array(path_xy)
    map_figure(work / "map.png", pipe.map, pose, xy, title=f"map after {len(indices)} frames",
               vehicle=cfg.vehicle)  # fmt: skip
    sector_figure(work / "sensors.png", pipe.sensors, pipe.regions, vehicle=cfg.vehicle)
    summary.frames = len(indices)
    summary.ms = {s: statistics.median(v) for s, v in stages.items()}
    total = max(1, summary.points)
    from undergrowth import Obstacle, PointClass

    summary.classes = {c.name.lower(): float(labels_count[c]) / total for c in PointClass}
    summary.obstacles = {o.name.lower(): float(obstacle_count[o]) / total for o in Obstacle}
    summary.critical_share = critical / total
    summary.travelled = (
        float(np.sum(np.linalg.norm(np.diff(xy, axis=0), axis=1))) if len(xy) > 1 else 0.0
    )
    summary.seconds = time.perf_counter() - t_start


def remove_incomplete(root: Path) -> list[Path]:
    """Deletes folders of runs that did not finish; returns them."""
    gone = [p for p in Path(root).glob("*.incomplete") if p.is_dir()]
    for p in gone:
        shutil.rmtree(p)
    return gone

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
    """'A:B' or 'A:B:STEP' (Python slice syntax, any part may be empty) -> the frame indices."""
    if not text:
        return range(n)
    parts = text.split(":")
    if len(parts) not in (2, 3):
        raise ValueError(
            f"--frames: expected A:B or A:B:STEP (e.g. 0:10, 5: or ::10), got {text!r}"
        )
    try:
        a, b, *step = (int(p) if p else None for p in parts)
    except ValueError:
        raise ValueError(f"--frames: A, B and STEP must be integers, got {text!r}") from None
    if step and step[0] is not None and step[0] <= 0:
        raise ValueError(f"--frames: STEP must be positive, got {text!r}")
    r = range(n)[slice(a, b, step[0] if step else None)]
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


def _timestamp_dir(root: Path, prefix: str = "") -> Path:
    stamp = prefix + time.strftime("%Y-%m-%d_%H-%M-%S")
    out = root / stamp
    k = 1
    while out.exists() or out.with_name(out.name + ".incomplete").exists():
        out = root / f"{stamp}_{k}"
        k += 1
    return out


def _link_latest(root: Path, out: Path, name: str = "latest") -> None:
    latest = root / name
    tmp = root / f".{name}.tmp"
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


@dataclass(frozen=True)
class RunJob:
    """One recording of a ``run_many`` batch (picklable: a process's or a Ray task's)."""

    path: Path
    output: Path
    dataloader: str | None = None
    config: Path | None = None
    preset: str | None = None
    frames: str | None = None
    rerun: bool = False
    mcap: bool = False
    odometry: str = "auto"
    snapshot_every: int = 0


def run_job(job: RunJob) -> RunSummary:
    return run(job.path, job.dataloader, job.config, job.preset, job.frames, job.output,
               job.rerun, job.mcap, job.odometry, job.snapshot_every)  # fmt: skip


def _names(paths: list[Path]) -> list[str]:
    """A distinct folder name per recording: its name, or its parent's for 'velodyne'."""
    names, seen = [], {}
    for p in paths:
        p = Path(p)
        base = p.parent.name if p.name in ("velodyne", "") else p.stem
        k = seen.get(base, 0)
        seen[base] = k + 1
        names.append(base if k == 0 else f"{base}_{k}")
    return names


def run_many(paths: list[Path], output: Path = Path("results"), workers: int = 1,
             ray: str | None = None, **options: Any) -> list[RunSummary]:  # fmt: skip
    """``run`` over several recordings, one task each (serially, on ``workers`` processes or
    on Ray): recording NAME goes to ``output/NAME/<timestamp>/`` (``output/NAME/latest``), and
    ``output/batch_<timestamp>.json`` gathers the summaries. One recording: just ``run``."""
    from undergrowth.parallel import map_tasks

    paths = [Path(p) for p in paths]
    if not paths:
        raise ValueError("run: no recording given")
    missing = [str(p) for p in paths if not p.exists()]
    if missing:
        raise ValueError(f"no such recording: {', '.join(missing)}")
    root = Path(output)
    if len(paths) == 1:
        jobs = [RunJob(paths[0], root, **options)]
    else:
        jobs = [RunJob(p, root / n, **options) for p, n in zip(paths, _names(paths), strict=True)]
    summaries = map_tasks(run_job, jobs, workers=workers, ray=ray)
    if len(paths) > 1:
        batch = _timestamp_dir(root, prefix="batch_").with_suffix(".json")
        rows = [{"recording": str(j.path), **s.as_dict()} for j, s in zip(jobs, summaries,
                strict=True)]  # fmt: skip
        atomic_write_text(batch, json.dumps(rows, indent=2) + "\n")
    return summaries

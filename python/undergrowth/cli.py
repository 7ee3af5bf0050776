"""The ``undergrowth`` command line.

undergrowth --version
undergrowth dump-config [--config FILE] [--output FILE]
undergrowth analyze SCAN.bin --sensor-height 1.73 [--output DIR]
undergrowth demo [--output DIR]
undergrowth run RECORDING... [--workers N | --ray local]
undergrowth eval DATASET_OR_SCENARIO... [--timing] [--workers N | --ray local]
undergrowth sim SCENARIO --sensor NAME
undergrowth sim-eval --courses N --seed S [--sensor NAME] [--json FILE]
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
import typer
from rich.console import Console
from rich.table import Table

from undergrowth import __version__

app = typer.Typer(
    name="undergrowth",
    help="LiDAR obstacle detection for ground robots in vegetated off-road terrain.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
console = Console()
err_console = Console(stderr=True)
log = logging.getLogger("undergrowth")


def _version(value: bool) -> None:
    if value:
        from undergrowth import _core

        console.print(f"undergrowth {__version__} (core extension {_core.__file__})")
        raise typer.Exit()


@app.callback()
def main(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version and exit."
    ),
    verbose: bool = typer.Option(False, "--verbose", "-v", help="Log progress."),
) -> None:
    logging.basicConfig(level=logging.INFO if verbose else logging.WARNING, format="%(message)s")


def _fail(message: str, code: int = 2) -> None:
    err_console.print(f"[bold red]error:[/] {message}", highlight=False, soft_wrap=True)
    raise typer.Exit(code)


def _load_config(path: Path | None):
    from undergrowth.config import Config, ConfigError

    try:
        return Config.from_yaml(path) if path is not None else Config()
    except ConfigError as e:
        _fail(str(e))


@app.command("dump-config")
def dump_config(
    config: Path | None = typer.Option(None, "--config", "-c", help="Start from this YAML."),
    output: Path | None = typer.Option(None, "--output", "-o", help="Write here, not stdout."),
) -> None:
    """Print every parameter with its default (RAVON), unit and meaning, as YAML."""
    cfg = _load_config(config)
    if output is None:
        typer.echo(cfg.to_yaml_text(), nl=False)
    else:
        cfg.to_yaml(output)
        console.print(f"wrote {output}")


@app.command()
def analyze(
    scan: Path = typer.Argument(..., help="A KITTI-format .bin scan (float32 x, y, z, i)."),
    sensor_height: float = typer.Option(
        ..., "--sensor-height", help="Sensor height over the ground [m]."
    ),
    config: Path | None = typer.Option(None, "--config", "-c", help="Configuration YAML."),
    output: Path = typer.Option(Path("results/analyze"), "--output", "-o", help="Output folder."),
    extent: float = typer.Option(25.0, help="Half width of the top view [m]."),
) -> None:
    """Analyse one scan: writes a SemanticKITTI .label of our classes and a top-view PNG.

    The scan is taken as level (no roll or pitch) with the sensor at --sensor-height over the
    wheel contact plane, at the mount's x and y. Each .label entry holds the PointClass in its
    low 16 bits and the obstacle type in the high 16.
    """
    from undergrowth import ScanAnalyzer
    from undergrowth.io.kitti import KittiFormatError, encode_labels, read_bin, write_label
    from undergrowth.viz.colors import CLASS_COLORS
    from undergrowth.viz.figures import top_view

    if not np.isfinite(sensor_height) or sensor_height <= 0.0:
        _fail(f"--sensor-height: must be a positive number of metres, got {sensor_height}")
    cfg = _load_config(config)
    cfg.mount.z = sensor_height
    try:
        raw = read_bin(scan)
    except KittiFormatError as e:
        _fail(str(e))
    sensor = np.array([cfg.mount.x, cfg.mount.y, cfg.mount.z])
    points = raw[:, :3].astype(np.float64) + sensor
    res = ScanAnalyzer(cfg).analyze_cloud(points, sensor)
    stem = scan.stem
    label_path = write_label(output / f"{stem}.label", encode_labels(res.label, res.obstacle))
    png = top_view(
        output / f"{stem}_top.png",
        points[:, :2] - sensor[:2],
        res.label,
        CLASS_COLORS,
        title=f"{scan.name}: point classes",
        extent=extent,
    )
    table = Table(title=f"{scan.name}: {len(res)} points")
    table.add_column("class")
    table.add_column("points", justify="right")
    table.add_column("share", justify="right")
    for value, (name, _) in CLASS_COLORS.items():
        count = int(np.sum(res.label == value))
        table.add_row(name, str(count), f"{100.0 * count / max(1, len(res)):.1f} %")
    console.print(table)
    console.print(f"wrote {label_path} and {png}")


@app.command()
def run(
    paths: list[Path] = typer.Argument(
        ..., help="Recordings: KITTI sequences, RELLIS folders, PCD/PLY folders, ROS 1/2 bags."
    ),
    dataloader: str | None = typer.Option(
        None, "--dataloader", "-d", help="Loader name (default: guessed from the path)."
    ),
    config: Path | None = typer.Option(None, "--config", "-c", help="Configuration YAML."),
    preset: str | None = typer.Option(
        None, "--preset", help="ravon, kitti or rellis (default: from the loader)."
    ),
    frames: str | None = typer.Option(None, "--frames", help="Frames A:B[:STEP] (a slice)."),
    output: Path = typer.Option(Path("results"), "--output", "-o", help="Results folder."),
    rerun_out: bool = typer.Option(False, "--rerun", help="Also write a Rerun recording."),
    mcap_out: bool = typer.Option(False, "--mcap", help="Also write an MCAP file (Foxglove)."),
    odometry: str = typer.Option(
        "auto", "--odometry", help="Poses: auto (dataset, else KISS-ICP), dataset, kiss-icp, none."
    ),
    snapshot_every: int = typer.Option(
        0, "--snapshot-every", help="Also write a map picture every N frames."
    ),
    workers: int = typer.Option(1, "--workers", "-j", help="Local processes, one per recording."),
    ray: str | None = typer.Option(
        None, "--ray", help="Run on Ray: 'local' (start one), 'auto' or a cluster address."
    ),
) -> None:
    """Run the whole pipeline over recordings: labels, map pictures, timings, summary."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeRemainingColumn

    from undergrowth.config import ConfigError
    from undergrowth.io import DataError
    from undergrowth.run import run as run_job
    from undergrowth.run import run_many

    options = dict(dataloader=dataloader, config=config, preset=preset, frames=frames,
                   rerun=rerun_out, mcap=mcap_out, odometry=odometry,
                   snapshot_every=snapshot_every)  # fmt: skip
    if workers < 1:
        _fail(f"--workers: must be 1 or more, got {workers}")
    if snapshot_every < 0:
        _fail(f"--snapshot-every: must be 0 (none) or more, got {snapshot_every}")
    try:
        if len(paths) > 1 or ray:
            with console.status(f"running {len(paths)} recording(s)"):
                summaries = run_many(paths, output, workers=workers, ray=ray, **options)
        else:
            path = paths[0]
            with Progress("[progress.description]{task.description}", BarColumn(),
                          MofNCompleteColumn(), TimeRemainingColumn(), console=err_console,
                          transient=True) as bar:  # fmt: skip
                task = bar.add_task(f"{path.name}", total=None)

                def step(done: int, total: int) -> None:
                    bar.update(task, completed=done, total=total)

                summary = run_job(path, dataloader, config, preset, frames, output, rerun_out,
                                  mcap_out, odometry, snapshot_every, step)  # fmt: skip
                summaries = [summary]
    except (DataError, ConfigError, ValueError, ImportError, OSError) as e:
        _fail(str(e))
    if len(summaries) > 1:
        table = Table(title=f"undergrowth run: {len(summaries)} recordings")
        for col in ("recording", "frames", "points", "travelled", "total ms", "critical", "out"):
            table.add_column(col)
        for p, s in zip(paths, summaries, strict=True):
            table.add_row(str(p), str(s.frames), f"{s.points:,}", f"{s.travelled:.1f} m",
                          f"{s.ms.get('total', float('nan')):.1f}",
                          f"{100 * s.critical_share:.1f} %", str(s.output))  # fmt: skip
        console.print(table)
        return
    summary = summaries[0]
    table = Table(title=f"undergrowth run: {paths[0]} ({summary.loader}, preset {summary.preset})")
    table.add_column("")
    table.add_column("", justify="right")
    table.add_row("frames", str(summary.frames))
    table.add_row("points", f"{summary.points:,}")
    table.add_row("poses from", summary.pose_source)
    table.add_row("travelled", f"{summary.travelled:.1f} m")
    for stage, ms in summary.ms.items():
        table.add_row(f"{stage} (median)", f"{ms:.1f} ms")
    for name, share in summary.obstacles.items():
        if share > 0:
            table.add_row(f"obstacle {name}", f"{100 * share:.1f} %")
    table.add_row("critical points", f"{100 * summary.critical_share:.1f} %")
    console.print(table)
    console.print(f"wrote {summary.output}/ (and {output}/latest)")


@app.command("eval")
def eval_command(
    datasets: list[str] = typer.Argument(
        ..., help="Labelled recordings (SemanticKITTI, RELLIS-3D folders) or scenario names."
    ),
    dataloader: str | None = typer.Option(None, "--dataloader", "-d", help="Loader name."),
    frames: str | None = typer.Option(None, "--frames", help="Frames A:B of each source."),
    preset: str | None = typer.Option(None, "--preset", help="ravon, kitti or rellis."),
    config: Path | None = typer.Option(None, "--config", "-c", help="Configuration YAML."),
    systems: str = typer.Option(
        "undergrowth,patchworkpp,linefit,naive", "--systems", help="Comma-separated systems."
    ),
    max_range: float | None = typer.Option(
        None, "--range", help="Score points within this range [m] (default: scan.max_range)."
    ),
    near: float = typer.Option(15.0, "--near", help="Obstacle scores within this range [m]."),
    sensor: str = typer.Option("hdl64", "--sensor", help="Simulated sensor for scenarios."),
    seed: int = typer.Option(0, "--seed", help="Scenario seed."),
    speed: float = typer.Option(1.0, "--speed", help="Simulated drive speed [m/s]."),
    workers: int = typer.Option(1, "--workers", "-j", help="Local processes, one per source."),
    ray: str | None = typer.Option(
        None, "--ray", help="Run on Ray: 'local' (start one), 'auto' or a cluster address."
    ),
    timing: bool = typer.Option(
        False, "--timing", help="Also time each system alone in its own process (and memory)."
    ),
    timing_frames: int = typer.Option(10, "--timing-frames", help="Frames for --timing."),
    output: Path = typer.Option(Path("results"), "--output", "-o", help="Results folder."),
) -> None:
    """Score undergrowth, Patchwork++ and a naive grid on labelled data and simulated drives."""
    import sys

    from undergrowth.config import ConfigError
    from undergrowth.eval import evaluate, source_spec
    from undergrowth.eval.report import build_report, markdown, write_report
    from undergrowth.eval.systems import SYSTEMS, available
    from undergrowth.io import DataError

    names = tuple(s.strip() for s in systems.split(",") if s.strip())
    bad = [n for n in names if n not in SYSTEMS]
    if bad or not names:
        _fail(f"--systems: unknown {', '.join(bad) or '(none)'}; choose from {', '.join(SYSTEMS)}")
    names, hints = available(names)
    for hint in hints:
        err_console.print(hint)
    try:
        specs = [source_spec(d, dataloader=dataloader, frames=frames, preset=preset,
                             config=str(config) if config else None, systems=names,
                             max_range=max_range, near=near, sensor=sensor, seed=seed,
                             speed=speed) for d in datasets]  # fmt: skip
        with console.status(f"evaluating {len(specs)} source(s)"):
            results = evaluate(specs, workers=workers, ray=ray)
        iso = None
        if timing:
            from undergrowth.eval.timing import ISOLATED, measure_all

            wanted = [s for s in ISOLATED if s in ("analysis", "pipeline") or s in names]
            with console.status("timing each system alone"):
                iso = measure_all(specs[0], wanted, frames=timing_frames)
        rep = build_report(results, command="undergrowth " + " ".join(sys.argv[1:]),
                           workers=workers, ray=ray, extra_timing=iso)  # fmt: skip
        out = write_report(rep, results, output)
    except (DataError, ConfigError, ValueError, ImportError, OSError) as e:
        _fail(str(e))
    console.print(markdown(rep), soft_wrap=True, highlight=False, markup=False)
    console.print(f"wrote {out}/report.md, report.json, per_frame.csv", soft_wrap=True)


def _register_sim() -> None:
    from undergrowth.sim.cli import sim as sim_cli

    app.command("sim")(sim_cli)


_register_sim()


@app.command()
def demo(
    output: Path = typer.Option(Path("results/demo"), "--output", "-o", help="Output folder."),
    config: Path | None = typer.Option(None, "--config", "-c", help="Configuration YAML."),
    closed_loop: bool = typer.Option(
        True, "--closed-loop/--no-closed-loop", help="Drive the forest trail closed loop."
    ),
    max_time: float = typer.Option(300.0, "--max-time", help="[s] simulated time for the trail."),
) -> None:
    """Run the analyzer on the built-in scenes, drive to the forest edge and drive the forest
    trail closed loop; write pictures and a summary."""
    from undergrowth.demo import run_demo

    cfg = _load_config(config)
    rows, drive, trail = run_demo(output, cfg, closed_loop=closed_loop, max_time=max_time)
    table = Table(title="undergrowth demo: built-in vertical scans of RAVON's LMS291")
    for col in ("scan", "points", "expected", "found", "critical", "picture"):
        table.add_column(col, justify="right" if col in ("points", "critical") else "left")
    for r in rows:
        mark = "[green]yes[/]" if r["found"] else "[red]no[/]"
        table.add_row(
            r["scan"],
            str(r["points"]),
            ", ".join(r["expected"]),
            mark,
            str(r["critical_points"]),
            r["picture"],
        )
    console.print(table)
    a = drive["map_vs_truth_within_12m"]
    console.print(
        f"[bold]forest_edge[/]: {drive['scans']} vertical scans over {drive['distance_m']} m, "
        f"{drive['pipeline_ms_median']:.2f} ms per scan (median); map vs truth within 12 m: "
        f"critical recall {a['critical_recall']:.2f}, false critical {a['false_critical']:.3f}"
    )
    if trail is not None:
        console.print(_drive_table(trail, "forest_trail closed loop (paper Sec. VIII-B)"))
    console.print(
        f"pictures (gallery.png, scan_*.png, forest_edge_*.png, forest_trail_*.png) and "
        f"summary.json in {output}/"
    )


def _map_eval(courses: int, seed: int, sensor: str, json_out: Path | None, workers: int,
              systems: str, param: list[str]) -> None:  # fmt: skip
    """sim-eval --open-loop: our map along the courses' trails."""
    import json
    import os

    from undergrowth.config import atomic_write_text
    from undergrowth.control.evaluate import map_eval
    from undergrowth.control.map_scores import GROUND_BANDS

    if param:
        _fail("--open-loop: no behaviours drive, so --param does not apply")
    if systems not in ("ours", "ours,naive,ground_only"):
        _fail("--open-loop scores our map only; leave --systems out or give 'ours'")
    try:
        rep = map_eval(courses, seed, sensor, workers or os.cpu_count() or 1)
    except ValueError as e:
        _fail(str(e))
    r = rep["summary"]
    table = Table(title=f"undergrowth sim-eval --open-loop: {courses} trails, seed {seed}, "
                        f"{sensor}")  # fmt: skip
    for col in ("courses", "snapshots", "false critical [field-s]", "by type",
                "found truth-critical [cell-s]"):  # fmt: skip
        table.add_column(col, justify="right")
    kinds = ", ".join(f"{k.lower()} {v}" for k, v in r["false_by_type"].items()) or "-"
    rate = "-" if r["found_rate"] is None else f"{100 * r['found_rate']:.1f} %"
    table.add_row(str(r["courses"]), str(r["snapshots"]), str(r["false"]), kinds,
                  f"{r['found']} of {r['truth']} ({rate})")  # fmt: skip
    console.print(table)
    err = rep["settings"]["ground_error"]
    ground = Table(title="our ground against the truth's, by the truth's vegetation height")
    for col in ("vegetation", "fields [field-s]", "mean |error|", f"> {err:g} m high",
                f"> {err:g} m low"):  # fmt: skip
        ground.add_column(col, justify="right")
    bands = {name: (lo, hi) for name, lo, hi in GROUND_BANDS}
    for band, g in r["ground"].items():
        lo, hi = bands[band]
        what = f"{band} ({lo:g}-{hi:g} m)" if np.isfinite(hi) else f"{band} (>= {lo:g} m)"
        high, low = f"{100 * g['high_share']:.1f} %", f"{100 * g['low_share']:.1f} %"
        ground.add_row(what, str(g["fields"]), f"{g['mean_abs_m']:.3f} m", high, low)
    console.print(ground)
    if json_out is not None:
        atomic_write_text(json_out, json.dumps(rep, indent=2) + "\n")


@app.command("sim-eval")
def sim_eval_command(
    courses: int = typer.Option(20, "--courses", "-n", help="Random courses to drive."),
    seed: int = typer.Option(0, "--seed", "-s", help="Seed of the courses."),
    sensor: str = typer.Option("ravon_lms291_pan", "--sensor", help="Simulated sensor model."),
    json_out: Path | None = typer.Option(None, "--json", help="Write per-course results here."),
    systems: str = typer.Option("ours,naive,ground_only", "--systems", help="Comma-separated."),
    max_time: float = typer.Option(120.0, "--max-time", help="[s] simulated time per course."),
    workers: int = typer.Option(0, "--workers", "-w", help="Processes (0: one per CPU)."),
    param: list[str] = typer.Option(
        [],
        "--param",
        "-p",
        help="NAME=VALUE: a control.ControlParams field, e.g. replan_period=1 (the route); "
        "repeatable.",
    ),  # fmt: skip
    open_loop: bool = typer.Option(
        False,
        "--open-loop",
        help="Score our map along each course's trail instead, driven open loop at 1 m/s: "
        "false critical field-seconds near the trail and found truth-critical cell-seconds "
        "ahead (control.map_scores).",
    ),  # fmt: skip
) -> None:
    """Closed-loop drives over random courses of mixed difficulty: our system against a naive
    height-threshold grid and a ground-only map, all driven by the same behaviours (add
    'truth' to --systems for the upper bound: the simulator's own map)."""
    import json
    import os

    from undergrowth.config import atomic_write_text
    from undergrowth.control.evaluate import sim_eval

    if open_loop:
        _map_eval(courses, seed, sensor, json_out, workers, systems, param)
        return
    names = tuple(s.strip() for s in systems.split(",") if s.strip())
    overrides = {}
    for item in param:
        name, eq, value = item.partition("=")
        if not eq or not name.strip():
            _fail(f"--param: need NAME=VALUE, got '{item}'")
        overrides[name.strip()] = value.strip()
    partial = None if json_out is None else json_out.with_name(json_out.name + ".partial.jsonl")

    def done(row: dict) -> None:  # progress, and a record that survives an interrupted run
        log.info("%s", row)
        if partial is not None:
            with partial.open("a", encoding="utf-8") as f:
                f.write(json.dumps(row) + "\n")

    if partial is not None:
        partial.parent.mkdir(parents=True, exist_ok=True)
        partial.unlink(missing_ok=True)
    try:
        rep = sim_eval(courses, seed, sensor, names, max_time, workers or os.cpu_count() or 1,
                       on_result=done, params=overrides)  # fmt: skip
    except ValueError as e:
        _fail(str(e))
    table = Table(title=f"undergrowth sim-eval: {courses} random courses, seed {seed}, {sensor}")
    for col in ("system", "success", "reached", "collisions", "stalled", "mean time [s]",
                "mean speed [m/s]", "contacts", "back-offs"):  # fmt: skip
        table.add_column(col, justify="left" if col == "system" else "right")
    for name, r in rep["summary"].items():
        table.add_row(name, f"{100 * r['success_rate']:.0f}%", f"{100 * r['reached_rate']:.0f}%",
                      f"{r['collisions']} ({r['courses_with_collision']} courses)",
                      str(r["stalled"]), str(r["mean_time_s"]), str(r["mean_speed_mps"]),
                      str(r["tactile_contacts"]), str(r["back_offs"]))  # fmt: skip
    console.print(table)
    rows = rep["courses"]
    if rows:
        narrow = min(rows, key=lambda r: r["passage_m"])
        console.print(f"narrowest passage (truth map, start to goal): {narrow['passage_m']} m "
                      f"from critical cells (course {narrow['course_seed']}), "
                      f"{min(r['passage_tactile_m'] for r in rows)} m from tactile ones too; "
                      "half the robot's width is needed")  # fmt: skip
    if json_out is not None:
        atomic_write_text(json_out, json.dumps(rep, indent=2) + "\n")
        partial.unlink(missing_ok=True)
        console.print(f"wrote {json_out}")


def _drive_table(s: dict, title: str) -> Table:
    table = Table(title=title)
    for col in ("time [s]", "mean speed [m/s]", "creep [s]", "contacts", "back-offs",
                "collisions", "reached"):  # fmt: skip
        table.add_column(col, justify="right")
    reached = "[green]yes[/]" if s["reached"] else f"[red]no[/] ({s['ended']})"
    table.add_row(str(s["time_s"]), str(s["mean_speed_mps"]), str(s["creep_time_s"]),
                  str(s["tactile_contacts"]), str(s["back_offs"]),
                  str(s["collisions"]) if s["collisions"] == 0 else f"[red]{s['collisions']}[/]",
                  reached)  # fmt: skip
    return table


if __name__ == "__main__":
    app()

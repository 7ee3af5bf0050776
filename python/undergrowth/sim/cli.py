"""``undergrowth sim SCENARIO --sensor NAME``: a labelled scan, its truth map and pictures.

The lead CLI registers :func:`sim` (typer); :func:`sim_command` does the work and can be
called from Python. Heavy imports happen inside, so the CLI starts quickly.
"""

from __future__ import annotations

from pathlib import Path

import typer

__all__ = ["app", "sim", "sim_command"]


def sim_command(
    scenario: str,
    sensor: str = "ravon_lms291_pan",
    output: Path = Path("results/sim"),
    seed: int = 0,
    pose: tuple[float, float, float] | None = None,
    t: float = 0.0,
    difficulty: float | None = None,
    kitti: bool = True,
) -> dict[str, Path]:
    """Scans a scenario and writes into output:

    - ``<world>_<sensor>.npz``: the labelled scan (``export.load_scan`` reads it);
    - ``<world>_truth.npz``: the truth map at 0.2 m (``export.load_truth``);
    - ``<world>_world.png`` and ``<world>_<sensor>_scan.png``: the pictures;
    - with kitti, ``<world>_<sensor>.bin`` and ``.label`` (truth in the low 16 bits).

    pose: the vehicle's (x [m], y [m], yaw [deg]) on the terrain; default the scenario's
    start. The sensor sits on the configured mount (RAVON: 0.5, 0, 1.4 m). A panned sensor
    gives one full pan cycle of vertical scans from t [s]; a spinning one its frame at t.
    Returns the written paths by kind. Raises ScenarioError or ValueError on bad input.
    """
    from undergrowth.sim import export, figures
    from undergrowth.sim.scenario import load_scenario
    from undergrowth.sim.sensor_models import sensor as get_sensor

    world = load_scenario(scenario, seed=seed, difficulty=difficulty)
    model = get_sensor(sensor)
    vehicle = world.start if pose is None else world.vehicle_pose(*pose)
    mount = world.sensor_pose(vehicle)
    scan = world.sweep(model, mount, t0=t) if model.panned else world.scan(model, mount, t)
    truth = world.truth_map(resolution=0.2)
    output = Path(output)
    stem = f"{world.name}_{model.name}"
    paths = {
        "scan": export.save_scan(output / f"{stem}.npz", scan),
        "truth": export.save_truth(output / f"{world.name}_truth.npz", truth),
        "world_png": figures.world_figure(output / f"{world.name}_world.png", world, truth, mount),
        "scan_png": figures.scan_figure(output / f"{stem}_scan.png", world, scan),
    }
    if kitti:
        paths["bin"], paths["label"] = export.save_kitti(output / stem, scan, world.reflectivity)
    return paths


def sim(
    scenario: str = typer.Argument(
        ..., help="Built-in name (forest_edge, forest_trail, ...), random[:D] or a .yaml file."
    ),
    sensor: str = typer.Option(
        "ravon_lms291_pan",
        "--sensor",
        "-s",
        help="ravon_lms291_pan, vlp16, hdl64, os1_64 or os1_128.",
    ),
    seed: int = typer.Option(0, "--seed", help="Seed of the world and of the beams."),
    output: Path = typer.Option(Path("results/sim"), "--output", "-o", help="Output folder."),
    x: float | None = typer.Option(None, "--x", help="Vehicle x in metres (default: the start)."),
    y: float | None = typer.Option(None, "--y", help="Vehicle y in metres (default: the start)."),
    yaw: float = typer.Option(0.0, "--yaw", help="Vehicle heading in degrees, with --x and --y."),
    t: float = typer.Option(0.0, "--time", help="Scan time in seconds (the phase of the pan)."),
    kitti: bool = typer.Option(True, "--kitti/--no-kitti", help="Also write .bin and .label."),
) -> None:
    """Simulate a scan of a scenario: labelled points, truth map, pictures."""
    from rich.console import Console
    from rich.table import Table

    if (x is None) != (y is None):
        _fail("--x and --y go together")
    pose = None if x is None else (x, y, yaw)
    try:
        paths = sim_command(scenario, sensor, output, seed, pose, t, kitti=kitti)
    except ValueError as e:  # ScenarioError is a ValueError
        _fail(str(e))
    from undergrowth.sim.export import load_scan
    from undergrowth.viz.colors import OBSTACLE_COLORS

    scan = load_scan(paths["scan"])
    table = Table(title=f"{scenario} seen by {sensor}: {len(scan)} returns")
    table.add_column("truth class")
    table.add_column("points", justify="right")
    for value, (name, _) in OBSTACLE_COLORS.items():
        table.add_row(name, str(int((scan.truth == value).sum())))
    console = Console()
    console.print(table)
    for kind, p in paths.items():
        console.print(f"{kind:10s} {p}")


def _fail(message: str) -> None:
    from rich.console import Console

    Console(stderr=True).print(f"[bold red]error:[/] {message}", highlight=False)
    raise typer.Exit(2)


#: A stand-alone app (``python -m undergrowth.sim.cli SCENARIO``) until the main CLI has it.
app = typer.Typer(add_completion=False, pretty_exceptions_enable=False)
app.command()(sim)

if __name__ == "__main__":
    app()

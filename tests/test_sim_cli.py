"""``undergrowth sim SCENARIO --sensor NAME``: the files it writes, and its errors."""

from __future__ import annotations

import numpy as np
from typer.testing import CliRunner

import undergrowth as ug
from undergrowth.io.kitti import read_bin, read_label
from undergrowth.sim.cli import app, sim_command
from undergrowth.sim.export import load_scan, load_truth

runner = CliRunner()


def test_sim_command_writes_scan_truth_pictures_and_kitti(tmp_path):
    paths = sim_command("low_branches", "vlp16", tmp_path, seed=2)
    assert set(paths) == {"scan", "truth", "world_png", "scan_png", "bin", "label"}
    scan = load_scan(paths["scan"])
    world = ug.sim.load_scenario("low_branches", seed=2)
    direct = world.scan("vlp16", world.sensor_pose())
    assert scan.points.tobytes() == direct.points.tobytes()
    assert np.array_equal(scan.truth, direct.truth) and scan.materials == world.materials
    truth = load_truth(paths["truth"])
    assert np.array_equal(truth.layers["obstacle"], world.truth_map().layers["obstacle"])
    cloud = read_bin(paths["bin"])
    labels = read_label(paths["label"], n_points=len(scan))
    np.testing.assert_array_equal(cloud[:, :3], scan.points)
    np.testing.assert_array_equal(labels & 0xFFFF, scan.truth)
    np.testing.assert_array_equal(labels >> 16, np.where(scan.object >= 0, scan.object + 1, 0))
    for png in ("world_png", "scan_png"):
        assert paths[png].read_bytes()[:4] == b"\x89PNG" and paths[png].stat().st_size > 20000


def test_cli_with_the_panned_scanner_and_a_pose(tmp_path):
    r = runner.invoke(
        app, ["ditch_crossing", "-o", str(tmp_path), "--x", "8", "--y", "0", "--no-kitti"]
    )
    assert r.exit_code == 0, r.output
    assert "negative" in r.output
    scan = load_scan(tmp_path / "ditch_crossing_ravon_lms291_pan.npz")
    assert len(np.unique(scan.column)) == 75  # one pan cycle of vertical scans
    assert np.any(scan.truth == ug.Obstacle.NEGATIVE)  # the ditch 4 m ahead
    assert not (tmp_path / "ditch_crossing_ravon_lms291_pan.bin").exists()


def test_cli_errors_exit_2_with_a_message(tmp_path):
    r = runner.invoke(app, ["forest_edgy", "-o", str(tmp_path)])
    assert r.exit_code == 2 and "unknown scenario" in r.output
    r = runner.invoke(app, ["forest_edge", "--sensor", "hdl32", "-o", str(tmp_path)])
    assert r.exit_code == 2 and "hdl32" in r.output
    r = runner.invoke(app, ["forest_edge", "--x", "3", "-o", str(tmp_path)])
    assert r.exit_code == 2 and "--x and --y" in r.output
    assert not any(tmp_path.iterdir())

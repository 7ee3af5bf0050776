"""The undergrowth command line: version, dump-config, analyze, demo, and bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

import undergrowth as ug
from undergrowth.cli import app
from undergrowth.io.kitti import read_label
from undergrowth.synthetic import synthetic_scan

runner = CliRunner()


def test_version_proves_the_extension_imports():
    r = runner.invoke(app, ["--version"])
    assert r.exit_code == 0
    assert f"undergrowth {ug.__version__}" in r.output
    assert "_core" in r.output


def test_dump_config_prints_loadable_yaml(tmp_path):
    r = runner.invoke(app, ["dump-config"])
    assert r.exit_code == 0
    assert ug.Config.from_dict(yaml.safe_load(r.output)) == ug.Config()
    out = tmp_path / "c.yaml"
    r = runner.invoke(app, ["dump-config", "--output", str(out)])
    assert r.exit_code == 0
    assert ug.Config.from_yaml(out) == ug.Config()


def test_dump_config_reports_a_bad_file(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("vehicle:\n  height: -3.0\n")
    r = runner.invoke(app, ["dump-config", "--config", str(bad)])
    assert r.exit_code == 2
    assert "vehicle.height" in r.output


def _write_kitti(path, points_sensor):
    cloud = np.zeros((len(points_sensor), 4), dtype=np.float32)
    cloud[:, :3] = points_sensor
    cloud.tofile(path)


def test_analyze_writes_labels_and_a_top_view(tmp_path):
    scan = synthetic_scan("rock")
    bin_path = tmp_path / "000042.bin"
    _write_kitti(bin_path, scan.points - scan.sensor)  # to the sensor frame
    out = tmp_path / "out"
    r = runner.invoke(app, ["analyze", str(bin_path), "--sensor-height", "1.4", "-o", str(out)])
    assert r.exit_code == 0, r.output
    labels = read_label(out / "000042.label", n_points=len(scan.points))
    expected = ug.ScanAnalyzer().analyze_cloud(scan.points, scan.sensor)
    np.testing.assert_array_equal(labels & 0xFFFF, expected.label)
    np.testing.assert_array_equal(labels >> 16, expected.obstacle)
    assert (out / "000042_top.png").stat().st_size > 1000


def test_analyze_rejects_a_truncated_file_and_writes_nothing(tmp_path):
    bad = tmp_path / "broken.bin"
    bad.write_bytes(b"\x00" * 30)
    out = tmp_path / "out"
    r = runner.invoke(app, ["analyze", str(bad), "--sensor-height", "1.7", "-o", str(out)])
    assert r.exit_code == 2
    assert "broken.bin" in r.output and "truncated" in r.output
    assert not out.exists()


def test_analyze_rejects_a_bad_sensor_height(tmp_path):
    r = runner.invoke(app, ["analyze", str(tmp_path / "x.bin"), "--sensor-height", "-1"])
    assert r.exit_code == 2
    assert "--sensor-height" in r.output


def test_analyze_missing_file(tmp_path):
    r = runner.invoke(app, ["analyze", str(tmp_path / "x.bin"), "--sensor-height", "1.7"])
    assert r.exit_code == 2
    assert "x.bin" in r.output


def test_analyze_a_real_semantickitti_frame(tmp_path, shared_data):
    scan = shared_data / "semantickitti/sequences/00/velodyne/000000.bin"
    r = runner.invoke(app, ["analyze", str(scan), "--sensor-height", "1.73", "-o", str(tmp_path)])
    assert r.exit_code == 0, r.output
    labels = read_label(tmp_path / "000000.label")
    raw = np.fromfile(scan, dtype=np.float32).reshape(-1, 4)
    assert labels.shape == (raw.shape[0],)
    truth = read_label(scan.parents[1] / "labels/000000.label") & 0xFFFF
    road = truth == 40
    ours = labels & 0xFFFF
    near = np.hypot(raw[:, 0], raw[:, 1]) < 15.0
    # Most of the road within 15 m is found as ground, and little of the cars and buildings.
    assert np.mean(ours[road & near] == ug.PointClass.GROUND) > 0.95
    solid = np.isin(truth, [10, 50, 51, 52]) & near & (raw[:, 2] > -1.2)
    assert np.mean(ours[solid] == ug.PointClass.GROUND) < 0.1


def test_demo_writes_pictures_and_a_summary(tmp_path):
    r = runner.invoke(app, ["demo", "--output", str(tmp_path), "--no-closed-loop"])
    assert r.exit_code == 0, r.output
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["closed_loop"] is None  # the trail drive: tests/test_control_demo.py
    rows = summary["scans"]
    drive = summary["drive"]
    assert drive["scans"] > 600 and drive["distance_m"] == pytest.approx(9.0, abs=0.05)
    assert drive["map_vs_truth_within_12m"]["critical_recall"] >= 0.9
    for picture in drive["pictures"]:
        assert (tmp_path / picture).stat().st_size > 50000
    names = {row["scan"] for row in rows}
    assert {"flat", "ramp", "rock", "ditch", "grass"} <= names
    for row in rows:
        assert (tmp_path / row["picture"]).stat().st_size > 1000
    assert all(row["found"] for row in rows), [r["scan"] for r in rows if not r["found"]]
    assert (tmp_path / "gallery.png").stat().st_size > 10000
    grass = next(row for row in rows if row["scan"] == "grass")
    assert grass["critical_points"] == 0

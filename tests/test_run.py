"""undergrowth run: a recording in, labels, pictures, timings, config and summary out."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

import undergrowth as ug
from undergrowth.cli import app
from undergrowth.io.kitti import read_label
from undergrowth.run import parse_frames, run

runner = CliRunner()


def test_parse_frames():
    assert list(parse_frames("1:3", 10)) == [1, 2]
    assert list(parse_frames(":2", 10)) == [0, 1]
    assert list(parse_frames("8:", 10)) == [8, 9]
    assert list(parse_frames(None, 3)) == [0, 1, 2]
    for bad in ("3", "a:b", "5:5", "1:2:0", "1:2:3:4"):
        with pytest.raises(ValueError, match="--frames"):
            parse_frames(bad, 10)


def test_run_on_a_semantickitti_sequence_writes_every_expected_file(tmp_path, shared_data):
    seq = shared_data / "semantickitti/sequences/00"
    r = runner.invoke(app, ["run", str(seq), "--frames", "0:3", "-o", str(tmp_path)])
    assert r.exit_code == 0, r.output
    latest = tmp_path / "latest"
    assert latest.is_symlink()
    out = latest.resolve()
    assert not list(tmp_path.glob("*.incomplete"))
    names = sorted(p.name for p in (out / "labels").iterdir())
    assert names == ["000000.label", "000001.label", "000002.label"]
    raw = np.fromfile(seq / "velodyne/000000.bin", dtype=np.float32).reshape(-1, 4)
    labels = read_label(out / "labels/000000.label", n_points=len(raw))
    assert set(np.unique(labels & 0xFFFF)) <= {int(c) for c in ug.PointClass}
    assert set(np.unique(labels >> 16)) <= {int(o) for o in ug.Obstacle}
    for picture in ("map.png", "sensors.png"):
        assert (out / picture).stat().st_size > 50000
    rows = (out / "timings.csv").read_text().splitlines()
    assert rows[0].startswith("frame,points,transform") and len(rows) == 4
    summary = json.loads((out / "summary.json").read_text())
    assert summary["frames"] == 3 and summary["pose_source"] == "dataset"
    assert summary["preset"] == "kitti"
    assert 0.5 < summary["travelled"] < 3.0  # the car drives about 0.7 m per frame here
    assert ug.Config.from_yaml(out / "config.yaml") == ug.Config.preset("kitti")
    assert "undergrowth run" in r.output and "frames" in r.output


def test_run_writes_rerun_and_mcap(tmp_path, shared_data):
    seq = shared_data / "semantickitti/sequences/00"
    summary = run(seq, frames="0:2", output=tmp_path, rerun=True, mcap=True)
    assert (summary.output / "run.rrd").stat().st_size > 1000
    assert (summary.output / "run.mcap").stat().st_size > 1000


def test_run_reports_bad_input_and_leaves_nothing_complete(tmp_path):
    missing = tmp_path / "nothing"
    r = runner.invoke(app, ["run", str(missing), "-o", str(tmp_path / "out")])
    assert r.exit_code == 2 and "nothing" in r.output
    seq = tmp_path / "seq"
    (seq / "velodyne").mkdir(parents=True)
    (seq / "velodyne/000000.bin").write_bytes(b"\x00" * 30)  # truncated
    r = runner.invoke(app, ["run", str(seq), "-o", str(tmp_path / "out")])
    assert r.exit_code == 2 and "000000.bin" in r.output
    out = tmp_path / "out"
    assert not (out / "latest").exists()
    assert all(p.name.endswith(".incomplete") for p in out.iterdir()) if out.exists() else True


def _labels(root):
    return {p.relative_to(root).parts[0] + "/" + p.name: p.read_bytes()
            for p in sorted(root.glob("*/latest/labels/*.label"))}  # fmt: skip


def test_run_over_several_sequences_on_workers_matches_the_serial_run(tmp_path, shared_data):
    from undergrowth.run import run_many

    seqs = [shared_data / "semantickitti/sequences/00", shared_data / "semantickitti/sequences/10"]
    serial = run_many(seqs, tmp_path / "serial", frames="0:2")
    parallel = run_many(seqs, tmp_path / "parallel", workers=2, frames="0:2")
    assert [s.frames for s in serial] == [s.frames for s in parallel] == [2, 2]
    a, b = _labels(tmp_path / "serial"), _labels(tmp_path / "parallel")
    assert sorted(a) == ["00/000000.label", "00/000001.label", "10/000000.label",
                         "10/000002.label"]  # fmt: skip
    assert a == b
    batch = json.loads(next((tmp_path / "parallel").glob("batch_*.json")).read_text())
    assert [row["frames"] for row in batch] == [2, 2]


def test_run_on_ray_matches_the_serial_run(tmp_path, shared_data):
    pytest.importorskip("ray", reason="Ray (extra 'cluster') not installed")
    seqs = [shared_data / "semantickitti/sequences/00", shared_data / "semantickitti/sequences/04"]
    r = runner.invoke(app, ["run", *map(str, seqs), "--frames", "0:1", "--ray", "local",
                            "-j", "2", "-o", str(tmp_path / "ray")])  # fmt: skip
    assert r.exit_code == 0, r.output
    r = runner.invoke(app, ["run", *map(str, seqs), "--frames", "0:1", "-o",
                            str(tmp_path / "serial")])  # fmt: skip
    assert r.exit_code == 0, r.output
    assert _labels(tmp_path / "ray") == _labels(tmp_path / "serial")
    assert len(_labels(tmp_path / "ray")) == 2


def test_run_many_refuses_missing_recordings_before_starting(tmp_path):
    from undergrowth.run import run_many

    with pytest.raises(ValueError, match="no such recording"):
        run_many([tmp_path / "nope"], tmp_path / "out")
    assert not (tmp_path / "out").exists()

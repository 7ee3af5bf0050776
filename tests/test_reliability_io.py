"""The bad-input table of docs/reliability.md, files and command line: every loader in
undergrowth.io and the CLI. Empty, truncated and corrupt files give an ``io.DataError`` (a
ValueError) naming the file and what is wrong; the CLI turns it into exit code 2 and one
line on stderr, and leaves no complete-looking output behind."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from undergrowth import io
from undergrowth.cli import app
from undergrowth.io.kitti import read_bin, read_label
from undergrowth.io.pcd_write import write_pcd
from undergrowth.io.ply import write_ply

CORPUS = Path(__file__).resolve().parents[1] / "fuzz" / "corpus" / "loaders"
runner = CliRunner()
PTS = np.random.default_rng(0).uniform(-5, 5, (20, 3)).astype(np.float32)


def _pcd(tmp_path: Path, data: str = "binary") -> bytes:
    return write_pcd(tmp_path / f"good_{data}.pcd", PTS, data=data).read_bytes()


def _ply(tmp_path: Path, fmt: str = "binary_little_endian") -> bytes:
    return write_ply(tmp_path / f"good_{fmt}.ply", PTS, fmt=fmt).read_bytes()


def _expect(path: Path, message: str) -> None:
    with pytest.raises(io.DataError, match=message) as e:
        io.open(path)[0]
    assert str(path) in str(e.value)


# ---- PCD ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda good: b"", "no DATA line in the header"),
        (lambda good: good[:40], "no DATA line in the header"),
        (lambda good: good[:-10], "bytes of binary data, expected POINTS 20 x 12; the file is"),
        (lambda good: good.replace(b"POINTS 20", b"POINTS 21"), "POINTS 21 is not WIDTH x"),
        (lambda good: good.replace(b"WIDTH 20", b"WIDTH 20 3"), "WIDTH 20 3 is not one integer"),
        (lambda good: good.replace(b"WIDTH 20", b"WIDTH -4"), "WIDTH -4 is not one integer"),
        (lambda good: good.replace(b"VIEWPOINT 0", b"VIEWPOINT x"), "VIEWPOINT x .* not 7 numb"),
        (lambda good: good.replace(b"SIZE 4 4 4", b"SIZE 4 4"), "SIZE has 2 entries for 3"),
        (lambda good: good.replace(b"TYPE F F F", b"TYPE F F Q"), "unknown TYPE 'Q'"),
        (lambda good: good.replace(b"COUNT 1 1 1", b"COUNT 1 1 0"), "COUNT 1 1 0 has an entry"),
        (lambda good: good.replace(b"DATA binary", b"DATA zip"), "DATA 'zip' is not one of"),
        (lambda good: good.replace(b"FIELDS x y z", b"FIELDS a b c"), "lack x, y and z"),
    ],
    ids=[
        "empty",
        "cut-header",
        "cut-body",
        "points",
        "width-2",
        "width-neg",
        "viewpoint",
        "size",
        "type",
        "count",
        "data",
        "no-xyz",
    ],  # fmt: skip
)
def test_bad_pcd_files_are_named(tmp_path, make, message):
    p = tmp_path / "000000.pcd"
    p.write_bytes(make(_pcd(tmp_path)))
    _expect(p, message)


def test_bad_compressed_and_ascii_pcd(tmp_path):
    comp = bytearray(_pcd(tmp_path, "binary_compressed"))
    start = comp.index(b"DATA binary_compressed\n") + len(b"DATA binary_compressed\n")
    p = tmp_path / "000000.pcd"
    p.write_bytes(bytes(comp[: start + 8 + 5]))
    _expect(p, "bytes of compressed data, .* declared")
    comp[start + 8 :] = b"\xff" * (len(comp) - start - 8)
    p.write_bytes(bytes(comp))
    _expect(p, "corrupt LZF data")
    comp[start : start + 4] = (1).to_bytes(4, "little")  # 1 byte cannot hold 240
    p.write_bytes(bytes(comp))
    _expect(p, "cannot expand to|corrupt LZF")
    text = _pcd(tmp_path, "ascii")
    p.write_bytes(text.replace(text.split(b"\n")[-2], b"1 2 oops"))
    _expect(p, "no number")
    p.write_bytes(text[: len(text) // 2 + 20])
    _expect(p, "values in the ascii data, expected POINTS 20")


# ---- PLY ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda good: b"", "not a PLY file"),
        (lambda good: good[:30], "not a PLY file"),
        (lambda good: good[:-10], "bytes of vertex data, expected 20 x 12; the file is trunc"),
        (lambda good: good.replace(b"float x", b"quad x"), "unknown PLY property type 'quad'"),
        (lambda good: good.replace(b"element vertex", b"element face"), "no vertex element"),
        (lambda good: good.replace(b"binary_little_endian", b"binary_middle"), "PLY format"),
    ],
    ids=["empty", "cut-header", "cut-body", "type", "no-vertex", "format"],
)
def test_bad_ply_files_are_named(tmp_path, make, message):
    p = tmp_path / "000000.ply"
    p.write_bytes(make(_ply(tmp_path)))
    _expect(p, message)


def test_ascii_ply_with_too_few_lines(tmp_path):
    p = tmp_path / "000000.ply"
    p.write_bytes(_ply(tmp_path, "ascii")[:-40])
    _expect(p, "vertex values, expected 20 x 3|vertex lines, the header declares 20")


# ---- KITTI / SemanticKITTI / RELLIS ---------------------------------------------------------


def test_kitti_scans_and_labels(tmp_path):
    (tmp_path / "000000.bin").write_bytes(b"")
    assert read_bin(tmp_path / "000000.bin").shape == (0, 4)  # an empty scan is a scan
    (tmp_path / "000001.bin").write_bytes(b"\0" * 17)
    with pytest.raises(io.DataError, match="17 bytes is not a whole number of points"):
        read_bin(tmp_path / "000001.bin")
    (tmp_path / "a.label").write_bytes(b"\0" * 6)
    with pytest.raises(io.DataError, match="6 bytes is not a whole number of uint32 labels"):
        read_label(tmp_path / "a.label")
    (tmp_path / "b.label").write_bytes(b"\0" * 8)
    with pytest.raises(io.DataError, match="2 labels for a scan of 3 points"):
        read_label(tmp_path / "b.label", n_points=3)
    with pytest.raises(io.DataError, match="cannot read"):
        read_bin(tmp_path / "missing.bin")


def test_semantickitti_sequence_with_a_bad_frame(tmp_path):
    seq = tmp_path / "seq"
    (seq / "velodyne").mkdir(parents=True)
    (seq / "labels").mkdir()
    np.c_[PTS, np.zeros(20, np.float32)].tofile(seq / "velodyne" / "000000.bin")
    (seq / "velodyne" / "000001.bin").write_bytes(b"12345")
    np.zeros(7, np.uint32).tofile(seq / "labels" / "000000.label")
    loader = io.open(seq)
    with pytest.raises(io.DataError, match="7 labels for a scan of 20 points"):
        loader[0]
    with pytest.raises(io.DataError, match="5 bytes is not a whole number of points"):
        loader[1]
    with pytest.raises(IndexError, match="frame 2 out of range for 2 frames"):
        loader[2]


# ---- ROS bags -------------------------------------------------------------------------------


def test_bad_bags_are_named(tmp_path):
    pytest.importorskip("rosbags")
    seed = (CORPUS / "bag_cloud").read_bytes()[1:]  # our one-message ROS 1 bag
    p = tmp_path / "a.bag"
    p.write_bytes(seed)
    assert len(io.open(p)[0]) == 16
    for body, message in ((b"", "cannot open the bag|empty"), (seed[:200], "cannot open|corrupt"),
                          (seed[: len(seed) // 2], "cannot open|corrupt"),
                          (b"#ROSBAG V2.0\n" + b"\xff" * 64, "cannot open|corrupt")):  # fmt: skip
        p.write_bytes(body)
        with pytest.raises(io.DataError, match=message):
            io.open(p)[0]


# ---- paths ----------------------------------------------------------------------------------


def test_missing_and_unrecognised_paths(tmp_path):
    with pytest.raises(io.DataError, match="no such file or folder"):
        io.open(tmp_path / "nope.pcd")
    (tmp_path / "empty").mkdir()
    with pytest.raises(io.DataError, match="cannot tell which loader reads this"):
        io.open(tmp_path / "empty")
    with pytest.raises(io.DataError, match="the folder holds no .pcd files"):
        io.open(tmp_path / "empty", dataloader="pcd")


# ---- CLI ------------------------------------------------------------------------------------


def test_cli_analyze_refuses_a_truncated_scan_and_writes_nothing(tmp_path):
    scan = tmp_path / "000000.bin"
    scan.write_bytes(b"\0" * 21)
    out = tmp_path / "out"
    r = runner.invoke(app, ["analyze", str(scan), "--sensor-height", "1.7", "-o", str(out)])
    assert r.exit_code == 2 and "21 bytes is not a whole number of points" in r.output
    assert not out.exists()
    for height in ("nan", "-1", "inf"):
        r = runner.invoke(app, ["analyze", str(scan), "--sensor-height", height])
        assert r.exit_code == 2 and "--sensor-height: must be a positive number" in r.output


def test_cli_run_stops_at_a_corrupt_frame_and_leaves_it_marked_incomplete(tmp_path):
    rec = tmp_path / "rec"
    rec.mkdir()
    write_pcd(rec / "000000.pcd", PTS)
    (rec / "000001.pcd").write_bytes(b"# .PCD v0.7\nVERSION 0.7\n")
    out = tmp_path / "results"
    r = runner.invoke(app, ["run", str(rec), "-o", str(out)])
    assert r.exit_code == 2 and "000001.pcd: no DATA line in the header" in r.output
    assert [p.suffix for p in out.iterdir()] == [".incomplete"]  # no 'latest', no complete run


@pytest.mark.parametrize(
    "args, message",
    [
        (["run", "{tmp}/nope"], "no such file or folder"),
        (["run", "{rec}", "--frames", "5:1"], "selects no frame of 1"),
        (["run", "{rec}", "--frames", "a:b"], "must be integers"),
        (["run", "{rec}", "-j", "0"], "--workers: must be 1 or more"),
        (["run", "{rec}", "--snapshot-every", "-1"], "--snapshot-every: must be 0"),
        (["run", "{rec}", "-c", "{tmp}/bad.yaml"], "not a YAML text file"),
        (["run", "{rec}", "-c", "{tmp}/range.yaml"], "vehicle.height: Input should be greater"),
        (["run", "{rec}", "--preset", "tank"], "preset 'tank': unknown"),
        (["dump-config", "-c", "{tmp}/bad.yaml"], "not a YAML text file"),
        (["dump-config", "-c", "{tmp}/missing.yaml"], "cannot read configuration file"),
    ],
)
def test_cli_bad_arguments_exit_2_with_a_message(tmp_path, args, message):
    rec = tmp_path / "rec"
    rec.mkdir()
    write_pcd(rec / "000000.pcd", PTS)
    (tmp_path / "bad.yaml").write_bytes(b"\xff\xfe\x00")
    (tmp_path / "range.yaml").write_text("vehicle:\n  height: -2.0\n")
    argv = [a.format(tmp=tmp_path, rec=rec) for a in args]
    r = runner.invoke(app, [*argv, "-o", str(tmp_path / "o")] if args[0] == "run" else argv)
    assert r.exit_code == 2, r.output
    assert message in r.output.replace("\n", " ") or pytest.fail(r.output)


@pytest.mark.parametrize(
    "poses, times, message",
    [
        ("1 0 0 0 0 1 0 0 0 0 1 0\n", None, "1 lines of 12 numbers; frame 1 needs"),
        ("1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 nan 0 1 0 0 0 0 1 0\n", None, "line 2 .* not a finite"),
        ("1 0 0 0 0 1 0 0 0 0 1 0\n2 0 0 0 0 2 0 0 0 0 2 0\n", None, "line 2 .* rigid pose"),
        ("1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0\n", None, "cannot read poses"),
        (None, "0.0\nnan\n", "times.txt: line 2 is not a finite time"),
        (None, "0.0\nabc\n", "cannot read times"),
    ],
    ids=["short", "nan", "scale", "ragged", "time-nan", "time-text"],
)
def test_kitti_poses_and_times_that_cannot_be_used(tmp_path, poses, times, message):
    (tmp_path / "velodyne").mkdir()
    for k in range(2):
        np.c_[PTS, np.zeros(20, np.float32)].tofile(tmp_path / "velodyne" / f"{k:06d}.bin")
    (tmp_path / "calib.txt").write_text("Tr: 1 0 0 0 0 1 0 0 0 0 1 0\n")
    good = "1 0 0 0 0 1 0 0 0 0 1 0\n" * 2
    (tmp_path / "poses.txt").write_text(poses or good)
    (tmp_path / "times.txt").write_text(times or "0.0\n0.1\n")
    with pytest.raises(io.DataError, match=message):
        io.open(tmp_path, dataloader="kitti")[1]


def test_rellis_frames_that_cannot_be_used(tmp_path):
    seq = tmp_path / "00000"
    scans = seq / "os1_cloud_node_kitti_bin"
    labels = seq / "os1_cloud_node_semantickitti_label_id"
    scans.mkdir(parents=True)
    labels.mkdir()
    np.zeros((2048 * 64, 4), np.float32).tofile(scans / "000000.bin")  # no returns at all
    np.zeros((100, 4), np.float32).tofile(scans / "000001.bin")  # not a range image
    (scans / "000002.bin").write_bytes(b"\0" * 7)
    np.zeros(2048 * 64, np.uint32).tofile(labels / "000000.label")
    (seq / "poses.txt").write_text("1 0 0 0 0 1 0 0 0 0 1 0\n" * 2 + "1 0 0 nan 0 1 0 0 0 0 1 0\n")
    with pytest.raises(io.DataError, match="line 3 .* not a finite rigid pose"):
        io.open(seq, dataloader="rellis")
    (seq / "poses.txt").write_text("1 0 0 0 0 1 0 0 0 0 1 0\n" * 3)
    loader = io.open(seq, dataloader="rellis")
    assert len(loader[0]) == 0  # every pixel without a return: an empty frame
    with pytest.raises(io.DataError, match="100 points, a RELLIS-3D range image has"):
        loader[1]
    with pytest.raises(io.DataError, match="7 bytes is not a whole number of points"):
        loader[2]

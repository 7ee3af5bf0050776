"""KITTI / SemanticKITTI sequences: real frames, rings and columns, poses, labels, bad input."""

from __future__ import annotations

import numpy as np
import pytest

from undergrowth import io
from undergrowth.io.kitti import (
    KittiLoader,
    SemanticKittiLoader,
    decode_labels,
    encode_labels,
    read_label,
    write_label,
)
from undergrowth.io.kitti_calib import PUBLISHED_TR
from undergrowth.io.rings import azimuth_columns, recover_rings

SEQ = "semantickitti/sequences"
ALL_FRAMES = [("00", f) for f in range(10)] + [("04", 0), ("04", 5), ("06", 0)]
ALL_FRAMES += [("10", f) for f in range(0, 10, 2)]


def _sequence_copy(tmp_path, shared_data, seq="00", frames=(0, 1), files=("poses.txt",)):
    """A sequence folder linking to real scans, with only the given side files."""
    src = shared_data / SEQ / seq
    dst = tmp_path / seq
    (dst / "velodyne").mkdir(parents=True)
    for f in frames:
        (dst / "velodyne" / f"{f:06d}.bin").symlink_to(src / "velodyne" / f"{f:06d}.bin")
    for name in files:
        (dst / name).symlink_to(src / name)
    return dst


def test_first_frame_of_00_has_124668_labelled_points(shared_data):
    loader = io.open(shared_data / SEQ / "00")
    assert isinstance(loader, SemanticKittiLoader) and len(loader) == 10
    frame = loader[0]
    assert len(frame) == 124_668 and frame.points.dtype == np.float32
    assert set(frame.fields) == {"intensity", "ring", "label"}
    assert frame.fields["label"].dtype == np.uint32 and len(frame.fields["label"]) == 124_668
    semantic, instance = decode_labels(frame.fields["label"])
    assert {40, 48, 50, 70, 72} <= set(np.unique(semantic).tolist())  # road, sidewalk, building,
    assert instance[semantic == 10].max() > 0  # vegetation, terrain; the cars are instances
    assert np.array_equal(encode_labels(semantic, instance), frame.fields["label"])
    assert frame.stamp == 0.0 and loader[1].stamp == pytest.approx(0.1037359)
    assert frame.pose_source == "dataset" and loader.pose_source == "dataset"


@pytest.mark.parametrize("seq, number", ALL_FRAMES)
def test_rings_and_columns_recovered_on_every_real_frame(shared_data, seq, number):
    frame = KittiLoader(shared_data / SEQ / seq / "velodyne" / f"{number:06d}.bin")[0]
    ring, p = frame.fields["ring"], frame.points.astype(np.float64)
    assert (
        ring.min() == 0 and ring.max() == 63 and np.all(np.diff(ring) >= 0)
    )  # 64 rings, stored in order
    elevation = np.degrees(np.arctan2(p[:, 2], np.hypot(p[:, 0], p[:, 1])))
    median = np.array([np.median(elevation[ring == r]) for r in range(64)])
    assert np.all(np.diff(median) < 0)  # ring 0 is the top beam
    assert median[0] == pytest.approx(2.4, abs=0.5) and median[63] == pytest.approx(-23.5, abs=0.5)
    col = frame.column
    assert col.min() >= 0 and col.max() <= 2047
    same = ring[1:] == ring[:-1]
    assert np.mean(np.diff(col)[same] >= 0) > 0.99  # azimuth rises within a ring
    assert np.all(np.bincount(ring, minlength=64) > 1000)


def test_rings_of_a_synthetic_beam_by_beam_scan():
    az = (np.arange(500) + 0.5) * (2 * np.pi / 500)  # bin centres, counter-clockwise
    beams = [np.stack([np.cos(az), np.sin(az), np.full_like(az, z)], 1) for z in (0.1, 0.0, -0.1)]
    points = np.concatenate(beams)
    assert np.array_equal(recover_rings(points, 3), np.repeat([0, 1, 2], 500))
    assert np.array_equal(azimuth_columns(points, 500), np.tile(np.arange(500), 3))


def test_poses_are_in_the_velodyne_frame(shared_data):
    loader = KittiLoader(shared_data / SEQ / "00")
    poses = np.stack([loader[i].pose for i in range(10)])
    assert np.allclose(poses[0], np.eye(4), atol=1e-6)
    travel = np.linalg.norm(poses[9, :3, 3] - poses[0, :3, 3])
    assert travel == pytest.approx(6.7, abs=0.05)
    # in the Velodyne frame the car drives along x and the road stays level (z ~ 0)
    assert poses[9, 0, 3] > 6.6 and abs(poses[9, 2, 3]) < 0.15
    assert np.allclose(poses[:, :3, :3] @ poses[:, :3, :3].transpose(0, 2, 1), np.eye(3), atol=1e-6)


def test_sparse_frames_pick_their_own_pose_lines(shared_data):
    loader = KittiLoader(shared_data / SEQ / "10")
    assert loader.frames == [0, 2, 4, 6, 8]
    cam = np.loadtxt(shared_data / SEQ / "10" / "poses.txt", max_rows=9).reshape(-1, 3, 4)
    tr = PUBLISHED_TR[10]
    expected = np.eye(4)
    expected[:3] = cam[8]
    assert np.allclose(loader[4].pose, np.linalg.inv(tr) @ expected @ tr)
    times = np.loadtxt(shared_data / SEQ / "10" / "times.txt", max_rows=9)
    assert loader[4].stamp == times[8] and loader[4].name == "000008"


def test_tr_from_the_shared_file_equals_the_published_fallback(tmp_path, shared_data):
    with_file = KittiLoader(shared_data / SEQ / "04").poses
    alone = _sequence_copy(tmp_path, shared_data, "04", frames=(0, 5))
    without = KittiLoader(alone).poses  # no KITTI_Tr_velo_to_cam0.txt above: the table
    assert np.allclose(with_file, without)
    assert not np.allclose(PUBLISHED_TR[0], PUBLISHED_TR[4])


def test_tr_line_in_calib_wins_and_unknown_sequences_need_one(tmp_path, shared_data):
    seq = _sequence_copy(tmp_path, shared_data, "00")
    rename = seq.rename(tmp_path / "13")  # no published Tr for 13
    with pytest.raises(io.DataError, match="no velodyne-to-cam0 Tr"):
        KittiLoader(rename)
    assert KittiLoader(rename, poses=False)[1].pose is None
    (rename / "calib.txt").write_text("P0: 1 0 0 0 0 1 0 0 0 0 1 0\nTr: 1 0 0 0 0 1 0 0 0 0 1 0\n")
    cam = np.loadtxt(rename / "poses.txt", max_rows=2)[1].reshape(3, 4)
    assert np.allclose(KittiLoader(rename)[1].pose[:3], cam)  # identity Tr: the cam0 pose


def test_labels_requested_but_missing(tmp_path, shared_data):
    seq = _sequence_copy(tmp_path, shared_data, "00")
    assert "label" not in KittiLoader(seq)[0].fields
    with pytest.raises(io.DataError, match="labels were requested but the folder does not exist"):
        SemanticKittiLoader(seq)
    (seq / "labels").mkdir()
    with pytest.raises(io.DataError, match="000000.label: cannot read labels"):
        KittiLoader(seq)[0]
    write_label(seq / "labels" / "000000.label", np.zeros(5, np.uint32))
    with pytest.raises(io.DataError, match="5 labels for a scan of 124668 points"):
        KittiLoader(seq)[0]


def test_short_poses_file_and_missing_poses(tmp_path, shared_data):
    seq = _sequence_copy(tmp_path, shared_data, "00", files=())
    assert KittiLoader(seq).pose_source == "none" and KittiLoader(seq)[0].pose is None
    with pytest.raises(io.DataError, match="poses were requested"):
        KittiLoader(seq, poses=True)
    (seq / "poses.txt").write_text("1 0 0 0 0 1 0 0 0 0 1 0\n")
    with pytest.raises(io.DataError, match="frame 1 needs a line of 12 numbers"):
        KittiLoader(seq)


def test_truncated_scan_and_bad_names(tmp_path):
    (tmp_path / "velodyne").mkdir()
    (tmp_path / "velodyne" / "000000.bin").write_bytes(b"\0" * 30)
    with pytest.raises(io.DataError, match="30 bytes is not a whole number of points"):
        io.open(tmp_path)[0]
    (tmp_path / "velodyne" / "scan.bin").write_bytes(b"")
    with pytest.raises(io.DataError, match="not a frame number"):
        KittiLoader(tmp_path)
    (tmp_path / "empty").mkdir()
    with pytest.raises(io.DataError, match="no .bin scans"):
        KittiLoader(tmp_path / "empty")
    with pytest.raises(io.DataError, match="no such KITTI sequence"):
        KittiLoader(tmp_path / "missing")


def test_write_label_round_trip_and_atomic(tmp_path):
    labels = np.array([0, 40, 70 | (3 << 16), 2**32 - 1], dtype=np.uint32)
    path = write_label(tmp_path / "out" / "000001.label", labels)
    assert np.array_equal(read_label(path, 4), labels)
    assert sorted(p.name for p in path.parent.iterdir()) == ["000001.label"]  # no temp left
    with pytest.raises(TypeError):
        write_label(path, object())  # fails while writing: the old file stays whole
    assert np.array_equal(read_label(path), labels)
    assert sorted(p.name for p in path.parent.iterdir()) == ["000001.label"]

"""RELLIS-3D range images, made here (no RELLIS frame is in the shared data)."""

from __future__ import annotations

import numpy as np
import pytest

from undergrowth import io
from undergrowth.io.kitti import write_label
from undergrowth.io.rellis import COLUMNS, RINGS, RellisLoader

SCANS, LABELS = "os1_cloud_node_kitti_bin", "os1_cloud_node_semantickitti_label_id"


def _range_image(seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """(131072, 4) float32 pixels, index = column * 64 + ring, with some pixels empty."""
    rng = np.random.default_rng(seed)
    index = np.arange(COLUMNS * RINGS)
    column, ring = index // RINGS, index % RINGS
    azimuth = -2 * np.pi * column / COLUMNS  # Ouster columns turn clockwise
    elevation = np.radians(17.0 - ring * (33.4 / 63))  # ring 0 at the top
    r = rng.uniform(2.0, 40.0, index.size)
    scan = np.stack(
        [
            r * np.cos(elevation) * np.cos(azimuth),
            r * np.cos(elevation) * np.sin(azimuth),
            r * np.sin(elevation),
            rng.uniform(0, 1000, index.size),
        ],
        axis=1,
    ).astype(np.float32)
    empty = rng.random(index.size) < 0.2
    scan[empty] = 0.0
    return scan, empty


def _sequence(tmp_path, frames=(0, 1), labels=True, poses=True):
    seq = tmp_path / "00000"
    (seq / SCANS).mkdir(parents=True)
    for f in frames:
        scan, _ = _range_image(f)
        scan.tofile(seq / SCANS / f"{f:06d}.bin")
        if labels:
            sem = np.where(scan[:, 2] < 0.0, 3, 4)  # grass below the sensor, trees above
            write_label(seq / LABELS / f"{f:06d}.label", sem.astype(np.uint32))
    if poses:
        rows = [np.hstack([np.eye(3), [[f], [0.0], [0.0]]]).ravel() for f in range(max(frames) + 1)]
        np.savetxt(seq / "poses.txt", rows)
    return seq


def test_range_image_to_points_columns_rings_labels(tmp_path):
    seq = _sequence(tmp_path)
    loader = io.open(seq)
    assert isinstance(loader, RellisLoader) and len(loader) == 2
    frame = loader[1]
    scan, empty = _range_image(1)
    assert len(frame) == int((~empty).sum())
    idx = frame.fields["index"]
    assert np.array_equal(idx, np.flatnonzero(~empty))
    assert np.array_equal(frame.points, scan[idx, :3])
    assert np.array_equal(frame.column, idx // 64) and np.array_equal(
        frame.fields["ring"], idx % 64
    )
    assert np.array_equal(frame.fields["intensity"], scan[idx, 3])
    # ring 0 is the top beam and the label follows the pixel
    top = frame.points[frame.fields["ring"] == 0]
    assert np.all(top[:, 2] > 0)
    assert np.array_equal(frame.fields["label"], np.where(frame.points[:, 2] < 0, 3, 4))
    assert np.allclose(frame.pose[:3, 3], (1.0, 0.0, 0.0)) and frame.pose_source == "dataset"


def test_keep_invalid_returns_every_pixel(tmp_path):
    seq = _sequence(tmp_path, labels=False, poses=False)
    frame = RellisLoader(seq / SCANS / "000000.bin", keep_invalid=True)[0]
    _, empty = _range_image(0)
    assert len(frame) == COLUMNS * RINGS and "index" not in frame.fields
    assert np.array_equal(np.isnan(frame.points).all(axis=1), empty)
    assert np.array_equal(frame.column, np.arange(COLUMNS * RINGS) // 64)
    assert frame.pose is None and frame.pose_source == "none"


def test_a_lone_bin_in_a_rellis_folder_is_guessed_as_rellis(tmp_path):
    seq = _sequence(tmp_path, labels=False, poses=False)
    assert io.guess(seq / SCANS / "000001.bin") == "rellis"
    assert io.guess(seq / SCANS) == "rellis"


def test_bad_input(tmp_path):
    seq = _sequence(tmp_path, frames=(0,), labels=False)
    with pytest.raises(io.DataError, match="labels were requested"):
        RellisLoader(seq, labels=True)
    np.zeros((100, 4), np.float32).tofile(seq / SCANS / "000001.bin")
    with pytest.raises(io.DataError, match="100 points, a RELLIS-3D range image has 2048 x 64"):
        RellisLoader(seq, poses=False)[1]
    with pytest.raises(io.DataError, match="frame 1 needs a line of 12 numbers"):
        RellisLoader(seq)  # poses.txt has one line, frame 1 needs two
    (seq / SCANS / "000001.bin").write_bytes(b"\0" * 10)
    with pytest.raises(io.DataError, match="truncated"):
        RellisLoader(seq, poses=False)[1]

"""Poses from KISS-ICP when a dataset has none, checked against SemanticKITTI's own poses."""

from __future__ import annotations

import numpy as np
import pytest

from undergrowth import io
from undergrowth.io.odometry import PosedLoader, with_poses

SEQ00 = "semantickitti/sequences/00"


def test_dataset_poses_are_kept(shared_data):
    loader = io.open(shared_data / SEQ00)
    assert with_poses(loader) is loader and loader[0].pose_source == "dataset"


def test_kiss_icp_recovers_the_drive_of_sequence_00(shared_data):
    truth = io.open(shared_data / SEQ00).poses
    blind = io.open(shared_data / SEQ00, poses=False)
    assert blind.pose_source == "none" and blind[0].pose is None
    posed = with_poses(blind)
    assert isinstance(posed, PosedLoader) and posed.pose_source == "kiss-icp"
    frame = posed[4]  # random access runs the odometry up to frame 4
    assert frame.pose_source == "kiss-icp" and len(frame) == len(blind[4])
    estimated = posed.poses()
    assert estimated.shape == (10, 4, 4) and np.allclose(estimated[0], np.eye(4))
    assert np.allclose(posed[4].pose, frame.pose)  # cached, not estimated again
    error = np.linalg.norm(estimated[:, :3, 3] - truth[:, :3, 3], axis=1)
    assert error.max() < 0.25  # [m] over a 6.7 m drive
    travel = np.linalg.norm(estimated[9, :3, 3])
    assert travel == pytest.approx(6.69, rel=0.03)
    yaw = np.arctan2(estimated[9, 1, 0], estimated[9, 0, 0])
    assert yaw == pytest.approx(np.arctan2(truth[9, 1, 0], truth[9, 0, 0]), abs=0.01)


def test_methods(shared_data):
    blind = io.open(shared_data / SEQ00, poses=False)
    assert with_poses(blind, method="none") is blind
    with pytest.raises(ValueError, match="has no poses"):
        with_poses(blind, method="dataset")
    with pytest.raises(ValueError, match="pose method 'gps'"):
        with_poses(blind, method="gps")
    with pytest.raises(IndexError):
        with_poses(blind)[10]

"""Poses for datasets that have none, from KISS-ICP LiDAR odometry (extra ``odometry``).

``with_poses(loader)`` wraps a loader so every frame carries a pose and says where it came
from: ``"dataset"`` when the loader has its own poses, ``"kiss-icp"`` when they are
estimated here, ``"none"`` when neither is possible (``method="none"``). KISS-ICP registers
each frame against a local map of the previous ones, so frame i needs frames 0..i: the
wrapper estimates poses in order and caches them, and random access runs the odometry up
to the frame asked for. The first frame's pose is the identity; poses are world_T_sensor of
the sensor at each frame (no deskewing: the loaders do not give per-point times in one
convention).
"""

from __future__ import annotations

import logging

import numpy as np

from undergrowth.io.base import Dataloader, Frame, check_index, require

__all__ = ["KissIcpOdometry", "PosedLoader", "with_poses"]

log = logging.getLogger(__name__)


class KissIcpOdometry:
    """KISS-ICP with settings for one sensor.

    Args:
        max_range, min_range: [m] points used for registration.
        voxel_size: [m] map voxel; default ``max_range / 100`` (KISS-ICP's rule).
    """

    def __init__(self, max_range: float = 100.0, min_range: float = 0.0, voxel_size=None) -> None:
        require("kiss_icp", "odometry", "Estimating poses with KISS-ICP")
        from kiss_icp.config import KISSConfig
        from kiss_icp.kiss_icp import KissICP

        config = KISSConfig()
        config.data.max_range, config.data.min_range = max_range, min_range
        config.data.deskew = False
        config.mapping.voxel_size = voxel_size or max_range / 100.0
        self._icp = KissICP(config=config)

    def register(self, points: np.ndarray) -> np.ndarray:
        """4x4 world_T_sensor of the next frame, (N, 3) points [m] in the sensor frame."""
        pts = np.asarray(points, dtype=np.float64)
        pts = pts[np.isfinite(pts).all(axis=1)]
        self._icp.register_frame(np.ascontiguousarray(pts), np.zeros(pts.shape[0]))
        return np.array(self._icp.last_pose, dtype=np.float64)


class PosedLoader:
    """A loader whose frames carry poses estimated by KISS-ICP (see the module doc)."""

    name = "kiss-icp"
    pose_source = "kiss-icp"

    def __init__(self, loader: Dataloader, **odometry) -> None:
        self.loader = loader
        self.name = f"{loader.name}+kiss-icp"
        self._odometry = KissIcpOdometry(**odometry)
        self._poses: list[np.ndarray] = []

    def __len__(self) -> int:
        return len(self.loader)

    def _advance(self, j: int) -> Frame | None:
        last = None
        while len(self._poses) <= j:
            last = self.loader[len(self._poses)]
            self._poses.append(self._odometry.register(last.points))
        return last

    def __getitem__(self, i: int) -> Frame:
        j = check_index(i, len(self.loader), self.loader.name)
        frame = self._advance(j) or self.loader[j]
        frame.pose, frame.pose_source = self._poses[j], "kiss-icp"
        return frame

    def poses(self) -> np.ndarray:
        """(n, 4, 4) the poses of every frame (runs the odometry over all of them)."""
        if len(self.loader):
            self._advance(len(self.loader) - 1)
        return np.array(self._poses).reshape(-1, 4, 4)


def with_poses(loader: Dataloader, method: str = "auto", **odometry) -> Dataloader:
    """The loader itself when it has poses, else one whose poses come from KISS-ICP.

    ``method``: ``"auto"`` (dataset poses, else KISS-ICP), ``"kiss-icp"`` (always estimate),
    ``"dataset"`` (the loader's own; ValueError when it has none) or ``"none"``.
    """
    if method not in ("auto", "kiss-icp", "dataset", "none"):
        raise ValueError(f"pose method {method!r}: one of auto, kiss-icp, dataset, none")
    has = getattr(loader, "pose_source", "none") == "dataset"
    if method == "dataset" and not has:
        raise ValueError(f"{loader.name}: the dataset has no poses; use method='kiss-icp'")
    if method in ("dataset", "none") or (method == "auto" and has):
        return loader
    log.info("%s: estimating poses with KISS-ICP", loader.name)
    return PosedLoader(loader, **odometry)

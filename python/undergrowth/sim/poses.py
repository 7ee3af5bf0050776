"""Poses of the simulator: 4x4 homogeneous transforms a_T_b (p_a = a_T_b @ p_b)."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["pose_from_rpy", "mount_pose"]


def pose_from_rpy(
    x: float, y: float, z: float, roll: float = 0.0, pitch: float = 0.0, yaw: float = 0.0
) -> np.ndarray:
    """Translation [m] and R = Rz(yaw) Ry(pitch) Rx(roll) [rad], as in the mount config."""
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    m = np.eye(4)
    m[:3, :3] = [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
    m[:3, 3] = (x, y, z)
    return m


def mount_pose(config) -> np.ndarray:
    """vehicle_T_sensor: the sensor mount of a ``ug.Config`` (``mount.*``) as a 4x4 transform."""
    m = config.mount
    return pose_from_rpy(
        m.x, m.y, m.z, math.radians(m.roll_deg), math.radians(m.pitch_deg), math.radians(m.yaw_deg)
    )

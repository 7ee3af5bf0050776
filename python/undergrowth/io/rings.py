"""Ring and azimuth column of a spinning LiDAR cloud stored beam by beam in scan order.

KITTI's Velodyne HDL-64E scans are such clouds: the points of the top beam come first, each
beam's points in firing order, counter-clockwise from straight ahead (azimuth 0) round to
straight ahead again. With the azimuth taken in [0, 2 pi) a beam's points therefore rise
from about 0 to about 2 pi, and a new beam starts where the azimuth falls back by more than
pi. Checked on all 18 SemanticKITTI frames in the shared data: 64 rings every time, median
elevation falling strictly from ring 0 (+2.6 deg) to ring 63 (-23.7 deg), and 99.1-99.9 %
of consecutive points within a ring in rising azimuth. Errors: a beam whose first return
lies just behind the wrap (azimuth slightly below 2 pi) gives that one point to the
previous ring; a beam with no return at all merges nothing but is simply missing, so the
ring count falls short and later ring ids shift up by one (``recover_rings`` warns when the
count is not the expected one). The column is the azimuth quantised into ``columns`` equal
bins counted counter-clockwise from straight ahead, so a column is one vertical section of
the terrain whatever the ring.
"""

from __future__ import annotations

import logging

import numpy as np

__all__ = ["azimuth_columns", "recover_rings"]

log = logging.getLogger(__name__)


def _azimuth(points: np.ndarray) -> np.ndarray:
    """[rad] in [0, 2 pi), counter-clockwise from the sensor's x axis."""
    az = np.arctan2(points[:, 1], points[:, 0])
    return np.where(az < 0.0, az + 2.0 * np.pi, az)


def azimuth_columns(points: np.ndarray, columns: int = 2048) -> np.ndarray:
    """(N,) int32 azimuth bin of each point, 0 straight ahead, rising counter-clockwise."""
    col = np.floor(_azimuth(points) * (columns / (2.0 * np.pi))).astype(np.int32)
    return np.minimum(col, columns - 1)  # azimuth rounding up to 2 pi lands in the last bin


def recover_rings(points: np.ndarray, expected: int | None = 64, what: object = "") -> np.ndarray:
    """(N,) int32 ring of each point of a beam-by-beam scan; 0 is the first beam stored."""
    n = points.shape[0]
    ring = np.zeros(n, dtype=np.int32)
    if n < 2:
        return ring
    drops = np.flatnonzero(np.diff(_azimuth(points)) < -np.pi) + 1
    ring[drops] = 1
    np.cumsum(ring, out=ring)
    found = int(ring[-1]) + 1
    if expected is not None and found != expected:
        log.warning("%s: found %d rings, expected %d; ring ids may be off", what, found, expected)
    return ring

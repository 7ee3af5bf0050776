"""Analysis of vertical scans (paper Sec. V): ``ug.ScanAnalyzer`` and ``ug.ScanResult``."""

from __future__ import annotations

import threading
from dataclasses import dataclass
from typing import Any

import numpy as np

from undergrowth import _core
from undergrowth._checks import as_columns, as_points, as_vector3
from undergrowth.config import Config

__all__ = ["ROUGHNESS_DTYPE", "ScanAnalyzer", "ScanResult"]

#: Fields of ``ScanResult.roughness``, one row per window.
ROUGHNESS_DTYPE = np.dtype(
    [
        ("column", np.int32),  # column id of the window
        ("s_begin", np.float32),  # [m] start along the column
        ("s_end", np.float32),  # [m] end along the column
        ("slope", np.float32),  # [rad] inclination of the regression line
        ("variance", np.float32),  # [m^2] variance of ground points about the line
    ]
)


@dataclass
class ScanResult:
    """Per-point verdicts, aligned with the input points, and per-column ground information.

    Attributes:
        label: (N,) uint8 ``PointClass``.
        obstacle: (N,) uint8 ``Obstacle``.
        critical: (N,) bool, obstacle in {INSURMOUNTABLE, OVERHANGING, NEGATIVE, STEP}.
        rating: (N,) float32 severity 0..1 (<0.5 drive slowly, >=0.5 tactile only, 1 critical).
        cluster: (N,) int32 cluster id, -1 where none.
        ground_distance: (N,) float32 [m] height over the load-bearing surface, NaN if unknown.
        column: (N,) int32 column id each point was analysed in, -1 where it was discarded.
        ground: (K, 2) float32 ground nodes (s, z) [m]: gr_0 and the representatives of each
            column, in ascending column id.
        ground_column: (K,) int32 column id of each ground node.
        ground_index: (K,) int32 input index of each node (-1 for gr_0).
        roughness: (W,) structured array ``ROUGHNESS_DTYPE``, one row per window.
    """

    label: np.ndarray
    obstacle: np.ndarray
    critical: np.ndarray
    rating: np.ndarray
    cluster: np.ndarray
    ground_distance: np.ndarray
    column: np.ndarray
    ground: np.ndarray
    ground_column: np.ndarray
    ground_index: np.ndarray
    roughness: np.ndarray

    def __len__(self) -> int:
        return int(self.label.shape[0])

    @classmethod
    def _from_core(cls, d: dict[str, Any]) -> ScanResult:
        rough = np.empty(d["roughness"].shape[0], dtype=ROUGHNESS_DTYPE)
        rough["column"] = d["roughness_column"]
        for i, key in enumerate(("s_begin", "s_end", "slope", "variance")):
            rough[key] = d["roughness"][:, i]
        return cls(
            label=d["label"],
            obstacle=d["obstacle"],
            critical=d["critical"],
            rating=d["rating"],
            cluster=d["cluster"],
            ground_distance=d["ground_distance"],
            column=d["column"],
            ground=d["ground"],
            ground_column=d["ground_column"],
            ground_index=d["ground_index"],
            roughness=rough,
        )


class ScanAnalyzer:
    """Analyses vertical sections of the terrain (paper Sec. V).

    Points are in the gravity-aligned vehicle frame (DESIGN.md): origin on the ground between
    the front wheels, x forward, z up. NaN/inf points, points beyond ``scan.max_range`` and
    points above the vehicle footprint come back UNKNOWN and do not influence the rest.
    One analyzer reuses scratch memory between calls: calls from several threads on one
    analyzer take turns (a lock); for parallel work use one analyzer per thread.
    """

    def __init__(self, config: Config | None = None) -> None:
        self.config = (config if config is not None else Config()).copy()
        self._core = _core.CoreScanAnalyzer(self.config.to_core())
        self._lock = threading.Lock()  # the C++ call releases the GIL; its scratch is shared

    @property
    def azimuth_bins(self) -> int:
        """Number of azimuth bins used for clouds without column ids."""
        return int(self._core.azimuth_bins)

    def set_footprint_plane(self, slope_x: float, slope_y: float) -> None:
        """The ground the footprint stands on, in the points' frame: z = slope_x * x + slope_y
        * y through the origin; the ground reference gr_0 beneath the bumper lies on it, within
        ``scan.ground_band`` of the origin's height (a wheel on a rock tilts it too). Default
        level (0, 0). For a vehicle pitched nose-up by p [rad] on a slope: (tan p, 0);
        ``Pipeline`` sets it from the pose for every frame. ValueError if not finite."""
        with self._lock:
            self._core.set_footprint_plane(float(slope_x), float(slope_y))

    def analyze_scan(self, points: Any, sensor: Any) -> ScanResult:
        """One vertical scan. points: (N, 3); sensor: (3,) scanner origin, same frame."""
        pts = as_points(points)
        origin = as_vector3(sensor, "sensor")
        with self._lock:
            d = self._core.analyze_scan(pts, origin)
        return ScanResult._from_core(d)

    def analyze_cloud(self, points: Any, sensor: Any, column: Any = None) -> ScanResult:
        """Many vertical sections at once.

        column: (N,) integer column id per point (ring-organised clouds: the azimuth column);
        None bins the points by azimuth around the sensor, ``scan.azimuth_bin_deg`` wide.
        """
        pts = as_points(points)
        origin = as_vector3(sensor, "sensor")
        cols = None if column is None else as_columns(column, pts.shape[0])
        with self._lock:
            d = self._core.analyze_cloud(pts, origin, cols)
        return ScanResult._from_core(d)

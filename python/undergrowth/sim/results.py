"""What a simulated world gives back: labelled scans and truth maps."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["GRASS_LAYER", "GROUND", "Scan", "TruthMap"]

#: ``Scan.object`` of returns from the terrain surface and from its grass layer.
GROUND, GRASS_LAYER = -2, -3


@dataclass
class Scan:
    """Labelled returns of one frame, vertical scan or sweep; misses are dropped.

    points (N, 3) float32 [m] sensor frame; material (N,) uint8 index into ``materials``;
    truth (N,) uint8 ``ug.Obstacle``; column, ring (N,) int32 (ring 0 the top beam); time
    (N,) float64 [s]; range (N,) float32 [m] measured; pan (N,) float32 [rad]; object (N,)
    int32 index into ``World.objects`` or GROUND (-2) or GRASS_LAYER (-3); pose (4, 4)
    world_T_sensor mount."""

    points: np.ndarray
    material: np.ndarray
    truth: np.ndarray
    column: np.ndarray
    ring: np.ndarray
    time: np.ndarray
    range: np.ndarray
    pan: np.ndarray
    object: np.ndarray
    pose: np.ndarray
    sensor: str
    materials: tuple[str, ...]

    def __len__(self) -> int:
        return int(self.points.shape[0])

    def world_points(self) -> np.ndarray:
        """(N, 3) float64 points in the world frame [m]."""
        return self.points.astype(np.float64) @ self.pose[:3, :3].T + self.pose[:3, 3]

    @classmethod
    def concatenate(cls, scans: list[Scan]) -> Scan:
        arrays = {k: np.concatenate([getattr(s, k) for s in scans]) for k in _ARRAYS}
        first = scans[0]
        return cls(**arrays, pose=first.pose, sensor=first.sensor, materials=first.materials)


_ARRAYS = ("points", "material", "truth", "column", "ring", "time", "range", "pan", "object")


@dataclass
class TruthMap:
    """Rasters over the world, row = y, column = x; ``origin`` is the world (x, y) [m] of the
    corner of cell [0, 0]. Layers: ``obstacle`` (uint8 ``ug.Obstacle``, the worst class met
    in the cell: critical classes above TACTILE above VEGETATION above HARMLESS_OVERHANG above
    NONE), ``ground_height`` [m] (under the vegetation; NaN off the terrain),
    ``vegetation_height`` [m] over the ground, ``surface_height`` [m] (ground or solid top)."""

    layers: dict[str, np.ndarray]
    origin: np.ndarray
    resolution: float

    @property
    def shape(self) -> tuple[int, int]:
        return self.layers["obstacle"].shape

    @property
    def extent(self) -> tuple[float, float, float, float]:
        rows, cols = self.shape
        x0, y0 = self.origin
        return x0, x0 + cols * self.resolution, y0, y0 + rows * self.resolution

    def index(self, x, y) -> tuple[np.ndarray, np.ndarray]:
        """(row, column) of the cells holding world (x, y); -1 outside."""
        col = np.floor((np.asarray(x) - self.origin[0]) / self.resolution).astype(int)
        row = np.floor((np.asarray(y) - self.origin[1]) / self.resolution).astype(int)
        rows, cols = self.shape
        out = (row < 0) | (row >= rows) | (col < 0) | (col >= cols)
        return np.where(out, -1, row), np.where(out, -1, col)

    def at(self, layer: str, x, y) -> np.ndarray:
        """Values of a layer at world (x, y); NaN (or 0 for obstacle) outside."""
        row, col = self.index(x, y)
        values = self.layers[layer][np.maximum(row, 0), np.maximum(col, 0)]
        fill = 0 if layer == "obstacle" else np.nan
        return np.where(row >= 0, values, fill)

"""The short-term memory (paper Sec. VI): ``ug.GridMap``, a scrolling robot-centred grid map.

Layers are world-aligned 2D float arrays: row = y, column = x, cell [0, 0] at ``origin``
(world x, y of its corner), ``resolution`` metres per field, NaN where nothing is known.
"""

from __future__ import annotations

import threading
from collections.abc import Iterator, Mapping
from typing import Any

import numpy as np

from undergrowth import _core
from undergrowth._checks import as_points, as_vector3
from undergrowth._core import Obstacle, PointClass
from undergrowth.config import Config

__all__ = ["GridMap", "LAYER_NAMES"]

#: Layers every map exports (see cpp/undergrowth/memory/layers.hpp for their meaning).
LAYER_NAMES = tuple(_core.CoreGridMap.layer_names())


class _Layers(Mapping):
    """name -> (size, size) float32 array, computed when read."""

    def __init__(self, core: Any, lock: Any) -> None:
        self._core = core
        self._lock = lock

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in LAYER_NAMES:
            raise KeyError(f"no layer '{name}'; layers: {', '.join(LAYER_NAMES)}")
        with self._lock:
            return self._core.layer(name)

    def __iter__(self) -> Iterator[str]:
        return iter(LAYER_NAMES)

    def __len__(self) -> int:
        return len(LAYER_NAMES)


class GridMap:
    """A view of the C++ grid map (owned by a Pipeline, or standalone from a Config)."""

    def __init__(
        self, config: Config | None = None, *, _core_map: Any = None, _lock: Any = None
    ) -> None:
        if _core_map is None:
            _core_map = _core.CoreGridMap((config if config is not None else Config()).to_core())
        self._core = _core_map
        # shared with the owning Pipeline, whose process() changes the map without the GIL
        self._lock = _lock if _lock is not None else threading.RLock()

    def _info(self) -> dict[str, Any]:
        with self._lock:
            return self._core.info()

    @property
    def origin(self) -> np.ndarray:
        """World (x, y) [m] of the corner of cell [0, 0]."""
        return np.array(self._info()["origin"], dtype=np.float64)

    @property
    def resolution(self) -> float:
        """[m] side of one field."""
        return float(self._info()["resolution"])

    @property
    def shape(self) -> tuple[int, int]:
        n = int(self._info()["size"])
        return n, n

    @property
    def nbytes(self) -> int:
        """Memory the map holds [bytes]."""
        return int(self._info()["bytes"])

    @property
    def layers(self) -> Mapping[str, np.ndarray]:
        """name -> world-aligned (rows = y, columns = x) float32 array, NaN where unknown."""
        return _Layers(self._core, self._lock)

    def index_of(self, x: float, y: float) -> tuple[int, int] | None:
        """(row, col) of the field holding world (x, y), None outside the map."""
        q = self.query(x, y)
        return None if q is None else (q["row"], q["col"])

    def query(self, x: float, y: float) -> dict[str, Any] | None:
        """Everything the map holds about the field at world (x, y) [m]; None outside it."""
        with self._lock:
            return self._core.query(float(x), float(y))

    def occupancy(self) -> np.ndarray:
        """int8 (rows = y, columns = x) in the ROS nav_msgs/OccupancyGrid convention: -1 unknown,
        0 free, 100 critical, else round(99 * rating)."""
        with self._lock:
            return self._core.occupancy()

    def recentre(self, x: float, y: float) -> int:
        """Keeps world (x, y) in the centre area; returns the elements scrolled."""
        with self._lock:
            return int(self._core.recentre(float(x), float(y)))

    def clear(self) -> None:
        with self._lock:
            self._core.clear()

    def mark_critical(self, x: float, y: float, radius: float, stamp: float = 0.0) -> int:
        """Marks the fields within `radius` [m] of world (x, y) [m] as a critical obstacle the
        sensors missed (a rock the bumper found in the grass): INSURMOUNTABLE from the ground to
        the vehicle's height. Returns the number of fields marked (0 outside the map)."""
        return int(self._core.mark_critical(float(x), float(y), float(radius), float(stamp)))

    def insert(
        self,
        xyz: Any,
        label: Any,
        obstacle: Any,
        cluster: Any = None,
        height: Any = None,
        sensor: Any = (0.0, 0.0, 1.4),
        stamp: float = 0.0,
        slope: Any = None,
        roughness: Any = None,
    ) -> None:
        """Adds one analysed frame given in world coordinates (the Pipeline does this itself).

        xyz: (N, 3) world points; label, obstacle: (N,) PointClass / Obstacle values; cluster:
        (N,) per-frame cluster ids (-1 none); height: (N,) [m] over the load-bearing surface.
        """
        pts = np.ascontiguousarray(as_points(xyz, "xyz"), dtype=np.float32)
        n = len(pts)

        def arr(v, dtype, fill, name):
            a = np.full(n, fill, dtype=dtype) if v is None else np.asarray(v)
            if a.shape != (n,):
                raise ValueError(f"{name}: expected {n} values, one per point, got shape {a.shape}")
            return np.ascontiguousarray(a, dtype=dtype)

        def enum(v, top, name):
            a = np.asarray(v)
            if a.dtype.kind not in "iub":
                raise TypeError(f"{name}: expected an integer array, got dtype {a.dtype}")
            if a.size and (a.min() < 0 or a.max() > top):
                raise ValueError(f"{name}: values must be in 0..{top}, got {a.min()}..{a.max()}")
            return arr(a, np.uint8, 0, name)

        args = (
            pts,
            enum(label, int(PointClass.SKY), "label"),
            enum(obstacle, int(Obstacle.STEP), "obstacle"),
            arr(cluster, np.int32, -1, "cluster"),
            arr(height, np.float32, 0.0, "height"),
            arr(slope, np.float32, np.nan, "slope"),
            arr(roughness, np.float32, np.nan, "roughness"),
            as_vector3(sensor, "sensor").tolist(),
            float(stamp),
        )
        with self._lock:
            self._core.insert(*args)

    def extent(self) -> tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max) [m] of the map, for plotting."""
        x0, y0 = self.origin
        side = self.shape[0] * self.resolution
        return float(x0), float(x0 + side), float(y0), float(y0 + side)

"""The systems ``undergrowth eval`` scores on the same frames with the same metric code.

    undergrowth   our Pipeline (scan analysis + map + sensors), frame by frame in order
    patchworkpp   Patchwork++ (``pypatchworkpp``, extra ``bench``): ground / non-ground;
                  non-ground points below the vehicle's top are obstacles (as a costmap with
                  a maximum obstacle height would read it), ground is traversable
    linefit       LineFit (Himmelsbach et al. 2010, ``linefit``, extra ``bench``): line fits
                  per angular segment; read like Patchwork++
    naive         a height-above-lowest-point grid (0.5 m cells): a cell whose points rise
                  more than 0.3 m above its lowest point is an obstacle; the baseline that
                  calls tall grass a wall

Every system takes frames in the sensor frame (``EvalFrame``) and returns a ``Prediction``
and its own time per frame [ms].
"""

from __future__ import annotations

import contextlib
import os
import sys
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from undergrowth.config import Config
from undergrowth.eval.metrics import Prediction

__all__ = [
    "OPTIONAL",
    "SYSTEMS",
    "EvalFrame",
    "LineFit",
    "NaiveGrid",
    "Patchwork",
    "System",
    "Undergrowth",
    "available",
    "make",
]

_INSTALL_BENCH = "pip install 'undergrowth[bench]'  (or: pip install pypatchworkpp)"


@dataclass
class EvalFrame:
    """One frame to score. points (N, 3) sensor frame; intensity (N,) or None; column (N,)
    int32 or None; sensor_pose: world_T_sensor (4, 4); vehicle_from_sensor (4, 4)."""

    points: np.ndarray
    sensor_pose: np.ndarray
    vehicle_from_sensor: np.ndarray
    intensity: np.ndarray | None = None
    column: np.ndarray | None = None
    stamp: float = 0.0
    name: str = ""


@contextlib.contextmanager
def _quiet_stdout():
    sys.stdout.flush()
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):  # captured (pytest), nothing to silence
        yield
        return
    saved = os.dup(fd)
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), fd)
            yield
    finally:
        os.dup2(saved, fd)
        os.close(saved)


class System:
    """A ground / obstacle segmenter under test."""

    name = "system"

    def reset(self) -> None:
        """Called before each sequence."""

    def predict(self, frame: EvalFrame) -> tuple[Prediction, dict[str, float]]:
        raise NotImplementedError


def _solid_top(cfg: Config) -> float:
    """The vehicle's top in the sensor frame [m]."""
    return float(cfg.vehicle.height - cfg.mount.z)


class Undergrowth(System):
    """Our whole pipeline. Timings: ``analysis`` (scan analysis) and ``pipeline`` (all)."""

    name = "undergrowth"

    def __init__(self, config: Config) -> None:
        self.config = config
        self.reset()

    def reset(self) -> None:
        from undergrowth.pipeline import Pipeline

        self.pipe = Pipeline(self.config)
        self.last = None

    def predict(self, frame: EvalFrame) -> tuple[Prediction, dict[str, float]]:
        from undergrowth import Obstacle, PointClass

        vehicle = frame.sensor_pose @ np.linalg.inv(frame.vehicle_from_sensor)
        res = self.pipe.process(
            frame.points,
            vehicle,
            column=frame.column,
            sensor_pose=frame.vehicle_from_sensor,
            stamp=frame.stamp,
        )
        self.last = res
        label = res.label
        judged = (label != PointClass.UNKNOWN) & (label != PointClass.SKY)
        traversable = (
            judged
            & ~res.critical
            & (res.rating < 0.5)
            & (res.obstacle != Obstacle.HARMLESS_OVERHANG)
        )
        pred = Prediction(
            ground=label == PointClass.GROUND,
            traversable=traversable,
            critical=res.critical,
            caution=res.critical | (res.rating >= 0.5),
        )
        return pred, {"analysis": res.timing["analysis"], "pipeline": res.timing["total"]}


class Patchwork(System):
    """Patchwork++ with its recommended (KITTI) parameters, the sensor height and ranges set
    for the sensor; reflected-noise removal only where the data has remissions in [0, 1]."""

    name = "patchworkpp"

    def __init__(self, config: Config, intensity: bool = True) -> None:
        try:
            import pypatchworkpp
        except ImportError:
            raise ImportError(f"Patchwork++ is not installed: {_INSTALL_BENCH}") from None
        params = pypatchworkpp.Parameters()
        params.verbose = False
        params.sensor_height = float(config.mount.z)
        params.enable_RNR = bool(intensity)
        self.params = params
        self.solid_top = _solid_top(config)
        with _quiet_stdout():  # its constructor prints to the C stdout
            self._pw = pypatchworkpp.patchworkpp(params)

    def predict(self, frame: EvalFrame) -> tuple[Prediction, dict[str, float]]:
        pts = np.asarray(frame.points, dtype=np.float64)
        n = pts.shape[0]
        cloud = np.empty((n, 4))
        cloud[:, :3] = pts
        cloud[:, 3] = 0.0 if frame.intensity is None else frame.intensity
        t0 = time.perf_counter()
        self._pw.estimateGround(cloud)
        ms = 1e3 * (time.perf_counter() - t0)
        ground = np.zeros(n, dtype=bool)
        ground[np.asarray(self._pw.getGroundIndices(), dtype=np.int64)] = True
        nonground = np.zeros(n, dtype=bool)
        nonground[np.asarray(self._pw.getNongroundIndices(), dtype=np.int64)] = True
        critical = nonground & (pts[:, 2] <= self.solid_top)
        return Prediction(ground=ground, traversable=ground, critical=critical), {"patchworkpp": ms}


#: LineFit's parameters: the values its authors publish for spinning LiDARs on cars (the
#: binding's example configurations), the sensor height from the preset, one thread like
#: every other system here.
LINEFIT_PARAMS = {
    "segments": {"r_min": 0.1, "r_max": 100.0, "n_segments": 360, "n_bins": 160},
    "ground": {
        "min_slope": 0.0,
        "max_slope": 0.1,
        "long_threshold": 2.0,
        "max_long_height": 0.2,
        "max_start_height": 0.2,
        "max_fit_error": 0.1,
        "max_dist_to_line": 0.2,
        "line_search_angle": 2.0,
    },
    "general": {"n_threads": 1, "verbose": "false"},
}


class LineFit(System):
    """LineFit ground segmentation (``linefit`` on PyPI), configured for the sensor height."""

    name = "linefit"

    def __init__(self, config: Config) -> None:
        try:
            import linefit
        except ImportError:
            raise ImportError(f"LineFit is not installed: {_INSTALL_BENCH}") from None
        import tempfile

        lines = ["[important]", f"height = {float(config.mount.z)}"]
        for section, values in LINEFIT_PARAMS.items():
            lines.append(f"[{section}]")
            lines += [f"{k} = {v}" for k, v in values.items()]
        self.solid_top = _solid_top(config)
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "linefit.toml")
            with open(path, "w") as f:
                f.write("\n".join(lines) + "\n")
            with _quiet_stdout():  # it prints its parameters
                self._seg = linefit.ground_seg(path)

    def predict(self, frame: EvalFrame) -> tuple[Prediction, dict[str, float]]:
        pts = np.asarray(frame.points, dtype=np.float64)
        ok = np.isfinite(pts).all(axis=1)
        t0 = time.perf_counter()
        with _quiet_stdout():
            lab = np.asarray(self._seg.run(np.ascontiguousarray(pts[ok])), dtype=bool)
        ms = 1e3 * (time.perf_counter() - t0)
        ground = np.zeros(len(pts), dtype=bool)
        ground[ok] = lab
        critical = ok & ~ground & (pts[:, 2] <= self.solid_top)
        return Prediction(ground=ground, traversable=ground, critical=critical), {"linefit": ms}


class NaiveGrid(System):
    """Height above the lowest point of each cell. Ground: within ``ground_band`` of the
    lowest point; obstacle cell: some point (below the vehicle's top) more than ``step`` above
    it; critical: the non-ground points of obstacle cells; traversable: points of free cells."""

    name = "naive"

    def __init__(
        self, config: Config, cell: float = 0.5, step: float = 0.3, ground_band: float = 0.2
    ) -> None:
        self.cell, self.step, self.band = float(cell), float(step), float(ground_band)
        self.solid_top = _solid_top(config)

    def predict(self, frame: EvalFrame) -> tuple[Prediction, dict[str, float]]:
        t0 = time.perf_counter()
        pts = np.asarray(frame.points, dtype=np.float64)
        n = pts.shape[0]
        ok = np.isfinite(pts).all(axis=1)
        ij = np.floor(pts[ok, :2] / self.cell).astype(np.int64)
        _, cell = np.unique(ij, axis=0, return_inverse=True)
        cell = cell.reshape(-1)
        z = pts[ok, 2]
        m = int(cell.max()) + 1 if cell.size else 0
        zmin = np.full(m, np.inf)
        np.minimum.at(zmin, cell, z)
        above = z - zmin[cell]
        low = z <= self.solid_top
        occupied = np.zeros(m, dtype=bool)
        occupied[cell[(above > self.step) & low]] = True
        ground = np.zeros(n, dtype=bool)
        critical = np.zeros(n, dtype=bool)
        traversable = np.zeros(n, dtype=bool)
        ground[ok] = above <= self.band
        critical[ok] = occupied[cell] & (above > self.band) & low
        traversable[ok] = ~occupied[cell]
        ms = 1e3 * (time.perf_counter() - t0)
        return Prediction(ground=ground, traversable=traversable, critical=critical), {"naive": ms}


SYSTEMS = ("undergrowth", "patchworkpp", "linefit", "naive")
#: The peers that are optional extras, by the module they need.
OPTIONAL = {"patchworkpp": "pypatchworkpp", "linefit": "linefit"}


def make(name: str, config: Config, **options: Any) -> System:
    """A system by name (``SYSTEMS``)."""
    if name == "undergrowth":
        return Undergrowth(config)
    if name == "patchworkpp":
        return Patchwork(config, **options)
    if name == "linefit":
        return LineFit(config)
    if name == "naive":
        return NaiveGrid(config)
    raise ValueError(f"unknown system {name!r}; one of {', '.join(SYSTEMS)}")


def available(names) -> tuple[tuple[str, ...], list[str]]:
    """(the names whose packages import, hints for those that do not)."""
    import importlib.util

    keep, hints = [], []
    for n in names:
        module = OPTIONAL.get(n)
        if module is not None and importlib.util.find_spec(module) is None:
            hints.append(
                f"{n} not installed (pip install 'undergrowth[bench]'): scoring without it"
            )
        else:
            keep.append(n)
    return tuple(keep), hints

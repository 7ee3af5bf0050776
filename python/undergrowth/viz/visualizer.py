"""One small protocol for every visualiser: ``log_frame``, ``log_map``, ``log_pose``, ``close``.

Implementations: ``NullVisualizer`` (does nothing, counts calls), ``RerunVisualizer``
(``viz.rerun_viz``, a ``.rrd`` file) and ``undergrowth.io.mcap_writer.McapWriter`` (ROS 2
messages in an ``.mcap`` for Foxglove). ``open_visualizer`` picks one by name.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Protocol, runtime_checkable

import numpy as np

__all__ = ["VISUALIZERS", "NullVisualizer", "Visualizer", "open_visualizer"]


@runtime_checkable
class Visualizer(Protocol):
    """Receives what the pipeline sees; implementations decide how to show or store it.

    Times are [s]; ``points`` (N, 3) [m] in the sensor frame; ``labels`` (N,) integer
    classes (``PointClass`` or ``Obstacle`` values); ``colors`` (N, 3) RGB in 0..1 overriding
    the label colours; ``pose`` 4x4 world_T_sensor; ``layers`` name -> 2D float array
    (row = y, column = x, NaN unknown) with ``origin`` the world (x, y) [m] of the outer
    corner of cell [0, 0] and ``resolution`` [m] per cell.
    """

    def log_frame(
        self,
        stamp: float,
        points: np.ndarray,
        labels: np.ndarray | None = None,
        colors: np.ndarray | None = None,
        pose: np.ndarray | None = None,
    ) -> None: ...

    def log_map(
        self,
        stamp: float,
        layers: Mapping[str, np.ndarray],
        origin: tuple[float, float],
        resolution: float,
    ) -> None: ...

    def log_pose(self, stamp: float, pose: np.ndarray) -> None: ...

    def close(self) -> object: ...


class NullVisualizer:
    """Shows nothing: the default when no visualisation is asked for. Counts what it got."""

    def __init__(self) -> None:
        self.frames = self.maps = self.poses = 0

    def log_frame(self, stamp, points, labels=None, colors=None, pose=None) -> None:
        self.frames += 1

    def log_map(self, stamp, layers, origin, resolution) -> None:
        self.maps += 1

    def log_pose(self, stamp, pose) -> None:
        self.poses += 1

    def close(self) -> None:
        return None

    def __enter__(self) -> NullVisualizer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


#: Names ``open_visualizer`` accepts.
VISUALIZERS = ("null", "rerun", "mcap")


def open_visualizer(kind: str, path: str | os.PathLike[str] | None = None) -> Visualizer:
    """``"null"``, ``"rerun"`` (writes ``path``, a .rrd) or ``"mcap"`` (writes ``path``)."""
    if kind == "null":
        return NullVisualizer()
    if kind not in VISUALIZERS:
        raise ValueError(f"unknown visualiser {kind!r}; one of {', '.join(VISUALIZERS)}")
    if path is None:
        raise ValueError(f"the {kind} visualiser writes a file: give a path")
    if kind == "rerun":
        from undergrowth.viz.rerun_viz import RerunVisualizer

        return RerunVisualizer(path)
    from undergrowth.io.mcap_writer import McapWriter

    return McapWriter(path)

"""A Rerun recording (``.rrd`` file) of frames, poses and map layers (extra ``rerun``).

Entities: ``world/sensor`` (the pose as a transform), ``world/sensor/points`` (the cloud in
the sensor frame, coloured by label with the palette of ``viz.colors`` and annotated with
the class names), ``map/<layer>`` (each map layer as an image, north up) and
``world/map`` (map cells with a known elevation as 3D points coloured by the rating or
obstacle layer). Timelines: ``frame`` (the count of frames logged) and ``stamp`` [s]. No
viewer is spawned: open the file with ``rerun FILE.rrd``. The file is written under a
temporary name and renamed on ``close()``.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from undergrowth.io.base import commit, require, temp_beside
from undergrowth.viz.colors import CLASS_COLORS, OBSTACLE_COLORS, colors_of

__all__ = ["RerunVisualizer", "layer_image"]

_GREY = np.array([0.6, 0.6, 0.6])


def layer_image(name: str, layer: np.ndarray) -> np.ndarray:
    """(H, W, 3) uint8 picture of a layer, north (last row) up; NaN grey.

    ``obstacle`` uses the obstacle palette, every other layer viridis over its finite range.
    """
    v = np.asarray(layer, dtype=np.float64)
    known = np.isfinite(v)
    rgb = np.broadcast_to(_GREY, (*v.shape, 3)).copy()
    if known.any() and name == "obstacle":
        rgb[known] = colors_of(v[known].astype(np.uint8), OBSTACLE_COLORS)
    elif known.any():
        from matplotlib import colormaps

        lo, hi = float(v[known].min()), float(v[known].max())
        t = (v[known] - lo) / (hi - lo) if hi > lo else np.zeros(int(known.sum()))
        rgb[known] = colormaps["viridis"](t)[:, :3]
    return (np.flipud(rgb) * 255.0 + 0.5).astype(np.uint8)


class RerunVisualizer:
    """Logs to a ``.rrd`` file (see the module doc).

    Args:
        path: the ``.rrd`` to write.
        table: value -> (name, colour) palette for labels (``CLASS_COLORS`` or
            ``OBSTACLE_COLORS``).
        radius: [m] point radius.
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        table: Mapping[int, tuple[str, str]] = CLASS_COLORS,
        radius: float = 0.03,
        application_id: str = "undergrowth",
    ) -> None:
        self.rr = rr = require("rerun", "rerun", "The Rerun visualiser")
        self.path, self.table, self.radius = Path(path), table, radius
        self._tmp = temp_beside(self.path, ".rrd")
        self.rec = rr.RecordingStream(application_id)
        self.rec.save(self._tmp)
        self.rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        labels = [
            (k, name, _rgb8(colors_of(np.array([k]), table)[0])) for k, (name, _) in table.items()
        ]
        self.rec.log("world", rr.AnnotationContext(labels), static=True)
        self._frame = 0

    def _time(self, stamp: float) -> None:
        self.rec.set_time("frame", sequence=self._frame)
        self.rec.set_time("stamp", duration=float(stamp))

    def log_frame(self, stamp, points, labels=None, colors=None, pose=None) -> None:
        self._time(stamp)
        if pose is not None:
            self.log_pose(stamp, pose)
        if colors is None and labels is not None:
            colors = colors_of(labels, self.table)
        self.rec.log(
            "world/sensor/points",
            self.rr.Points3D(
                np.asarray(points, dtype=np.float32),
                colors=None if colors is None else _rgb8(colors),
                class_ids=None if labels is None else np.asarray(labels, dtype=np.uint16),
                radii=self.radius,
            ),
        )
        self._frame += 1

    def log_pose(self, stamp, pose) -> None:
        self._time(stamp)
        m = np.asarray(pose, dtype=np.float64)
        if m.shape != (4, 4) or not np.isfinite(m).all():
            raise ValueError(f"pose must be a finite 4x4 matrix, got {m.shape}")
        self.rec.log("world/sensor", self.rr.Transform3D(translation=m[:3, 3], mat3x3=m[:3, :3]))

    def log_map(self, stamp, layers, origin, resolution) -> None:
        self._time(stamp)
        for name, layer in layers.items():
            self.rec.log(f"map/{name}", self.rr.Image(layer_image(name, layer)))
        elevation = layers.get("elevation")
        if elevation is None:
            return
        rows, cols = np.nonzero(np.isfinite(elevation))
        centres = np.stack(
            [
                origin[0] + (cols + 0.5) * resolution,
                origin[1] + (rows + 0.5) * resolution,
                elevation[rows, cols],
            ],
            axis=1,
        )
        shade = next((k for k in ("obstacle", "rating") if k in layers), None)
        colors = None
        if shade is not None:
            colors = layer_image(shade, layers[shade])[::-1][rows, cols]
        self.rec.log("world/map", self.rr.Points3D(centres, colors=colors, radii=0.5 * resolution))

    def close(self) -> Path:
        """Flushes the recording and moves the file to ``path``."""
        if self.rec is not None:
            self.rec.flush()
            self.rec.disconnect()
            self.rec = None
            commit(self._tmp, self.path)
        return self.path

    def abort(self) -> None:
        if self.rec is not None:
            self.rec.disconnect()
            self.rec = None
            self._tmp.unlink(missing_ok=True)

    def __enter__(self) -> RerunVisualizer:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abort()


def _rgb8(colors: np.ndarray) -> np.ndarray:
    c = np.asarray(colors)
    return c if c.dtype == np.uint8 else (np.clip(c, 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8)

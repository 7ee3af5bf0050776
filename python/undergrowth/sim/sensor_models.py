"""Sensor models of the simulator: ``ug.sim.sensor(name)`` and ``ug.sim.sensors()``.

The beam tables, rates and noise figures are defined once, in ``cpp/sim/sensor_model.cpp``.
Rings are sorted by elevation with ring 0 the top beam; columns of a spinning sensor start
behind it (azimuth +180 deg) and turn clockwise seen from above, column ``columns / 2``
looking forward. The panned ``ravon_lms291_pan`` has one column: its scanning plane is the
sensor's x-z plane turned about z by the pan angle.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from undergrowth import _sim

__all__ = ["Sensor", "sensor", "sensors"]

_PLAIN = (
    "columns",
    "period",
    "min_range",
    "max_range",
    "range_noise",
    "dropout",
    "pan_period",
    "pan_sine",
)


class Sensor:
    """A sensor model. Units: [m], [s], degrees in the *_deg properties."""

    def __init__(self, model: Any) -> None:
        model.validate()
        self._model = model

    name = property(lambda self: self._model.name)
    columns = property(lambda self: self._model.columns, doc="azimuth columns per frame")
    period = property(lambda self: self._model.period, doc="[s] one frame or vertical scan")
    min_range = property(lambda self: self._model.min_range, doc="[m]")
    max_range = property(lambda self: self._model.max_range, doc="[m]")
    range_noise = property(lambda self: self._model.range_noise, doc="[m] 1 sigma")
    dropout = property(lambda self: self._model.dropout, doc="probability a return is lost")
    pan_period = property(lambda self: self._model.pan_period, doc="[s] one full pan cycle")
    pan_sine = property(lambda self: self._model.pan_sine)

    @property
    def elevation_deg(self) -> np.ndarray:
        """Beam elevations [deg] per ring, ring 0 the top beam."""
        return np.degrees(np.asarray(self._model.elevation))

    @property
    def rings(self) -> int:
        return len(self._model.elevation)

    @property
    def rays(self) -> int:
        """Rays per frame (spinning) or per vertical scan (panned)."""
        return self.rings * self.columns

    @property
    def rate(self) -> float:
        """Frames (spinning) or vertical scans (panned) per second [Hz]."""
        return 1.0 / self.period

    @property
    def pan_amplitude_deg(self) -> float:
        return math.degrees(self._model.pan_amplitude)

    @property
    def panned(self) -> bool:
        return self._model.pan_amplitude > 0.0

    @property
    def azimuth_resolution_deg(self) -> float:
        return 360.0 / self.columns if self.columns > 1 else 0.0

    def pan(self, t: float) -> float:
        """Pan angle [rad] at time t [s] (0 for a fixed sensor)."""
        return float(self._model.pan(t))

    def replace(self, **changes: Any) -> Sensor:
        """A copy with fields changed: columns, period, min_range, max_range, range_noise,
        dropout, pan_period, pan_sine, pan_amplitude_deg, elevation_deg (descending), name."""
        m = _sim.SensorModel(self._model)
        for key, value in changes.items():
            if key in _PLAIN or key == "name":
                setattr(m, key, value)
            elif key == "pan_amplitude_deg":
                m.pan_amplitude = math.radians(value)
            elif key == "elevation_deg":
                m.elevation = [math.radians(float(e)) for e in value]
            else:
                raise ValueError(f"sensor '{m.name}': unknown field '{key}'")
        return Sensor(m)

    def __repr__(self) -> str:
        return (
            f"Sensor({self.name!r}: {self.rings} beams {self.elevation_deg[0]:+.2f}.."
            f"{self.elevation_deg[-1]:+.2f} deg, {self.columns} columns, {self.rate:g} Hz, "
            f"max {self.max_range:g} m, noise {self.range_noise:g} m, dropout {self.dropout:g})"
        )


def sensors() -> list[str]:
    """Names of the built-in sensor models."""
    return list(_sim.builtin_sensor_names())


def sensor(name: str | Sensor, **changes: Any) -> Sensor:
    """A built-in sensor model, with fields changed (see :meth:`Sensor.replace`).

    ``ravon_lms291_pan`` also takes ``resolution_deg`` (0.5: 361 beams, the default; 1.0: 181).
    """
    if isinstance(name, Sensor):
        return name.replace(**changes) if changes else name
    if name not in sensors():
        raise ValueError(f"unknown sensor '{name}'; choose from {', '.join(sensors())}")
    resolution = changes.pop("resolution_deg", None)
    if resolution is not None:
        if name != "ravon_lms291_pan":
            raise ValueError(f"sensor '{name}': resolution_deg applies to ravon_lms291_pan only")
        model = _sim.lms291_pan(float(resolution))
    else:
        model = _sim.builtin_sensor(name)
    s = Sensor(model)
    return s.replace(**changes) if changes else s

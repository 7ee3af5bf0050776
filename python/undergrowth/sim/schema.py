"""The scenario file schema: what a user writes in YAML, checked key by key.

A scenario is a mapping with these keys (units: metres, degrees; x, y in the world frame):

    name: my_world                   # required
    description: free text
    extent: [xmin, xmax, ymin, ymax] # the terrain's area [m], required
    terrain: {resolution: 0.1, base: 0.0, slope_deg: 0, slope_direction_deg: 0,
              noise: {amplitude: 0.1, wavelength: 12, octaves: 4, persistence: 0.5},
              material: soil}
    trail: {points: [[x, y], ...], width: 3.0, flatten: 0.8, sink: 0.05}
    features: [ditch | hole | step | puddle, ...]       # carved into the terrain
    objects: [rock | tree | trunk | log | canopy | branch | bush | grass | box | scatter, ...]
    materials: {name: {density: 1/m, return_probability: 0..1, reflectivity: 0..1}}
    start: {position: [x, y], yaw_deg: 0}
    goal: [x, y]

Each entry of ``features`` and ``objects`` has a ``type`` and the fields of its model in
``schema_objects.py``.
Heights of objects are given over the ground beneath them. An unknown key, a missing key or
a bad value raises :class:`ScenarioError` naming the file and the key.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field, field_validator

from undergrowth.sim.schema_base import (
    TRUTH_NAMES,
    NonNegative,
    Positive,
    ScenarioError,
    Vec2,
    _Spec,
)
from undergrowth.sim.schema_objects import Feature, Object

__all__ = ["TRUTH_NAMES", "Scenario", "ScenarioError"]


class Noise(_Spec):
    amplitude: NonNegative = 0.0  # [m] of the coarsest octave
    wavelength: Positive = 12.0  # [m] of the coarsest octave
    octaves: Annotated[int, Field(ge=1, le=8)] = 4
    persistence: Annotated[float, Field(gt=0.0, le=1.0)] = 0.5  # amplitude ratio per octave


class Terrain(_Spec):
    resolution: Annotated[float, Field(ge=0.02, le=1.0)] = 0.1  # [m] node spacing
    base: float = 0.0  # [m] height at the origin
    slope_deg: Annotated[float, Field(ge=-60.0, le=60.0)] = 0.0
    slope_direction_deg: float = 0.0  # uphill direction, from +x counter-clockwise
    noise: Noise = Noise()
    material: str = "soil"


class Trail(_Spec):
    points: Annotated[list[Vec2], Field(min_length=2)]
    width: Positive = 3.0  # [m]
    flatten: Annotated[float, Field(ge=0.0, le=1.0)] = 0.8  # share of the noise removed on it
    sink: float = 0.05  # [m] how far the trail lies below its banks


class Material(_Spec):
    density: NonNegative = 0.0  # [1/m] Beer-Lambert density of permeable objects made of it
    return_probability: Annotated[float, Field(ge=0.0, le=1.0)] = 1.0
    reflectivity: Annotated[float, Field(ge=0.0, le=1.0)] = 0.5


class Start(_Spec):
    position: Vec2 = (0.0, 0.0)
    yaw_deg: float = 0.0


class Scenario(_Spec):
    name: str
    description: str = ""
    extent: tuple[float, float, float, float]
    terrain: Terrain = Terrain()
    trail: Trail | None = None
    features: list[Feature] = []
    objects: list[Object] = []
    materials: dict[str, Material] = {}
    start: Start = Start()
    goal: Vec2 | None = None

    @field_validator("extent")
    @classmethod
    def _extent(cls, v: tuple[float, float, float, float]):
        if not (v[1] - v[0] >= 1.0 and v[3] - v[2] >= 1.0):
            raise ValueError("must be [xmin, xmax, ymin, ymax] with xmax > xmin, ymax > ymin")
        if (v[1] - v[0]) * (v[3] - v[2]) > 250000.0:
            raise ValueError("larger than 500 m x 500 m")
        return v

"""The features and objects of a scenario file (see ``schema.py`` for the whole file).

Each entry has a ``type`` and the fields of its model; heights are over the ground beneath.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import Field

from undergrowth.sim.schema_base import Area, NonNegative, Positive, Truth, Vec2, Vec3, _Spec

__all__ = [
    "Box",
    "Branch",
    "Bush",
    "Canopy",
    "Ditch",
    "Feature",
    "Grass",
    "Hole",
    "Log",
    "Object",
    "Puddle",
    "Rock",
    "Scatter",
    "Step",
    "Tree",
    "Trunk",
]


class Ditch(_Spec):
    type: Literal["ditch"]
    points: Annotated[list[Vec2], Field(min_length=2)]
    width: Positive  # [m] at the top
    depth: Positive  # [m]
    wall_deg: Annotated[float, Field(gt=10.0, le=90.0)] = 70.0
    truth: Truth | None = None  # default: negative if beyond the robot, else none


class Hole(_Spec):
    type: Literal["hole"]
    center: Vec2
    radius: Positive  # [m] at the top
    depth: Positive
    wall_deg: Annotated[float, Field(gt=10.0, le=90.0)] = 70.0
    truth: Truth | None = None


class Step(_Spec):
    """A plateau raised by height (a ledge): its faces are steps, its top is ground."""

    type: Literal["step"]
    center: Vec2
    size: tuple[Positive, Positive]
    yaw_deg: float = 0.0
    height: Positive
    truth: Truth | None = None  # default: step if higher than vehicle.max_step, else none


class Puddle(_Spec):
    type: Literal["puddle"]
    center: Vec2
    radius: Positive
    depth: Positive = 0.15
    material: str = "water"


class Rock(_Spec):
    type: Literal["rock"]
    center: Vec2
    size: tuple[Positive, Positive, Positive]  # [m] full extents
    height: Positive | None = None  # [m] top over the ground; default 0.8 size z
    yaw_deg: float = 0.0
    shape: Literal["ellipsoid", "box"] = "ellipsoid"
    material: str = "rock"
    truth: Truth | None = None  # default: tactile, insurmountable if taller than the robot


class Canopy(_Spec):
    type: Literal["canopy"] = "canopy"
    center: Vec2 | None = None  # a tree's canopy sits on its trunk
    radii: tuple[Positive, Positive, Positive] = (3.0, 3.0, 2.0)
    base: NonNegative = 3.0  # [m] underside over the ground
    density: NonNegative | None = None  # [1/m]; default: the material's
    material: str = "leaves"


class Tree(_Spec):
    type: Literal["tree"]
    center: Vec2
    trunk_radius: Positive = 0.2
    height: Positive = 10.0  # [m] trunk top over the ground
    canopy: Canopy | None = Canopy()
    material: str = "wood"


class Trunk(_Spec):
    type: Literal["trunk"]
    center: Vec2
    radius: Positive = 0.2
    height: Positive = 4.0
    material: str = "wood"


class Log(_Spec):
    """A fallen trunk lying on the ground from start to end."""

    type: Literal["log"]
    start: Vec2
    end: Vec2
    radius: Positive = 0.2
    material: str = "wood"
    truth: Truth = "tactile"


class Branch(_Spec):
    """A solid branch from start to end: (x, y, height over the ground) each."""

    type: Literal["branch"]
    start: Vec3
    end: Vec3
    radius: Positive = 0.05
    material: str = "wood"


class Bush(_Spec):
    type: Literal["bush"]
    center: Vec2
    radii: tuple[Positive, Positive, Positive] = (1.0, 1.0, 0.8)
    yaw_deg: float = 0.0
    density: NonNegative | None = None
    material: str = "bush"


class Grass(_Spec):
    type: Literal["grass"]
    area: Area
    height: Positive = 0.5  # [m]
    height_noise: Annotated[float, Field(ge=0.0, lt=1.0)] = 0.2  # relative variation
    density: NonNegative | None = None
    material: str = "grass"


class Box(_Spec):
    type: Literal["box"]
    center: Vec2
    size: tuple[Positive, Positive, Positive]
    base: float = 0.0  # [m] underside over the ground
    yaw_deg: float = 0.0
    material: str = "rock"
    truth: Truth = "tactile"


class Scatter(_Spec):
    """count objects of one type at random places in area; params holds the object's fields,
    each a value or, for a number, a [lo, hi] range drawn uniformly (vectors: per element)."""

    type: Literal["scatter"]
    kind: Literal["rock", "tree", "trunk", "bush", "canopy", "log"]
    count: Annotated[int, Field(ge=0, le=100000)]
    area: Area
    params: dict[str, Any] = {}
    keep_clear: NonNegative = 0.0  # [m] from the trail's edge and the start
    min_spacing: NonNegative = 0.0  # [m] between the placed objects


Feature = Annotated[Ditch | Hole | Step | Puddle, Field(discriminator="type")]
Object = Annotated[
    Rock | Tree | Trunk | Log | Canopy | Branch | Bush | Grass | Box | Scatter,
    Field(discriminator="type"),
]

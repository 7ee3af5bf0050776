"""Shared pieces of the scenario schema: value types, truth names, areas, the error."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

__all__ = ["TRUTH_NAMES", "Area", "ScenarioError"]


Vec2 = tuple[float, float]
Vec3 = tuple[float, float, float]
Positive = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0.0, allow_inf_nan=False)]
Truth = Literal[
    "none",
    "vegetation",
    "tactile",
    "insurmountable",
    "overhanging",
    "harmless_overhang",
    "negative",
    "step",
]
#: Truth names of the YAML, in ``ug.Obstacle`` order.
TRUTH_NAMES = Truth.__args__  # type: ignore[attr-defined]


class ScenarioError(ValueError):
    """A scenario file or spec is malformed: the message names the file and the key."""


class _Spec(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Area(_Spec):
    """A rectangle (center, size, yaw_deg), a disk (center, radius) or a polygon."""

    center: Vec2 | None = None
    size: tuple[Positive, Positive] | None = None  # [m] full extents
    radius: Positive | None = None
    yaw_deg: float = 0.0
    polygon: Annotated[list[Vec2], Field(min_length=3)] | None = None

    @model_validator(mode="after")
    def _one_shape(self) -> Area:
        given = [k for k in ("size", "radius", "polygon") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(
                "give exactly one of size (with center), radius (with center), polygon"
            )
        if given[0] != "polygon" and self.center is None:
            raise ValueError(f"{given[0]} needs a center")
        return self

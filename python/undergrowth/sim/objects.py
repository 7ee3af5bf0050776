"""Objects of a scenario as the caster's primitives, placed on the terrain, with their truth.

Per-point truth of each kind (``ug.Obstacle``), with H = ``vehicle.height`` (RAVON 2.0 m):

| kind   | shape                 | truth                                                     |
|--------|-----------------------|-----------------------------------------------------------|
| rock   | ellipsoid or box      | TACTILE; INSURMOUNTABLE if its top is higher than H       |
| tree   | trunk cylinder        | INSURMOUNTABLE                                            |
|        | canopy ellipsoid      | VEGETATION below H over the ground, HARMLESS_OVERHANG above |
| trunk  | cylinder              | INSURMOUNTABLE                                            |
| log    | lying cylinder        | TACTILE (or as written)                                   |
| canopy | ellipsoid, permeable  | as a tree's canopy                                        |
| branch | cylinder, no ground contact | OVERHANGING below H, HARMLESS_OVERHANG above        |
| bush   | ellipsoid, permeable  | VEGETATION                                                |
| box    | box                   | as written (default TACTILE)                              |
| puddle | water disk            | NONE (water reflects most beams away)                     |

Solid kinds ignore their material's density; bushes and canopies use it unless they set one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from undergrowth._core import Obstacle
from undergrowth.sim.schema_base import ScenarioError
from undergrowth.sim.schema_objects import (
    Box,
    Branch,
    Bush,
    Canopy,
    Log,
    Puddle,
    Rock,
    Tree,
    Trunk,
)
from undergrowth.sim.terrain import Rasters

__all__ = ["SHAPES", "Placed", "place_objects"]

#: Shape codes of the caster.
SHAPES = {"disk": 0, "box": 1, "ellipsoid": 2, "cylinder": 3}
_INF = float("inf")


@dataclass(frozen=True)
class Placed:
    """One primitive in the world frame. a: centre (or first axis end) [m]; b: half extents
    or radii (or second axis end) [m]; yaw [rad]; split [m] over the ground."""

    kind: str
    shape: str
    a: tuple[float, float, float]
    b: tuple[float, float, float]
    radius: float
    yaw: float
    material: int
    density: float
    truth_low: int
    truth_high: int
    split: float
    spec: int  # index of the scenario object it came from


class _Placer:
    def __init__(
        self,
        rasters: Rasters,
        ids: dict[str, int],
        densities: dict[str, float],
        vehicle_height: float,
    ) -> None:
        self.r, self.ids, self.densities, self.h = rasters, ids, densities, vehicle_height
        self.out: list[Placed] = []
        self.where = ""
        self.index = 0

    def ground(self, x: float, y: float) -> float:
        g = float(self.r.height_at(x, y))
        if math.isnan(g):
            raise ScenarioError(f"{self.where}: ({x:.2f}, {y:.2f}) lies outside the extent")
        return g

    def material(self, name: str) -> int:
        if name not in self.ids:
            raise ScenarioError(
                f"{self.where}.material: unknown material '{name}'; known: {', '.join(self.ids)}"
            )
        return self.ids[name]

    def density(self, o) -> float:
        """The object's own density, else its material's [1/m]."""
        self.material(o.material)
        return o.density if o.density is not None else self.densities[o.material]

    def add(
        self,
        kind,
        shape,
        a,
        b,
        material,
        truth,
        *,
        radius=0.0,
        yaw=0.0,
        density=0.0,
        truth_high=None,
        split=_INF,
    ) -> None:
        low = int(Obstacle.__members__[truth.upper()])
        high = low if truth_high is None else int(Obstacle.__members__[truth_high.upper()])
        self.out.append(
            Placed(
                kind,
                shape,
                tuple(a),
                tuple(b),
                radius,
                yaw,
                self.material(material),
                density,
                low,
                high,
                split,
                self.index,
            )
        )

    def rock(self, o: Rock) -> None:
        rx, ry, rz = (0.5 * s for s in o.size)
        yaw = math.radians(o.yaw_deg)
        x, y = o.center
        c, s = math.cos(yaw), math.sin(yaw)
        feet = [
            (x, y),
            (x + c * rx, y + s * rx),
            (x - c * rx, y - s * rx),
            (x - s * ry, y + c * ry),
            (x + s * ry, y - c * ry),
        ]
        g = min(self.ground(px, py) for px, py in feet)  # never floats on a slope
        top = o.height if o.height is not None else 0.8 * o.size[2]
        truth = o.truth or ("insurmountable" if top > self.h else "tactile")
        self.add("rock", o.shape, (x, y, g + top - rz), (rx, ry, rz), o.material, truth, yaw=yaw)

    def canopy(self, o: Canopy, at: tuple[float, float] | None = None) -> None:
        x, y = at if o.center is None else o.center
        if at is None and o.center is None:
            raise ScenarioError(f"{self.where}.center: a canopy on its own needs a center")
        g = self.ground(x, y)
        density = self.density(o)
        self.add(
            "canopy",
            "ellipsoid",
            (x, y, g + o.base + o.radii[2]),
            o.radii,
            o.material,
            "vegetation",
            density=density,
            truth_high="harmless_overhang",
            split=self.h,
        )

    def trunk(self, x, y, radius, height, material) -> None:
        g = self.ground(x, y)
        self.add(
            "trunk",
            "cylinder",
            (x, y, g - 0.3),
            (x, y, g + height),
            material,
            "insurmountable",
            radius=radius,
        )

    def tree(self, o: Tree) -> None:
        self.trunk(*o.center, o.trunk_radius, o.height, o.material)
        if o.canopy is not None:
            self.canopy(o.canopy, at=o.center)

    def log(self, o: Log) -> None:
        p0 = (*o.start, self.ground(*o.start) + 0.8 * o.radius)
        p1 = (*o.end, self.ground(*o.end) + 0.8 * o.radius)
        self.add("log", "cylinder", p0, p1, o.material, o.truth, radius=o.radius)

    def branch(self, o: Branch) -> None:
        p0 = (o.start[0], o.start[1], self.ground(o.start[0], o.start[1]) + o.start[2])
        p1 = (o.end[0], o.end[1], self.ground(o.end[0], o.end[1]) + o.end[2])
        self.add(
            "branch",
            "cylinder",
            p0,
            p1,
            o.material,
            "overhanging",
            radius=o.radius,
            truth_high="harmless_overhang",
            split=self.h,
        )

    def bush(self, o: Bush) -> None:
        g = self.ground(*o.center)
        density = self.density(o)
        self.add(
            "bush",
            "ellipsoid",
            (*o.center, g + 0.9 * o.radii[2]),
            o.radii,
            o.material,
            "vegetation",
            yaw=math.radians(o.yaw_deg),
            density=density,
        )

    def box(self, o: Box) -> None:
        half = tuple(0.5 * s for s in o.size)
        g = self.ground(*o.center)
        self.add(
            "box",
            "box",
            (*o.center, g + o.base + half[2]),
            half,
            o.material,
            o.truth,
            yaw=math.radians(o.yaw_deg),
        )

    def puddle(self, o: Puddle) -> None:
        angles = np.linspace(0.0, 2.0 * np.pi, 12, endpoint=False)
        x, y = o.center
        rim = self.r.height_at(
            x + 1.05 * o.radius * np.cos(angles), y + 1.05 * o.radius * np.sin(angles)
        )
        level = float(np.nanmean(rim)) - 0.03
        r = 0.95 * o.radius
        self.add("puddle", "disk", (x, y, level), (r, r, 0.0), o.material, "none")


_BUILDERS = {
    Rock: "rock",
    Tree: "tree",
    Trunk: None,
    Log: "log",
    Canopy: "canopy",
    Branch: "branch",
    Bush: "bush",
    Box: "box",
    Puddle: "puddle",
}


def place_objects(
    objects,
    rasters: Rasters,
    ids: dict[str, int],
    densities: dict[str, float],
    vehicle_height: float,
) -> list[Placed]:
    """objects: (where, index, spec) triples, scatters expanded, grass left out."""
    p = _Placer(rasters, ids, densities, vehicle_height)
    for where, index, o in objects:
        p.where, p.index = where, index
        if isinstance(o, Trunk):
            p.trunk(*o.center, o.radius, o.height, o.material)
        else:
            getattr(p, _BUILDERS[type(o)])(o)
    return p.out

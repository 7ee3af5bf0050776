"""What a point truly is: the datasets' label ids mapped to the categories every metric uses.

The mappings are the project's evaluation mapping (``../shared/data/README.md``):

    SemanticKITTI  ground {40, 44, 48, 49, 60, 72}  vegetation {70}  ignored {0, 1}
                   solid {10-20, 30-32, 50, 51, 52, 71, 80, 81, 99, 252-259}
    RELLIS-3D      ground {1, 3, 10, 23, 33}  vegetation {19}  water {6, 31}
                   solid {4, 5, 8, 12, 15, 17, 18, 27, 34}  ignored {0, 7, 9}
    simulator      ground: returns from the terrain; vegetation: truth VEGETATION (the grass
                   layer, bushes, leaves); solid: truth INSURMOUNTABLE, OVERHANGING, STEP;
                   negative: truth NEGATIVE; overhead: truth HARMLESS_OVERHANG; hidden
                   rocks (truth TACTILE) are scored apart, per rock.

"Grass" is SemanticKITTI's terrain (72), RELLIS grass (3) and the simulator's grass layer: the
surface a robot drives on, where false-critical verdicts stop it for nothing. "Low
vegetation" is vegetation lower than ``low_vegetation_z`` in the sensor frame, the Patchwork
paper's 1.30 m under the sensor for KITTI: counted as ground by the second protocol, and as
drivable by the traversability score.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "KITTI_GRASS",
    "KITTI_GROUND",
    "KITTI_SOLID",
    "KITTI_VEGETATION",
    "RELLIS_GRASS",
    "RELLIS_GROUND",
    "RELLIS_SOLID",
    "RELLIS_VEGETATION",
    "RELLIS_WATER",
    "Truth",
    "rellis_truth",
    "semantickitti_truth",
    "sim_truth",
]

KITTI_GROUND = (40, 44, 48, 49, 60, 72)
KITTI_GRASS = (72,)
KITTI_VEGETATION = (70,)
KITTI_SOLID = (
    *range(10, 21),
    30,
    31,
    32,
    50,
    51,
    52,
    71,
    80,
    81,
    99,
    *range(252, 260),
)
RELLIS_GROUND = (1, 3, 10, 23, 33)
RELLIS_GRASS = (3,)
RELLIS_VEGETATION = (19,)
RELLIS_SOLID = (4, 5, 8, 12, 15, 17, 18, 27, 34)
RELLIS_WATER = (6, 31)


@dataclass
class Truth:
    """Per-point truth, every array (N,) bool aligned with the frame's points.

    ground: load-bearing surface; grass: the grass-covered part of it (or, in the simulator,
    the grass layer above it); vegetation: soft growth that is not ground; low_vegetation:
    the vegetation below ``low_vegetation_z``; solid: what must not be hit; water: not
    load-bearing; negative: inside a negative obstacle (simulator); overhanging: low
    branches (simulator); overhead: above the vehicle, harmless (simulator); ignored: not
    scored; tactile: to be pushed against, not avoided (simulator: rocks hidden in grass).
    ``instance``: (N,) int64 object id, -1 where none.
    """

    ground: np.ndarray
    grass: np.ndarray
    vegetation: np.ndarray
    low_vegetation: np.ndarray
    solid: np.ndarray
    water: np.ndarray
    negative: np.ndarray
    overhanging: np.ndarray
    overhead: np.ndarray
    ignored: np.ndarray
    instance: np.ndarray
    tactile: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.tactile is None:
            self.tactile = np.zeros_like(self.ground)

    def __len__(self) -> int:
        return int(self.ground.shape[0])

    @property
    def traversable(self) -> np.ndarray:
        """Ground plus drivable (low) vegetation: where the robot may put its wheels."""
        return (self.ground | self.low_vegetation) & ~self.ignored


def _empty(n: int) -> np.ndarray:
    return np.zeros(n, dtype=bool)


def _check(labels: np.ndarray, points: np.ndarray, what: str) -> tuple[np.ndarray, np.ndarray]:
    lab = np.asarray(labels)
    pts = np.asarray(points)
    if lab.ndim != 1 or pts.ndim != 2 or pts.shape[1] < 3 or lab.shape[0] != pts.shape[0]:
        raise ValueError(
            f"{what}: labels {lab.shape} and points {pts.shape} must be (N,) and (N, 3)"
        )
    return (lab.astype(np.uint32) & 0xFFFF).astype(np.int64), pts


def semantickitti_truth(labels, points, low_vegetation_z: float = -1.30) -> Truth:
    """Truth of a SemanticKITTI frame: labels (N,) uint32, points (N, 3) in the sensor frame."""
    cls, pts = _check(labels, points, "semantickitti_truth")
    n = cls.shape[0]
    vegetation = np.isin(cls, KITTI_VEGETATION)
    unknown = ~np.isin(cls, KITTI_GROUND + KITTI_VEGETATION + KITTI_SOLID)
    inst = (np.asarray(labels).astype(np.uint32) >> 16).astype(np.int64)
    solid = np.isin(cls, KITTI_SOLID)
    return Truth(
        ground=np.isin(cls, KITTI_GROUND),
        grass=np.isin(cls, KITTI_GRASS),
        vegetation=vegetation,
        low_vegetation=vegetation & (pts[:, 2] < low_vegetation_z),
        solid=solid,
        water=_empty(n),
        negative=_empty(n),
        overhanging=_empty(n),
        overhead=_empty(n),
        ignored=unknown,
        # things with an instance id; stuff (buildings, fences, trunks) has none
        instance=np.where(solid & (inst > 0), cls * 65536 + inst, -1),
    )


def rellis_truth(labels, points, low_vegetation_z: float = -1.30) -> Truth:
    """Truth of a RELLIS-3D frame (ontology ids in the low 16 bits). Grass is ground there, so
    low vegetation is only the bushes below ``low_vegetation_z``."""
    cls, pts = _check(labels, points, "rellis_truth")
    n = cls.shape[0]
    vegetation = np.isin(cls, RELLIS_VEGETATION)
    known = RELLIS_GROUND + RELLIS_VEGETATION + RELLIS_SOLID + RELLIS_WATER
    return Truth(
        ground=np.isin(cls, RELLIS_GROUND),
        grass=np.isin(cls, RELLIS_GRASS),
        vegetation=vegetation,
        low_vegetation=vegetation & (pts[:, 2] < low_vegetation_z),
        solid=np.isin(cls, RELLIS_SOLID),
        water=np.isin(cls, RELLIS_WATER),
        negative=_empty(n),
        overhanging=_empty(n),
        overhead=_empty(n),
        ignored=~np.isin(cls, known),
        instance=np.full(n, -1, dtype=np.int64),
    )


def sim_truth(scan, low_vegetation_z: float | None = None) -> Truth:
    """Truth of a simulated scan (``ug.sim.Scan``). Every return has a truth class, so nothing
    is ignored. Vegetation the simulator calls VEGETATION is drivable by its definition, so
    all of it is low vegetation unless ``low_vegetation_z`` (sensor frame) is given."""
    from undergrowth import Obstacle
    from undergrowth.sim.results import GRASS_LAYER, GROUND

    t = np.asarray(scan.truth)
    obj = np.asarray(scan.object)
    n = t.shape[0]
    vegetation = t == Obstacle.VEGETATION
    low = vegetation.copy()
    if low_vegetation_z is not None:
        low &= np.asarray(scan.points)[:, 2] < low_vegetation_z
    solid = np.isin(
        t, [Obstacle.TACTILE, Obstacle.INSURMOUNTABLE, Obstacle.OVERHANGING, Obstacle.STEP]
    )
    return Truth(
        ground=(obj == GROUND) & ~solid,  # a step's face is terrain but not driven on
        grass=obj == GRASS_LAYER,
        vegetation=vegetation,
        low_vegetation=low,
        solid=solid,
        water=_empty(n),
        negative=t == Obstacle.NEGATIVE,
        overhanging=t == Obstacle.OVERHANGING,
        overhead=t == Obstacle.HARMLESS_OVERHANG,
        ignored=_empty(n),
        instance=np.where(obj >= 0, obj.astype(np.int64), -1),
        tactile=t == Obstacle.TACTILE,
    )

"""undergrowth.sim: procedural off-road worlds, ray-cast sensors and ground truth.

    import undergrowth as ug
    world = ug.sim.load_scenario("forest_edge", seed=0)
    scan = world.scan(ug.sim.sensor("vlp16"), world.sensor_pose(), t=0.0)
    scan.points, scan.material, scan.truth, scan.column, scan.ring, scan.time
    truth = world.truth_map(resolution=0.2)   # .layers["obstacle"], ["ground_height"], .origin

The ray casting is C++ (``undergrowth._sim``, target ``cpp/sim``), never part of the core
library. Grass, bushes and canopies stop beams with Beer-Lambert statistics, seeded and
reproducible; every return carries its material and truth class (``ug.Obstacle``).

The names below load on first use, so ``import undergrowth`` stays quick.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from undergrowth.sim.materials import BUILTIN_MATERIALS, Material
    from undergrowth.sim.results import GRASS_LAYER, GROUND, Scan, TruthMap
    from undergrowth.sim.scenario import (
        load_scenario,
        scenario_spec,
        scenario_to_yaml,
        scenarios,
    )
    from undergrowth.sim.schema import Scenario, ScenarioError
    from undergrowth.sim.sensor_models import Sensor, sensor, sensors
    from undergrowth.sim.world import World

_EXPORTS = {
    "BUILTIN_MATERIALS": "materials",
    "Material": "materials",
    "GRASS_LAYER": "results",
    "GROUND": "results",
    "Scan": "results",
    "TruthMap": "results",
    "load_scenario": "scenario",
    "scenario_spec": "scenario",
    "scenario_to_yaml": "scenario",
    "scenarios": "scenario",
    "Scenario": "schema",
    "ScenarioError": "schema",
    "Sensor": "sensor_models",
    "sensor": "sensor_models",
    "sensors": "sensor_models",
    "World": "world",
}

__all__ = [
    "BUILTIN_MATERIALS",
    "GRASS_LAYER",
    "GROUND",
    "Material",
    "Scan",
    "Scenario",
    "ScenarioError",
    "Sensor",
    "TruthMap",
    "World",
    "load_scenario",
    "scenario_spec",
    "scenario_to_yaml",
    "scenarios",
    "sensor",
    "sensors",
]


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'undergrowth.sim' has no attribute '{name}'")
    value = getattr(importlib.import_module(f"undergrowth.sim.{module}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))

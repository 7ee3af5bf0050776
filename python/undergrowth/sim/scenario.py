"""Named, seeded scenarios: ``scenarios()``, ``load_scenario()``, and YAML files users write.

    world = load_scenario("forest_edge", seed=0)        # built-in (scenarios/*.yaml)
    world = load_scenario("my_world.yaml", seed=3)      # a file (schema: undergrowth.sim.schema)
    world = load_scenario("random", seed=3, difficulty=0.5)   # or "random:0.5"

The seed draws the terrain noise and the scattered objects, and is the default seed of the
world's scans. A bad file raises :class:`ScenarioError` naming the file and the key.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from pydantic import ValidationError

from undergrowth.config import Config, parse_yaml
from undergrowth.sim.materials import material_table
from undergrowth.sim.objects import place_objects
from undergrowth.sim.random_scenario import random_spec
from undergrowth.sim.scatter import expand_scatter
from undergrowth.sim.schema import Scenario, ScenarioError
from undergrowth.sim.schema_objects import Grass, Puddle
from undergrowth.sim.terrain import build_terrain
from undergrowth.sim.world import World

__all__ = ["load_scenario", "scenario_spec", "scenario_to_yaml", "scenarios"]

_TAGS = {
    "ditch",
    "hole",
    "step",
    "puddle",
    "rock",
    "tree",
    "trunk",
    "log",
    "canopy",
    "branch",
    "bush",
    "grass",
    "box",
    "scatter",
}


def _builtin() -> dict[str, Any]:
    folder = resources.files("undergrowth.sim") / "scenarios"
    return {p.name[: -len(".yaml")]: p for p in folder.iterdir() if p.name.endswith(".yaml")}


def scenarios() -> list[str]:
    """Names of the built-in scenarios (``random`` takes a difficulty: ``random:0.7``)."""
    return sorted(_builtin()) + ["random"]


def _key(loc: tuple[Any, ...]) -> str:
    out = ""
    for i, part in enumerate(loc):
        if isinstance(part, int):
            out += f"[{part}]"
        elif part in _TAGS and i > 0 and isinstance(loc[i - 1], int):
            continue  # the discriminated union's branch: the entry's type
        else:
            out += f".{part}" if out else str(part)
    return out or "(top level)"


def _describe(err: ValidationError) -> str:
    lines = []
    for e in err.errors():
        key = _key(e["loc"])
        if e["type"] == "extra_forbidden":
            lines.append(f"{key}: unknown key")
        elif e["type"] == "missing":
            lines.append(f"{key}: missing (required)")
        else:
            lines.append(f"{key}: {e['msg']} (got {e.get('input')!r})")
    return "; ".join(lines)


def parse_scenario(data: Any, source: str) -> Scenario:
    """A validated scenario from a mapping (as read from YAML); ScenarioError names the key."""
    if not isinstance(data, dict):
        raise ScenarioError(
            f"{source}: a scenario must be a mapping of keys, got {type(data).__name__}"
        )
    try:
        return Scenario.model_validate(data)
    except ValidationError as e:
        raise ScenarioError(f"{source}: {_describe(e)}") from None


def scenario_spec(
    name_or_path: str | os.PathLike[str] | Mapping[str, Any],
    seed: int = 0,
    difficulty: float | None = None,
) -> tuple[Scenario, str]:
    """The validated scenario and where it came from (file name, 'random' or '<mapping>')."""
    if isinstance(name_or_path, Mapping):
        return parse_scenario(dict(name_or_path), "<mapping>"), "<mapping>"
    name = os.fspath(name_or_path)
    if name == "random" or name.startswith("random:"):
        if ":" in name:
            try:
                difficulty = float(name.split(":", 1)[1])
            except ValueError:
                raise ScenarioError(
                    f"{name}: write random:D with a difficulty D in [0, 1]"
                ) from None
        d = 0.5 if difficulty is None else float(difficulty)
        if not 0.0 <= d <= 1.0:
            raise ScenarioError(f"random: difficulty must be in [0, 1], got {d}")
        return parse_scenario(random_spec(seed, d), "random"), "random"
    builtin = _builtin()
    if name in builtin:
        source, text = f"{name}.yaml", builtin[name].read_text()
    elif name.endswith((".yaml", ".yml")) or os.sep in name:
        path = Path(name)
        try:
            source, text = str(path), path.read_text(encoding="utf-8")
        except OSError as e:
            raise ScenarioError(f"{path}: cannot read scenario ({e.strerror})") from None
        except UnicodeDecodeError as e:
            raise ScenarioError(
                f"{path}: not a YAML text file (not UTF-8 at byte {e.start})"
            ) from None
    else:
        raise ScenarioError(
            f"unknown scenario '{name}'; choose from {', '.join(scenarios())} or give a .yaml file"
        )
    data = parse_yaml(text, source, ScenarioError)
    return parse_scenario(data, source), source


def scenario_to_yaml(spec: Scenario) -> str:
    """YAML text that loads back to the same scenario."""
    return yaml.safe_dump(spec.model_dump(mode="json", exclude_defaults=True), sort_keys=False)


def load_scenario(
    name_or_path: str | os.PathLike[str] | Mapping[str, Any],
    seed: int = 0,
    *,
    difficulty: float | None = None,
    config: Config | None = None,
) -> World:
    """A world from a built-in name, a YAML file, ``random[:difficulty]`` or a mapping with
    the keys of a scenario file (a world made in code).

    config: the robot (``vehicle.*`` sets the truth: heights over the robot are harmless,
    steps over ``max_step`` are STEP; ``mount.*`` places the sensor); default RAVON."""
    spec, source = scenario_spec(name_or_path, seed, difficulty)
    try:
        return build_world(spec, seed, config)
    except ScenarioError as e:
        raise ScenarioError(f"{source}: {e}") from None


def build_world(spec: Scenario, seed: int = 0, config: Config | None = None) -> World:
    """The world of a validated scenario."""
    cfg = Config() if config is None else config
    table = material_table({k: v.model_dump() for k, v in spec.materials.items()})
    ids = {m.name: i for i, m in enumerate(table)}
    densities = {m.name: m.density for m in table}
    _check_materials(spec, ids)
    grass = [o for o in spec.objects if isinstance(o, Grass)]
    rasters = build_terrain(
        spec, grass, ids, densities, cfg.vehicle, np.random.default_rng([seed, 0])
    )
    objects = [o for o in expand_scatter(spec, seed) if not isinstance(o[2], Grass)]
    objects += [
        (f"features[{i}]", -1, f) for i, f in enumerate(spec.features) if isinstance(f, Puddle)
    ]
    placed = place_objects(objects, rasters, ids, densities, cfg.vehicle.height)
    world = World(
        name=spec.name,
        description=spec.description,
        seed=seed,
        spec=spec,
        materials=tuple(ids),
        reflectivity=np.array([m.reflectivity for m in table]),
        rasters=rasters,
        objects=placed,
        config=cfg,
        start=np.eye(4),
        goal=None if spec.goal is None else np.array(spec.goal, dtype=float),
        path=None if spec.trail is None else np.array(spec.trail.points, dtype=float),
        return_probability=np.array([m.return_probability for m in table]),
    )
    x, y = spec.start.position
    try:
        world.start = world.vehicle_pose(x, y, spec.start.yaw_deg)
    except ValueError as e:
        raise ScenarioError(f"start.position: {e}") from None
    return world


def _check_materials(spec: Scenario, ids: dict[str, int]) -> None:
    known = ", ".join(ids)
    if spec.terrain.material not in ids:
        raise ScenarioError(
            f"terrain.material: unknown material '{spec.terrain.material}'; known: {known}"
        )
    for i, o in enumerate(spec.objects):
        if isinstance(o, Grass) and o.material not in ids:
            raise ScenarioError(
                f"objects[{i}].material: unknown material '{o.material}'; known: {known}"
            )
    if not math.isfinite(sum(spec.extent)):
        raise ScenarioError("extent: must be finite")

"""Materials of simulated returns: what stops a beam, how often a surface answers.

Every return carries the id of its material: an index into ``World.materials``. The built-in
table comes first, in this order; a scenario may change their values or add materials.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["BUILTIN_MATERIALS", "Material", "material_table"]


@dataclass(frozen=True)
class Material:
    """density [1/m]: Beer-Lambert density of permeable objects made of it (0: solid);
    return_probability: chance that a surface of it returns a beam (water: specular, low);
    reflectivity: 0..1, written as the remission of KITTI files."""

    name: str
    density: float = 0.0
    return_probability: float = 1.0
    reflectivity: float = 0.5


#: The built-in materials, ids 0..6.
BUILTIN_MATERIALS = (
    Material("soil", reflectivity=0.3),
    Material("rock", reflectivity=0.45),
    Material("wood", reflectivity=0.35),
    Material("leaves", density=0.8, reflectivity=0.55),  # tree canopies
    Material("bush", density=2.5, reflectivity=0.5),  # dense shrubs
    Material("grass", density=1.0, reflectivity=0.45),  # tall grass, partly penetrable
    Material("water", return_probability=0.2, reflectivity=0.05),  # puddles: mostly specular
)


def material_table(overrides: dict[str, dict[str, float]] | None = None) -> list[Material]:
    """The built-in table with a scenario's changes applied and its new materials appended."""
    table = {m.name: m for m in BUILTIN_MATERIALS}
    for name, values in (overrides or {}).items():
        base = table.get(name, Material(name))
        table[name] = Material(name, **{**base.__dict__, **values, "name": name})
    if len(table) > 255:
        raise ValueError("at most 255 materials")
    return list(table.values())

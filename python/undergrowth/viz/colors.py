"""One palette for every picture: per PointClass and per Obstacle value (RGB in 0..1)."""

from __future__ import annotations

import numpy as np

#: PointClass value -> (name, hex colour)
CLASS_COLORS = {
    0: ("unknown", "#9e9e9e"),
    1: ("ground", "#8d6e63"),
    2: ("beneath ground", "#1e88e5"),
    3: ("near ground", "#9ccc65"),
    4: ("far ground", "#fb8c00"),
    5: ("sky", "#4fc3f7"),
}

#: Obstacle value -> (name, hex colour)
OBSTACLE_COLORS = {
    0: ("none", "#bdbdbd"),
    1: ("vegetation", "#43a047"),
    2: ("tactile", "#ffb300"),
    3: ("insurmountable", "#e53935"),
    4: ("overhanging", "#8e24aa"),
    5: ("harmless overhang", "#90caf9"),
    6: ("negative", "#283593"),
    7: ("step", "#6d4c41"),
}


def _rgb(hex_colour: str) -> tuple[float, float, float]:
    h = hex_colour.lstrip("#")
    return tuple(int(h[i : i + 2], 16) / 255.0 for i in (0, 2, 4))  # type: ignore[return-value]


def colors_of(values: np.ndarray, table: dict[int, tuple[str, str]]) -> np.ndarray:
    """(N, 3) RGB per value; unknown values get the colour of 0."""
    lut = np.array([_rgb(table.get(i, table[0])[1]) for i in range(256)])
    return lut[np.asarray(values, dtype=np.uint8)]

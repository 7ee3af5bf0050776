"""Truth maps of simulated worlds: known-answer cells, ground height, grid conventions."""

from __future__ import annotations

import numpy as np
import pytest

import undergrowth as ug

OB = ug.Obstacle


def world(seed: int = 0, **keys):
    """A flat 40 m x 40 m world (no terrain noise) with the scenario keys given."""
    spec = {"name": "test", "extent": [-20, 20, -20, 20], "terrain": {"resolution": 0.1}}
    return ug.sim.load_scenario({**spec, **keys}, seed)


def grass(height, density, center=(0.0, 0.0), size=(40.0, 40.0)) -> dict:
    area = {"center": list(center), "size": list(size)}
    return {
        "type": "grass",
        "area": area,
        "height": height,
        "density": density,
        "height_noise": 0.0,
    }


@pytest.fixture(scope="module")
def scene():
    return world(
        terrain={"resolution": 0.1, "slope_deg": 10.0, "slope_direction_deg": 90.0},
        features=[
            {"type": "ditch", "points": [[5, -15], [5, 15]], "width": 1.2, "depth": 0.8},
            {"type": "ditch", "points": [[9, -15], [9, 15]], "width": 0.3, "depth": 0.1},
            {"type": "step", "center": [-10, 0], "size": [4, 4], "height": 0.5},
            {"type": "step", "center": [-10, 10], "size": [4, 4], "height": 0.2},
        ],
        objects=[
            {"type": "rock", "center": [2.0, 3.0], "size": [0.6, 0.6, 0.5]},
            {"type": "rock", "center": [14.0, -14.0], "size": [2.0, 2.0, 2.6], "height": 2.5},
            {"type": "tree", "center": [-4.0, -8.0], "canopy": {"radii": [3, 3, 2], "base": 3}},
            {"type": "canopy", "center": [12.0, 8.0], "radii": [2, 2, 1.5], "base": 1.0},
            {"type": "branch", "start": [-15, 5, 1.0], "end": [-12, 5, 1.0], "radius": 0.03},
            {"type": "bush", "center": [0.0, -14.0]},
            grass(0.4, 1.0, center=(15.0, 0.0), size=(6.0, 6.0)),
        ],
    )


@pytest.fixture(scope="module")
def truth(scene):
    return scene.truth_map(resolution=0.2)


def test_grid_conventions(scene, truth):
    assert truth.resolution == 0.2
    assert truth.shape == (200, 200)  # rows = y, columns = x
    np.testing.assert_array_equal(truth.origin, [-20.0, -20.0])  # corner of cell [0, 0]
    assert truth.index(-19.95, 19.95) == (199, 0)
    assert truth.layers["obstacle"].dtype == np.uint8
    assert set(truth.layers) >= {"obstacle", "ground_height", "vegetation_height", "surface_height"}


def test_known_cells(truth):
    def at(x, y):
        return int(truth.at("obstacle", x, y))

    assert at(2.0, 3.0) == OB.TACTILE
    assert at(3.0, 3.0) == OB.NONE
    assert at(5.0, 0.0) == OB.NEGATIVE  # 1.2 m wide, 0.8 m deep: beyond the wheels
    assert at(9.0, 0.0) == OB.NONE  # 0.3 m rill: narrower than half a wheel
    assert at(14.0, -14.0) == OB.INSURMOUNTABLE  # a boulder taller than the robot
    assert at(-4.0, -8.0) == OB.INSURMOUNTABLE  # the trunk
    assert at(-6.5, -8.0) == OB.HARMLESS_OVERHANG  # its canopy, 3 m up
    assert at(12.0, 8.0) == OB.VEGETATION  # a canopy hanging to 1 m
    assert at(-13.5, 5.0) == OB.OVERHANGING  # a 6 cm branch at 1 m
    assert at(0.0, -14.0) == OB.VEGETATION  # the bush
    assert at(15.0, 0.0) == OB.VEGETATION  # grass
    assert at(-12.05, 0.0) == OB.STEP  # the 0.5 m ledge's face ...
    assert at(-10.0, 0.0) == OB.NONE  # ... its top is ground
    assert at(-12.05, 10.0) == OB.NONE  # a 0.2 m step is within RAVON's 0.3 m


def test_ground_height_of_the_slope(scene, truth):
    rows, cols = truth.shape
    yc = truth.origin[1] + (np.arange(rows) + 0.5) * truth.resolution
    expected = np.tan(np.radians(10.0)) * yc
    ground = truth.layers["ground_height"]
    # Columns away from the features: the plane z = tan(10 deg) y.
    np.testing.assert_allclose(ground[:, 160], expected, atol=1e-4)
    assert ground[100, 125] == pytest.approx(np.tan(np.radians(10.0)) * 0.1 - 0.8, abs=1e-3)
    assert truth.at("vegetation_height", 15.0, 0.0) == pytest.approx(0.4, abs=1e-6)
    assert truth.at("surface_height", 2.0, 3.0) > truth.at("ground_height", 2.0, 3.0) + 0.3
    np.testing.assert_allclose(
        scene.height(10.0, [0.0, 5.0]), np.tan(np.radians(10.0)) * np.array([0.0, 5.0]), atol=1e-5
    )


def test_worst_class_wins_and_resolution_is_checked(scene):
    coarse = scene.truth_map(resolution=1.0)
    assert int(coarse.at("obstacle", -4.0, -8.0)) == OB.INSURMOUNTABLE  # trunk over canopy
    with pytest.raises(ValueError, match="resolution"):
        scene.truth_map(resolution=0.0)

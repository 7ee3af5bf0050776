"""Scans of simulated worlds: geometry, frames, labels, reproducibility, noise and dropout."""

from __future__ import annotations

import numpy as np
import pytest

import undergrowth as ug
from undergrowth.sim.poses import pose_from_rpy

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


def three_sigma(p: float, n: int) -> float:
    return 3.0 * np.sqrt(p * (1.0 - p) / n)


@pytest.fixture(scope="module")
def flat():
    return world()


def test_flat_ground_in_the_sensor_frame(flat):
    s = ug.sim.sensor("vlp16", range_noise=0.0, dropout=0.0, max_range=18.0)
    scan = flat.scan(s, pose_from_rpy(1.0, -2.0, 1.5, yaw=0.7))
    down = s.elevation_deg < 0
    reach = 1.5 / np.sin(np.radians(-s.elevation_deg[down])) <= 18.0
    assert len(scan) == reach.sum() * s.columns  # every beam that reaches the ground returns
    np.testing.assert_allclose(scan.points[:, 2], -1.5, atol=1e-4)
    np.testing.assert_allclose(scan.world_points()[:, 2], 0.0, atol=1e-4)
    np.testing.assert_allclose(np.linalg.norm(scan.points, axis=1), scan.range, rtol=1e-5)
    assert set(np.unique(scan.object)) == {ug.sim.GROUND}
    assert np.all(scan.truth == OB.NONE)
    assert scan.points.dtype == np.float32 and scan.column.dtype == np.int32
    assert scan.ring.min() >= 8 and scan.ring.max() <= 15  # ring 0 is the top beam
    # Column c looks at azimuth pi - 2 pi c / columns: column 900 straight ahead.
    ahead = scan.column == 900
    np.testing.assert_allclose(
        np.arctan2(scan.points[ahead, 1], scan.points[ahead, 0]), 0, atol=1e-5
    )
    np.testing.assert_allclose(scan.time[ahead], 0.05, atol=1e-9)


def test_every_material_is_the_worlds_and_truth_is_an_obstacle_class():
    w = ug.sim.load_scenario("forest_edge")
    scan = w.scan("os1_64")
    assert scan.materials == w.materials
    assert scan.material.max() < len(w.materials)
    used = {w.materials[m] for m in np.unique(scan.material)}
    assert {"soil", "grass", "wood", "leaves", "bush"} <= used
    assert set(np.unique(scan.truth)) <= {int(o) for o in OB.__members__.values()}
    # Returns of objects carry that object's material.
    solid = scan.object >= 0
    assert np.all(
        [
            w.objects[k].material == m
            for k, m in zip(scan.object[solid][:500], scan.material[solid][:500], strict=True)
        ]
    )


def test_same_seed_is_bit_identical_other_seed_changes_the_vegetation():
    w = world(objects=[grass(0.5, 2.0)])
    a = w.scan("os1_64", seed=4)
    b = w.scan("os1_64", seed=4)
    for key in ("points", "material", "truth", "column", "ring", "time", "range", "object"):
        assert getattr(a, key).tobytes() == getattr(b, key).tobytes(), key
    c = w.scan("os1_64", seed=5)
    assert c.points.tobytes() != a.points.tobytes()
    assert (
        abs(np.mean(c.object == ug.sim.GRASS_LAYER) - np.mean(a.object == ug.sim.GRASS_LAYER))
        < 0.02
    )


def test_grass_slab_stops_beams_with_beer_lambert():
    h, density, n = 0.5, 1.6, 10000
    w = world(objects=[grass(h, density)])
    rng = np.random.default_rng(0)
    origins = np.column_stack([rng.uniform(-15, 15, n), rng.uniform(-15, 15, n), np.full(n, 3.0)])
    hit = w.cast(origins, np.tile([0.0, 0.0, -1.0], (n, 1)), key=3)
    in_grass = hit["object"] == ug.sim.GRASS_LAYER
    expected = 1.0 - np.exp(-density * h)
    assert abs(in_grass.mean() - expected) < three_sigma(expected, n)
    depth = hit["t"][in_grass] - (3.0 - h)  # below the grass top [m]
    assert depth.min() >= -1e-6 and depth.max() <= h + 1e-6
    # Of the beams that stop in it, those within the top d [m]: (1 - e^-sd) / (1 - e^-sh).
    d = 0.2
    share = (1 - np.exp(-density * d)) / expected
    assert abs(np.mean(depth <= d) - share) < three_sigma(share, int(in_grass.sum()))
    assert np.all(hit["truth"][in_grass] == OB.VEGETATION)
    assert np.all(hit["object"][~in_grass] == ug.sim.GROUND)


def test_dropout_and_range_noise_statistics(flat):
    s = ug.sim.sensor("os1_64", dropout=0.3, range_noise=0.04, max_range=15.0)
    scan = flat.scan(s, pose_from_rpy(0.0, 0.0, 2.0))
    down = np.sin(np.radians(-s.elevation_deg)) * 15.0 >= 2.0
    n = down.sum() * s.columns
    assert abs(len(scan) / n - 0.7) < three_sigma(0.7, n)
    err = scan.range - 2.0 / np.sin(np.radians(-s.elevation_deg[scan.ring]))
    assert abs(err.mean()) < 3 * 0.04 / np.sqrt(len(scan))
    assert err.std() == pytest.approx(0.04, rel=0.05)


def test_panned_lms291_scans_one_vertical_plane_per_time():
    w = world()
    s = ug.sim.sensor("ravon_lms291_pan", range_noise=0.0)
    pose = w.sensor_pose()
    one = w.scan(s, pose, t=0.25)  # pan +65 deg
    assert np.all(one.column == 0)
    far = np.hypot(one.points[:, 0], one.points[:, 1]) > 0.5
    np.testing.assert_allclose(
        np.degrees(np.arctan2(one.points[far, 1], one.points[far, 0])), 65.0, atol=1e-3
    )
    sweep = w.sweep(s, pose)
    assert np.array_equal(np.unique(sweep.column), np.arange(75))  # 75 scans in one pan cycle
    pans = np.degrees([sweep.pan[sweep.column == k][0] for k in range(75)])
    assert pans.max() == pytest.approx(65.0, abs=3.5) and pans.min() == pytest.approx(
        -65.0, abs=3.5
    )


def test_labelled_returns_of_a_rock_a_ditch_and_branches():
    w = world(
        features=[{"type": "ditch", "points": [[8, -10], [8, 10]], "width": 1.5, "depth": 1.0}],
        objects=[
            {"type": "rock", "center": [4.0, 0.0], "size": [0.8, 0.8, 0.6]},
            {"type": "branch", "start": [3.0, 3.0, 1.2], "end": [3.0, 5.0, 1.2], "radius": 0.05},
            {"type": "branch", "start": [6.0, -5.0, 2.6], "end": [6.0, -3.0, 2.6], "radius": 0.05},
        ],
    )
    lms = ug.sim.sensor("ravon_lms291_pan")
    ahead = w.scan(lms, w.sensor_pose(), t=0.0)
    assert np.any(ahead.truth == OB.TACTILE)
    beyond = ahead.world_points()[:, 0] > 7.5
    assert np.any(ahead.truth[beyond] == OB.NEGATIVE)
    assert np.all(ahead.truth[ahead.object == 0] == OB.TACTILE)
    o128 = w.scan("os1_128")
    assert np.all(o128.truth[o128.object == 1] == OB.OVERHANGING)
    assert np.all(o128.truth[o128.object == 2] == OB.HARMLESS_OVERHANG)
    assert np.any(o128.object == 1) and np.any(o128.object == 2)


def test_bad_pose_and_time_are_rejected(flat):
    with pytest.raises(ValueError, match="pose"):
        flat.scan("vlp16", np.eye(3))
    bad = np.eye(4)
    bad[0, 0] = 2.0
    with pytest.raises(ValueError, match="rotation"):
        flat.scan("vlp16", bad)
    with pytest.raises(ValueError, match="t: must be finite"):
        flat.scan("vlp16", t=float("nan"))

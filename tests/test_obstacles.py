"""The full verdict of the scan analysis (paper Sec. V-B..D): obstacle, critical, rating,
cluster, roughness, on known-answer scenes, for the paper's line scanner and for one column of
spinning multi-beam LiDARs."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import undergrowth as ug
from undergrowth.synthetic import synthetic_scan

OB = ug.Obstacle
SENSORS = ["lms291", "hdl64", "os1_64", "vlp16"]
SEEDS = range(6)


@pytest.fixture(scope="module")
def analyzer() -> ug.ScanAnalyzer:
    return ug.ScanAnalyzer()


def run(analyzer, name, beams="lms291", seed=0):
    scan = synthetic_scan(name, seed=seed, beams=beams)
    return scan, analyzer.analyze_scan(scan.points, scan.sensor)


def share(mask_values, wanted) -> float:
    return float(np.mean(np.isin(mask_values, list(wanted)))) if len(mask_values) else 0.0


@pytest.mark.parametrize("beams", SENSORS)
def test_rock_is_tactile_not_vegetation(analyzer, beams):
    for name in ("rock", "wide_rock"):  # wide_rock: Eq. 1 alone climbs onto its flat top
        for seed in SEEDS:
            scan, res = run(analyzer, name, beams, seed)
            rock = scan.is_material("rock") & (scan.points[:, 2] > 0.15)
            assert rock.sum() >= 2
            assert share(res.obstacle[rock], {OB.TACTILE}) >= 0.9, (name, seed)
            assert not np.any(res.obstacle[rock] == OB.VEGETATION)
            assert not res.critical[scan.is_material("terrain")].any()


@pytest.mark.parametrize("beams", ["lms291", "hdl64", "os1_64"])
def test_penetrable_grass_is_vegetation_and_never_critical(analyzer, beams):
    veg = 0
    judged = 0
    for seed in SEEDS:
        scan, res = run(analyzer, "grass", beams, seed)
        grass = scan.is_material("grass")
        assert not res.critical[grass | scan.is_material("terrain")].any(), seed
        obstacles = res.obstacle[grass][res.obstacle[grass] != OB.NONE]
        veg += int(np.sum(obstacles == OB.VEGETATION))
        judged += len(obstacles)
        terrain = scan.is_material("terrain") & (scan.s > 2.0) & (scan.s < 14.0)
        assert np.all(res.label[terrain] == ug.PointClass.GROUND)  # ground found beneath
        assert np.all(res.rating[grass] < 0.5) or beams != "lms291"
    assert veg / judged >= (0.9 if beams == "lms291" else 0.85)


@pytest.mark.parametrize("beams", SENSORS)
def test_trunk_under_a_canopy_is_insurmountable(analyzer, beams):
    for seed in SEEDS:
        scan, res = run(analyzer, "tree", beams, seed)
        trunk = scan.is_material("wood") & (scan.points[:, 2] > 0.35) & (scan.points[:, 2] < 1.9)
        assert share(res.obstacle[trunk], {OB.INSURMOUNTABLE}) >= 0.9
        assert np.all(res.rating[trunk & (res.obstacle == OB.INSURMOUNTABLE)] == 1.0)
        canopy = scan.is_material("canopy")
        assert not res.critical[canopy].any()


@pytest.mark.parametrize("beams", ["lms291", "hdl64", "os1_64"])
def test_branch_at_one_metre_overhangs(analyzer, beams):
    for seed in SEEDS:
        scan, res = run(analyzer, "branch", beams, seed)
        branch = scan.is_material("branch")
        assert np.all(res.obstacle[branch] == OB.OVERHANGING)
        assert np.all(res.critical[branch])
        assert not res.critical[~branch].any()


@pytest.mark.parametrize("beams", SENSORS)
def test_branch_above_the_robot_is_not_critical(analyzer, beams):
    scan, res = run(analyzer, "high_branch", beams)
    assert not res.critical.any()
    branch = scan.is_material("branch")
    # A lone return (a VLP-16 beam on a 10 cm branch) is DBSCAN noise: no obstacle at all.
    assert np.all(np.isin(res.obstacle[branch], [OB.HARMLESS_OVERHANG, OB.NONE]))
    if beams != "vlp16":
        assert np.all(res.obstacle[branch] == OB.HARMLESS_OVERHANG)


@pytest.mark.parametrize("beams", SENSORS)
def test_ditch_is_negative_and_critical(analyzer, beams):
    scan, res = run(analyzer, "ditch", beams)
    wall = (scan.s > 7.1) & (scan.s < 7.3) & (scan.points[:, 2] < -0.05)
    assert wall.sum() >= 1
    assert np.all(res.obstacle[wall] == OB.NEGATIVE)
    assert np.all(res.critical[wall])
    assert not res.critical[(scan.s < 5.0) | (scan.s > 8.0)].any()


@pytest.mark.parametrize("beams", SENSORS)
def test_seventy_degree_wall_is_critical(analyzer, beams):
    scan, res = run(analyzer, "wall", beams)
    wall = scan.is_material("wall") & (scan.points[:, 2] > 0.35) & (scan.points[:, 2] < 1.9)
    assert share(res.obstacle[wall], {OB.INSURMOUNTABLE}) >= 0.9
    assert res.critical[wall].mean() >= 0.9


@pytest.mark.parametrize("beams", SENSORS)
def test_ledge_is_a_step(analyzer, beams):
    scan, res = run(analyzer, "ledge", beams)
    face = (np.abs(scan.s - 6.0) < 0.05) & (scan.points[:, 2] > 0.15)
    assert face.sum() >= 1
    assert np.all(res.obstacle[face] == OB.STEP)
    assert not res.critical[scan.s > 6.6].any()  # the raised ground beyond is ground


def test_roughness_orders_smooth_and_rough_ground(analyzer):
    _, smooth = run(analyzer, "flat")
    _, rough = run(analyzer, "rough")
    assert len(smooth.roughness) >= 5 and len(rough.roughness) >= 5
    assert np.max(smooth.roughness["variance"]) < 1e-6
    assert np.median(rough.roughness["variance"]) > 1e-4
    w = rough.roughness
    assert np.all(w["s_end"] - w["s_begin"] <= 2.4 + 1e-5)  # one vehicle length each
    assert np.all(np.diff(w["s_begin"]) > 0)  # overlapping windows, in order
    ground = rough.label == ug.PointClass.GROUND
    assert np.mean(rough.rating[ground]) > np.mean(smooth.rating[smooth.label == 1]) + 0.05
    assert np.all(rough.rating[ground] < 0.5)


def test_ramp_window_slope(analyzer):
    _, res = run(analyzer, "ramp")
    on_ramp = (res.roughness["s_begin"] > 4.5) & (res.roughness["s_end"] < 11.5)
    assert on_ramp.any()
    np.testing.assert_allclose(res.roughness["slope"][on_ramp], np.radians(20.0), atol=1e-3)


def test_clusters_group_one_object(analyzer):
    scan, res = run(analyzer, "tree")
    trunk = scan.is_material("wood") & (res.obstacle == OB.INSURMOUNTABLE)
    assert len(np.unique(res.cluster[trunk])) == 1
    assert np.all(res.cluster[res.label == ug.PointClass.GROUND] == -1)
    scan, res = run(analyzer, "rock")
    rock = scan.is_material("rock") & (res.obstacle == OB.TACTILE)
    assert len(np.unique(res.cluster[rock])) == 1 and res.cluster[rock][0] >= 0


def test_rating_bands(analyzer):
    for name in ("rock", "grass", "tree", "ditch", "flat"):
        _, res = run(analyzer, name)
        assert np.all(res.rating[res.critical] == 1.0)
        tactile = res.obstacle == OB.TACTILE
        assert np.all((res.rating[tactile] >= 0.5) & (res.rating[tactile] < 1.0))
        veg = res.obstacle == OB.VEGETATION
        assert np.all((res.rating[veg] > 0.0) & (res.rating[veg] < 0.5))
        harmless = np.isin(res.obstacle, [OB.HARMLESS_OVERHANG])
        assert np.all(res.rating[harmless] == 0.0)


def test_bumper_height_decides_between_tactile_and_overhanging():
    cfg = ug.Config()
    cfg.vehicle.bumper_top = 1.2  # a bumper reaching above the 1.0 m branch
    scan = synthetic_scan("branch")
    res = ug.ScanAnalyzer(cfg).analyze_scan(scan.points, scan.sensor)
    branch = scan.is_material("branch")
    assert not res.critical[branch].any()
    assert np.all(np.isin(res.obstacle[branch], [OB.TACTILE, OB.VEGETATION]))


def test_beam_spacing_can_be_given(analyzer):
    cfg = ug.Config()
    cfg.vegetation.beam_spacing_deg = 0.5
    scan = synthetic_scan("rock")
    given_res = ug.ScanAnalyzer(cfg).analyze_scan(scan.points, scan.sensor)
    est_res = analyzer.analyze_scan(scan.points, scan.sensor)
    np.testing.assert_array_equal(given_res.obstacle, est_res.obstacle)


# ---- properties ------------------------------------------------------------------------------

CRITICAL = [int(o) for o in ug.CRITICAL_OBSTACLES]
coords = st.floats(-25.0, 25.0, allow_nan=False, width=32)


@settings(max_examples=80, deadline=None)
@given(points=arrays(np.float64, st.tuples(st.integers(0, 400), st.just(3)), elements=coords))
def test_random_scans_keep_the_verdict_consistent(points):
    a = ug.ScanAnalyzer()
    for res in (a.analyze_scan(points, [0.5, 0.0, 1.4]), a.analyze_cloud(points, [0.5, 0, 1.4])):
        np.testing.assert_array_equal(res.critical, np.isin(res.obstacle, CRITICAL))
        assert np.all((res.rating >= 0.0) & (res.rating <= 1.0))
        assert np.all(res.rating[res.critical] == 1.0)
        unknown = res.label == ug.PointClass.UNKNOWN
        assert np.all(res.obstacle[unknown] == OB.NONE)
        sky = res.label == ug.PointClass.SKY
        assert not res.critical[sky].any()
        clustered = res.cluster >= 0
        assert np.all(res.obstacle[clustered] != OB.NONE) or not clustered.any()


# Measured over 500 seeds (python bench/rates.py): scans of 0.6 m grass with any critical
# point: LMS291 0.8 %, HDL-64 0.0 %, OS1-64 2.8 %, VLP-16 12.8 %. Where grass stops every beam
# of a sparse column, a single scan cannot tell its canopy from raised ground or a hole.
GRASS_CRITICAL_RATE = {"lms291": 0.03, "hdl64": 0.03, "os1_64": 0.06, "vlp16": 0.2}


@pytest.mark.parametrize("beams", SENSORS)
def test_grass_rarely_yields_a_critical_point(beams):
    a = ug.ScanAnalyzer()
    seeds = range(1000, 1200)  # not the seeds the rules were developed on
    hits = 0
    for seed in seeds:
        scan = synthetic_scan("grass", seed=seed, beams=beams)
        hits += bool(a.analyze_scan(scan.points, scan.sensor).critical.any())
    assert hits / len(seeds) <= GRASS_CRITICAL_RATE[beams]


def _drive_frames(spec, seed, xs, sensor="hdl64"):
    """Whole HDL-64 frames at RAVON's mount from x = xs along y = 0 of a simulated world."""
    world = ug.sim.load_scenario(spec, seed)
    s = ug.sim.sensor(sensor)
    a = ug.ScanAnalyzer(world.config)
    for x in xs:
        vehicle = world.vehicle_pose(x, 0.0, 0.0)
        vs = np.linalg.inv(vehicle) @ world.sensor_pose(vehicle)
        scan = world.scan(s, world.sensor_pose(vehicle), 0.0)
        pts = scan.points @ vs[:3, :3].T + vs[:3, 3]
        yield scan, pts, a.analyze_cloud(pts, vs[:3, 3], column=scan.column)


def test_gaps_behind_tall_grass_are_not_holes():
    # Tall dense grass: the surface rides on grass tops, beams between them reach the ground,
    # and the grass shadows long gaps. A far return lying on or in the grass, no lower than the
    # ground seen through it before the gap, is no hole (FlagHoles in terrain.cpp).
    spec = {
        "name": "meadow",  # wider than the 20 m the analysis looks: no edge of the grass in view
        "extent": [-25, 45, -25, 25],
        "terrain": {"resolution": 0.1},
        "objects": [grass_area(0.55, 1.2, center=(10, 0), size=(70, 50), noise=0.3)],
    }
    negative = total = 0
    for _, pts, res in _drive_frames(spec, 3, xs=[0.0, 4.0, 8.0]):
        near = np.hypot(pts[:, 0], pts[:, 1]) < 15.0
        negative += int(np.sum(res.obstacle[near] == OB.NEGATIVE))
        total += int(near.sum())
    assert negative <= 2e-4 * total  # 0.07 % before the rule, 0.02 % with it (meadow scenario)


def test_a_ditch_between_grassy_banks_stays_negative():
    spec = {
        "name": "ditch",
        "extent": [-6, 30, -10, 10],
        "terrain": {"resolution": 0.1},
        "features": [{"type": "ditch", "points": [[9, -10], [9, 10]], "width": 1.4, "depth": 0.9}],
        "objects": [grass_area(0.4, 1.0, center=(9, 0), size=(5, 20))],
    }
    # From 5 and 7 m before it (the HDL-64's lowest beam meets the ground 3 m out: closer,
    # the map remembers it). Along the track, NEGATIVE points lie in the ditch and on its rims.
    for x, (_, pts, res) in zip([2.0, 4.0], _drive_frames(spec, 4, xs=[2.0, 4.0]), strict=True):
        track = (np.abs(pts[:, 1]) < 1.5) & (pts[:, 0] > 0) & (pts[:, 0] < 15)
        rims = np.abs(pts[:, 0] + x - 9.0) < 1.2
        negative = res.obstacle == OB.NEGATIVE
        assert np.sum(track & rims & negative) >= 20
        assert np.sum(track & ~rims & negative) <= 0.1 * np.sum(track & rims & negative)


def grass_area(height, density, center, size, noise=0.0) -> dict:
    area = {"center": list(center), "size": list(size)}
    return {"type": "grass", "area": area, "height": height, "density": density,
            "height_noise": noise}  # fmt: skip


def test_grass_tops_seen_from_above_do_not_overhang_a_branch_over_grass_does():
    # From a sparse multi-beam column, tall grass tops 5-6 m out come as small clusters split
    # from the grass in front only along s; the next lower beams ended in that grass at their
    # height, so nothing shows free space beneath them (ContinuesStructureBelow). Beneath a
    # branch at 1.1 m the next beams pass on to grass 0.5 m lower.
    base = {"extent": [-25, 45, -25, 25], "terrain": {"resolution": 0.1}}
    tall = grass_area(0.6, 1.2, center=(10, 0), size=(70, 50), noise=0.2)
    meadow = {**base, "name": "meadow", "objects": [tall]}
    overhanging = total = 0
    for _, pts, res in _drive_frames(meadow, 5, xs=[0.0, 3.0, 6.0]):
        near = np.hypot(pts[:, 0], pts[:, 1]) < 8.0
        overhanging += int(np.sum(res.obstacle[near] == OB.OVERHANGING))
        total += int(near.sum())
    assert overhanging <= 1e-3 * total
    branch = {"type": "branch", "start": [6, -3, 1.1], "end": [6, 3, 1.1], "radius": 0.06}
    grass = grass_area(0.5, 1.0, center=(10, 0), size=(70, 50))
    grassy = {**base, "name": "branch", "objects": [grass, branch]}
    for scan, _, res in _drive_frames(grassy, 6, xs=[0.0, 1.0]):
        hit = scan.truth == OB.OVERHANGING
        assert hit.sum() >= 5
        assert np.mean(res.obstacle[hit] == OB.OVERHANGING) >= 0.8

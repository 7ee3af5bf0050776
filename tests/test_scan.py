"""ug.ScanAnalyzer from Python: the contract of DESIGN.md, known answers, bad input."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import undergrowth as ug
from undergrowth.synthetic import synthetic_scan

P = ug.PointClass
SENSOR = np.array([0.5, 0.0, 1.4])


@pytest.fixture(scope="module")
def analyzer() -> ug.ScanAnalyzer:
    return ug.ScanAnalyzer()


def check_contract(res: ug.ScanResult, n: int) -> None:
    assert len(res) == n
    for name, dtype in [
        ("label", np.uint8),
        ("obstacle", np.uint8),
        ("critical", np.bool_),
        ("rating", np.float32),
        ("cluster", np.int32),
        ("ground_distance", np.float32),
        ("column", np.int32),
    ]:
        a = getattr(res, name)
        assert a.shape == (n,), name
        assert a.dtype == dtype, name
    assert res.ground.ndim == 2 and res.ground.shape[1] == 2
    assert res.ground.dtype == np.float32
    assert res.ground_column.shape == res.ground_index.shape == (res.ground.shape[0],)
    assert set(res.roughness.dtype.names) == {"column", "s_begin", "s_end", "slope", "variance"}
    assert np.all(res.label <= 5)
    assert np.all(res.obstacle <= 7)
    assert np.all((res.rating >= 0.0) & (res.rating <= 1.0))
    unknown = res.label == P.UNKNOWN
    assert np.all(np.isnan(res.ground_distance[unknown]))
    assert np.all(np.isfinite(res.ground_distance[~unknown]))


def test_enums_have_the_contract_values():
    assert [int(v) for v in P] == [0, 1, 2, 3, 4, 5]
    assert [v.name for v in P] == [
        "UNKNOWN", "GROUND", "BENEATH_GROUND", "NEAR_GROUND", "FAR_GROUND", "SKY"
    ]  # fmt: skip
    assert [int(v) for v in ug.Obstacle] == list(range(8))
    assert ug.Obstacle.STEP == 7 and ug.Obstacle.HARMLESS_OVERHANG == 5
    assert {
        ug.Obstacle.INSURMOUNTABLE, ug.Obstacle.OVERHANGING, ug.Obstacle.NEGATIVE, ug.Obstacle.STEP
    } == ug.CRITICAL_OBSTACLES  # fmt: skip


def test_flat_ground_is_ground(analyzer):
    scan = synthetic_scan("flat")
    res = analyzer.analyze_scan(scan.points, scan.sensor)
    check_contract(res, len(scan.points))
    inside = scan.s < 19.9
    assert np.all(res.label[inside] == P.GROUND)
    assert np.all(res.label[scan.s > 20.0] == P.UNKNOWN)
    assert res.ground[0, 0] == pytest.approx(-0.1)  # gr_0 at the bumper, 0.1 m behind the foot
    assert np.all(np.diff(res.ground[:, 0]) > 0)


def test_ramp_is_followed(analyzer):
    scan = synthetic_scan("ramp")
    res = analyzer.analyze_scan(scan.points, scan.sensor)
    on_ramp = (scan.s > 4.05) & (scan.s < 11.9)
    assert on_ramp.sum() > 20
    assert np.all(res.label[on_ramp] == P.GROUND)


def test_the_ground_reference_lies_on_the_footprint_plane():
    # RAVON standing on a 25 degree slope (its origin on the ground at x = 0), the LMS291 on
    # its mount turned into the gravity-aligned frame: on the level the slope just ahead of
    # the bumper stands above the surface; on the vehicle's plane it is ground (as the C++
    # test ScanAnalyzer.GroundReferenceLiesOnThePlaneTheVehicleStandsOn).
    a = np.radians(25.0)
    foot, height = 0.5 * np.cos(a) - 1.4 * np.sin(a), 0.5 * np.sin(a) + 1.4 * np.cos(a)
    e = np.radians(np.arange(-90.0, -5.0, 0.5))
    # the beam from (foot, height) at elevation e meets z = tan(a) x where
    t = (np.tan(a) * foot - height) / (np.sin(e) - np.tan(a) * np.cos(e))
    pts = np.column_stack([foot + t * np.cos(e), np.zeros_like(t), height + t * np.sin(e)])
    pts = pts[(t > 0) & (t < 30.0)]
    sensor = np.array([foot, 0.0, height])
    ahead = (pts[:, 0] > 0.41) & (pts[:, 0] < 5.0)
    an = ug.ScanAnalyzer()
    level = an.analyze_scan(pts, sensor)
    assert np.count_nonzero(level.obstacle[ahead] != ug.Obstacle.NONE) > 5
    an.set_footprint_plane(np.tan(a), 0.0)
    res = an.analyze_scan(pts, sensor)
    # gr_0 on the plane, 0.4 tan 25 = 0.19 m up, trusted within the ground band (0.1 m)
    assert res.ground[0, 1] == pytest.approx(0.1, abs=1e-6)
    assert ahead.sum() > 30
    assert np.all(res.label[ahead] == P.GROUND)
    with pytest.raises(ValueError, match="footprint plane"):
        an.set_footprint_plane(np.nan, 0.0)
    again = an.analyze_scan(pts, sensor)  # the plane stays as it was
    np.testing.assert_array_equal(again.ground, res.ground)


def test_wall_is_not_ground(analyzer):
    scan = synthetic_scan("wall")
    res = analyzer.analyze_scan(scan.points, scan.sensor)
    wall = scan.is_material("wall") & (scan.points[:, 2] > 0.15)
    assert wall.sum() > 10
    assert not np.any(res.label[wall] == P.GROUND)
    assert np.any(res.label[wall] == P.FAR_GROUND)


def test_rock_face_stands_out_and_ground_behind_is_found(analyzer):
    scan = synthetic_scan("rock")
    res = analyzer.analyze_scan(scan.points, scan.sensor)
    face = scan.is_material("rock") & (scan.points[:, 2] > 0.35)
    assert np.all(res.label[face] == P.FAR_GROUND)
    behind = scan.is_material("terrain") & (scan.s > 8.0) & (scan.s < 19.0)
    assert np.all(res.label[behind] == P.GROUND)


def test_branch_above_the_robot_is_sky(analyzer):
    scan = synthetic_scan("high_branch")
    res = analyzer.analyze_scan(scan.points, scan.sensor)
    branch = scan.is_material("branch")
    assert branch.sum() >= 2
    assert np.all(res.label[branch] == P.SKY)


def test_ground_found_beneath_grass(analyzer):
    scan = synthetic_scan("grass", seed=3)
    res = analyzer.analyze_scan(scan.points, scan.sensor)
    terrain = scan.is_material("terrain") & (scan.s > 2.0) & (scan.s < 14.0)
    assert terrain.sum() >= 5
    assert np.all(res.label[terrain] == P.GROUND)
    tall = scan.is_material("grass") & (scan.points[:, 2] > 0.3) & (scan.s < 5.0)
    assert tall.sum() >= 5
    assert np.all(np.isin(res.label[tall], [P.NEAR_GROUND, P.FAR_GROUND]))


def test_ditch_floor_is_unseen(analyzer):
    scan = synthetic_scan("ditch")
    res = analyzer.analyze_scan(scan.points, scan.sensor)
    assert scan.points[:, 2].min() > -0.5
    nodes = res.ground[1:, 0]
    assert not np.any((nodes > 6.05) & (nodes < 7.15))


def test_float32_strided_input_gives_the_same_labels(analyzer):
    scan = synthetic_scan("rock")
    base = analyzer.analyze_scan(scan.points, scan.sensor)
    wide = np.zeros((len(scan.points), 4), dtype=np.float32)
    wide[:, :3] = scan.points
    res = analyzer.analyze_scan(wide[:, :3], scan.sensor)  # a strided view, no copy
    np.testing.assert_array_equal(res.label, base.label)
    res = analyzer.analyze_scan(np.asfortranarray(scan.points), scan.sensor)
    np.testing.assert_array_equal(res.label, base.label)
    res = analyzer.analyze_scan(np.round(scan.points * 1000).astype(np.int64) / 1000, scan.sensor)
    check_contract(res, len(scan.points))


def test_shuffled_order_gives_the_same_labels(analyzer):
    scan = synthetic_scan("grass", seed=1)
    base = analyzer.analyze_scan(scan.points, scan.sensor)
    perm = np.random.default_rng(0).permutation(len(scan.points))
    res = analyzer.analyze_scan(scan.points[perm], scan.sensor)
    np.testing.assert_array_equal(res.label, base.label[perm])
    np.testing.assert_array_equal(res.ground_distance, base.ground_distance[perm])


def test_nan_rows_are_unknown_and_do_not_change_the_rest(analyzer):
    scan = synthetic_scan("rock")
    base = analyzer.analyze_scan(scan.points, scan.sensor)
    pts = np.insert(scan.points, [3, 50, 100], [[np.nan, 0, 0], [np.inf, 1, 1], [0, 0, -np.inf]], 0)
    res = analyzer.analyze_scan(pts, scan.sensor)
    bad = ~np.all(np.isfinite(pts), axis=1)
    assert bad.sum() == 3
    assert np.all(res.label[bad] == P.UNKNOWN)
    np.testing.assert_array_equal(res.label[~bad], base.label)


def test_empty_and_single_point(analyzer):
    res = analyzer.analyze_scan(np.zeros((0, 3)), SENSOR)
    check_contract(res, 0)
    assert res.ground.shape == (0, 2)
    res = analyzer.analyze_cloud(np.zeros((0, 3)), SENSOR)
    check_contract(res, 0)
    res = analyzer.analyze_scan([[3.0, 0.0, 0.0]], SENSOR)
    check_contract(res, 1)
    assert res.label[0] == P.GROUND


@pytest.mark.parametrize(
    ("points", "sensor", "error", "needle"),
    [
        (np.zeros((5, 2)), SENSOR, ValueError, r"points: expected shape \(N, 3\)"),
        (np.zeros(5), SENSOR, ValueError, "points: expected shape"),
        (np.zeros((5, 3), dtype=object), SENSOR, TypeError, "points: expected a real numeric"),
        (np.zeros((5, 3), dtype=bool), SENSOR, TypeError, "points"),
        ([[1, 2], [3]], SENSOR, ValueError, "points"),
        (np.zeros((5, 3)), [0.0, np.nan, 1.0], ValueError, "sensor: must be finite"),
        (np.zeros((5, 3)), [0.0, 1.0], ValueError, r"sensor: expected shape \(3,\)"),
    ],
)
def test_bad_input_names_the_argument(analyzer, points, sensor, error, needle):
    with pytest.raises(error, match=needle):
        analyzer.analyze_scan(points, sensor)


def test_bad_columns_name_the_argument(analyzer):
    pts = np.zeros((4, 3))
    with pytest.raises(ValueError, match="column: expected shape"):
        analyzer.analyze_cloud(pts, SENSOR, column=np.zeros(3, dtype=np.int32))
    with pytest.raises(TypeError, match="column: expected an integer array"):
        analyzer.analyze_cloud(pts, SENSOR, column=np.zeros(4))
    with pytest.raises(ValueError, match="int32"):
        analyzer.analyze_cloud(pts, SENSOR, column=np.full(4, 2**40))


def _two_scan_cloud():
    a = synthetic_scan("rock", yaw_deg=0.0)
    b = synthetic_scan("high_branch", yaw_deg=40.0)
    pts = np.vstack([a.points, b.points])
    col = np.r_[np.full(len(a.points), 7), np.full(len(b.points), 3)].astype(np.uint16)
    return a, b, pts, col


def test_cloud_with_columns_matches_single_scans(analyzer):
    a, b, pts, col = _two_scan_cloud()
    res = analyzer.analyze_cloud(pts, SENSOR, column=col)
    check_contract(res, len(pts))
    ra = analyzer.analyze_scan(a.points, SENSOR)
    rb = analyzer.analyze_scan(b.points, SENSOR)
    np.testing.assert_array_equal(res.label, np.r_[ra.label, rb.label])
    assert set(np.unique(res.ground_column)) == {3, 7}


def test_cloud_binned_by_azimuth(analyzer):
    a, b, pts, _ = _two_scan_cloud()
    res = analyzer.analyze_cloud(pts, SENSOR)
    assert analyzer.azimuth_bins == 720
    branch = np.r_[np.zeros(len(a.points), bool), b.is_material("branch")]
    assert np.all(res.label[branch] == P.SKY)
    face = np.r_[a.is_material("rock") & (a.points[:, 2] > 0.35), np.zeros(len(b.points), bool)]
    assert np.all(res.label[face] == P.FAR_GROUND)


# ---- properties ------------------------------------------------------------------------------

coords = st.floats(-30.0, 30.0, allow_nan=False, width=32)
clouds = arrays(np.float64, st.tuples(st.integers(0, 300), st.just(3)), elements=coords)


@settings(max_examples=60, deadline=None)
@given(points=clouds)
def test_random_scans_keep_the_contract(points):
    a = ug.ScanAnalyzer()
    for res in (a.analyze_scan(points, SENSOR), a.analyze_cloud(points, SENSOR)):
        check_contract(res, len(points))
        tan = np.tan(np.radians(a.config.vehicle.climb_limit_deg))
        for c in np.unique(res.ground_column):
            g = res.ground[res.ground_column == c].astype(np.float64)
            ds = np.diff(g[:, 0])
            assert np.all(ds > 0.0)  # strictly increasing in s
            assert np.all(np.abs(np.diff(g[:, 1])) < tan * ds + 1e-6)  # within the climb limit


@settings(max_examples=30, deadline=None)
@given(
    points=arrays(
        np.float64,
        st.tuples(st.integers(1, 80), st.just(3)),
        elements=st.one_of(coords, st.sampled_from([np.nan, np.inf, -np.inf])),
    )
)
def test_non_finite_rows_are_unknown(points):
    res = ug.ScanAnalyzer().analyze_cloud(points, SENSOR)
    bad = ~np.all(np.isfinite(points), axis=1)
    assert np.all(res.label[bad] == P.UNKNOWN)
    assert np.all(res.column[bad] == -1)

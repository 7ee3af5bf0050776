"""The bad-input table of docs/reliability.md, Python API side: ScanAnalyzer, Pipeline, GridMap,
sector maps and Config. Every row either raises the named exception with a message naming
what is wrong, or gives the defined result; a failed call leaves the map as it was."""

from __future__ import annotations

import resource
import time

import numpy as np
import pytest

import undergrowth as ug
from undergrowth.memory import LAYER_NAMES

SENSOR = np.array([0.5, 0.0, 1.4])


def _scene(n: int = 2000, seed: int = 0) -> np.ndarray:
    """Flat ground ahead and a wall, gravity-aligned vehicle frame."""
    rng = np.random.default_rng(seed)
    r = rng.uniform(1.5, 15.0, n)
    a = rng.uniform(-1.0, 1.0, n)
    z = np.where(r > 10.0, rng.uniform(0.0, 1.5, n), rng.normal(0.0, 0.01, n))
    return np.stack([0.5 + r * np.cos(a), r * np.sin(a), z], axis=1)


def _sensor_frame(n: int = 2000, seed: int = 0) -> np.ndarray:
    return _scene(n, seed) - SENSOR


def _layers(pipe: ug.Pipeline) -> dict[str, np.ndarray]:
    return {name: pipe.map.layers[name].copy() for name in LAYER_NAMES}


def _same_map(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> bool:
    return all(np.array_equal(a[k].view(np.uint32), b[k].view(np.uint32)) for k in a)


@pytest.fixture(scope="module")
def analyzer() -> ug.ScanAnalyzer:
    return ug.ScanAnalyzer()


@pytest.fixture(scope="module")
def reference(analyzer) -> ug.ScanResult:
    return analyzer.analyze_cloud(_scene(), SENSOR)


# ---- ScanAnalyzer: dtype, shape, stride ---------------------------------------------------


@pytest.mark.parametrize(
    "points, error, message",
    [
        (_scene(10).astype(complex), TypeError, "points: expected a real numeric array"),
        (_scene(10).astype(object), TypeError, "points: expected a real numeric array"),
        ("not points", TypeError, "points: expected a real numeric array"),
        (np.zeros((10, 3), bool), TypeError, "points: expected a real numeric array"),
        (np.zeros((10, 4)), ValueError, r"points: expected shape \(N, 3\), got \(10, 4\)"),
        (np.zeros((3, 10)), ValueError, r"points: expected shape \(N, 3\), got \(3, 10\)"),
        (np.zeros(9), ValueError, r"points: expected shape \(N, 3\), got \(9,\)"),
        (np.zeros((2, 3, 3)), ValueError, r"points: expected shape \(N, 3\)"),
        ([[1, 2], [3]], ValueError, "points: cannot be read as an"),
    ],
    ids=["complex", "object", "str", "bool", "N4", "3N", "1d", "3d", "ragged"],
)
def test_wrong_dtype_or_shape_is_named(analyzer, points, error, message):
    for call in (analyzer.analyze_cloud, analyzer.analyze_scan):
        with pytest.raises(error, match=message):
            call(points, SENSOR)


@pytest.mark.parametrize(
    "convert",
    [
        lambda p: p.astype(np.float32),
        lambda p: p.astype(">f8"),
        lambda p: np.round(p * 1000).astype(np.int64) / 1000.0,
        lambda p: np.asfortranarray(p),
        lambda p: np.repeat(p, 2, axis=1)[:, ::2],
        lambda p: p[::-1][::-1],
    ],
    ids=["float32", "big-endian", "int-derived", "fortran", "column-stride", "negative-stride"],
)
def test_other_dtypes_and_strides_give_the_same_verdicts(analyzer, reference, convert):
    pts = convert(_scene())
    res = analyzer.analyze_cloud(pts, SENSOR)
    same = np.mean(res.label == reference.label)
    assert same > 0.99  # float32 rounding may move a point across a band edge
    if np.array_equal(pts, _scene()):  # the same values: the same verdicts, bit for bit
        assert np.array_equal(res.label, reference.label)
        assert np.array_equal(res.obstacle, reference.obstacle)


def test_integer_and_float16_points_are_converted(analyzer):
    pts = np.round(_scene(500)).astype(np.int32)
    assert len(analyzer.analyze_cloud(pts, SENSOR)) == 500
    assert len(analyzer.analyze_cloud(_scene(500).astype(np.float16), SENSOR)) == 500


def test_non_contiguous_view_reads_the_right_points(analyzer):
    big = np.zeros((2000, 7))
    big[:, 1:4] = _scene()
    view = big[:, 1:4]
    assert not view.flags.c_contiguous
    ref = analyzer.analyze_cloud(np.ascontiguousarray(view), SENSOR)
    res = analyzer.analyze_cloud(view, SENSOR)
    assert np.array_equal(res.label, ref.label) and np.array_equal(res.cluster, ref.cluster)


# ---- ScanAnalyzer: values -----------------------------------------------------------------


def test_nan_inf_and_far_points_come_back_unknown(analyzer):
    pts = _scene(500)
    bad = np.array([[np.nan, 0, 0], [np.inf, 1, 1], [0, 0, -np.inf], [1e9, 1e9, 1e9],
                    [3.0, 0.0, 1e300], [-1e300, 0, 0]])  # fmt: skip
    res = analyzer.analyze_cloud(np.vstack([pts, bad]), SENSOR)
    tail = slice(500, None)
    assert np.all(res.label[tail] == ug.PointClass.UNKNOWN)
    assert np.all(res.column[tail] == -1) and np.all(np.isnan(res.ground_distance[tail]))
    assert np.all(res.obstacle[tail] == ug.Obstacle.NONE)
    ok = analyzer.analyze_cloud(pts, SENSOR)
    assert np.array_equal(res.label[:500], ok.label)  # the bad points change nothing else


def test_empty_and_single_point_input(analyzer):
    for call in (analyzer.analyze_cloud, analyzer.analyze_scan):
        empty = call(np.zeros((0, 3)), SENSOR)
        assert len(empty) == 0 and empty.ground.shape[1] == 2 and len(empty.roughness) == 0
        one = call(np.array([[3.0, 0.0, 0.0]]), SENSOR)
        assert len(one) == 1 and one.label[0] in set(ug.PointClass)


def test_duplicated_points_get_one_verdict(analyzer):
    pts = np.repeat(_scene(50), 40, axis=0)
    res = analyzer.analyze_cloud(pts, SENSOR)
    assert np.all(res.label.reshape(50, 40) == res.label[::40, None])


@pytest.mark.parametrize(
    "sensor, error, message",
    [
        ([np.nan, 0, 1], ValueError, "sensor: must be finite"),
        ([np.inf, 0, 1], ValueError, "sensor: must be finite"),
        ([1e9, 0, 1], ValueError, "sensor: .* is beyond 100000 m"),
        ([0, 1], ValueError, r"sensor: expected shape \(3,\)"),
        ("abc", ValueError, "sensor: expected 3 numbers"),
    ],
)
def test_bad_sensor_origin_is_named(analyzer, sensor, error, message):
    with pytest.raises(error, match=message):
        analyzer.analyze_cloud(_scene(10), sensor)


@pytest.mark.parametrize(
    "column, error, message",
    [
        (np.zeros(10), TypeError, "column: expected an integer array"),
        (np.zeros(9, np.int32), ValueError, r"column: expected shape \(10,\)"),
        (np.full(10, 2**40), ValueError, "column: ids must fit in int32"),
    ],
)
def test_bad_column_ids_are_named(analyzer, column, error, message):
    with pytest.raises(error, match=message):
        analyzer.analyze_cloud(_scene(10), SENSOR, column)


def test_extreme_column_ids_are_accepted(analyzer):
    ids = np.where(np.arange(2000) % 2, np.iinfo(np.int32).max, np.iinfo(np.int32).min)
    res = analyzer.analyze_cloud(_scene(), SENSOR, ids.astype(np.int32))
    assert set(np.unique(res.column)) <= {-1, *np.unique(ids)}


def test_ten_million_points_are_fast_and_bounded():
    """10M float32 points (120 MB) over +-30 m, about 4M of them within scan.max_range: one
    frame in seconds, memory below ~2 GB. (Clustering cost grows with the points per column;
    docs/reliability.md gives the figure for 10M points all within range.)"""
    n = 10_000_000
    rng = np.random.default_rng(0)
    pts = np.empty((n, 3), np.float32)
    pts[:, 0] = rng.uniform(-30, 30, n)
    pts[:, 1] = rng.uniform(-30, 30, n)
    pts[:, 2] = rng.normal(0.0, 0.05, n)
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    t = time.perf_counter()
    res = ug.ScanAnalyzer().analyze_cloud(pts, SENSOR)
    seconds = time.perf_counter() - t
    grown_mb = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before) / 1024
    assert len(res) == n and res.label.dtype == np.uint8
    judged = np.count_nonzero(res.label != ug.PointClass.UNKNOWN)
    assert judged > 2_000_000 and np.count_nonzero(res.label == ug.PointClass.GROUND) > 500_000
    assert seconds < 20.0, f"{seconds:.1f} s"
    print(f"10M points: {seconds:.1f} s, peak RSS grew {grown_mb:.0f} MB")
    assert grown_mb < 2048, f"{grown_mb:.0f} MB"


# ---- Pipeline -----------------------------------------------------------------------------


def _pose(x: float = 0.0, y: float = 0.0, yaw: float = 0.0) -> np.ndarray:
    m = np.eye(4)
    c, s = np.cos(yaw), np.sin(yaw)
    m[:2, :2] = [[c, -s], [s, c]]
    m[:2, 3] = x, y
    return m


def _bad_pose(kind: str) -> np.ndarray:
    m = np.eye(4)
    if kind == "nan":
        m[1, 1] = np.nan
    elif kind == "inf":
        m[0, 3] = np.inf
    elif kind == "scale":
        m[:3, :3] *= 1.1
    elif kind == "shear":
        m[0, 1] = 0.2
    elif kind == "reflection":
        m[2, 2] = -1.0
    elif kind == "last-row":
        m[3, 0] = 0.5
    elif kind == "far":
        m[0, 3] = 1e9
    return m


@pytest.mark.parametrize(
    "kind, message",
    [
        ("nan", "pose: must be finite"),
        ("inf", "pose: must be finite"),
        ("scale", "pose: rotation part is not a rotation"),
        ("shear", "pose: rotation part is not a rotation"),
        ("reflection", "pose: rotation part is not a rotation"),
        ("last-row", r"pose: last row must be \[0, 0, 0, 1\]"),
        ("far", "pose: translation .* is beyond 100000 m; shift georeferenced poses"),
    ],
)
def test_bad_pose_is_named_and_leaves_the_map_alone(kind, message):
    pipe = ug.Pipeline()
    pipe.process(_sensor_frame(), _pose())
    before = _layers(pipe)
    with pytest.raises(ValueError, match=message):
        pipe.process(_sensor_frame(seed=1), _bad_pose(kind))
    sensor_pose = _bad_pose(kind)
    with pytest.raises(ValueError, match=message.replace("pose", "sensor_pose", 1)):
        pipe.process(_sensor_frame(seed=1), _pose(), sensor_pose=sensor_pose)
    assert _same_map(before, _layers(pipe))


@pytest.mark.parametrize("pose", [np.eye(3), np.eye(4)[:3], "pose", np.zeros(16)])
def test_pose_of_the_wrong_shape_is_named(pose):
    with pytest.raises(ValueError, match=r"pose: expected (shape \(4, 4\)|a 4x4 matrix)"):
        ug.Pipeline().process(_sensor_frame(10), pose)


def test_non_finite_stamp_is_named():
    pipe = ug.Pipeline()
    for stamp in (np.nan, np.inf):
        with pytest.raises(ValueError, match="stamp: must be finite"):
            pipe.process(_sensor_frame(10), _pose(), stamp=stamp)


def test_timestamps_going_backwards_give_the_same_map():
    forward, backward = ug.Pipeline(), ug.Pipeline()
    frames = [(_sensor_frame(seed=k), _pose(0.4 * k)) for k in range(4)]
    for k, (pts, pose) in enumerate(frames):
        forward.process(pts, pose, stamp=float(k))
        backward.process(pts, pose, stamp=float(10 - 3 * k))
    assert _same_map(_layers(forward), _layers(backward))


def test_huge_and_non_finite_points_never_reach_the_map():
    pipe = ug.Pipeline()
    pts = _sensor_frame(500)
    bad = np.array([[1e300, 0, 0], [3, 0, 1e300], [1e9, 1e9, -1e9], [np.nan, 1, 1], [np.inf] * 3])
    out = pipe.process(np.vstack([pts, bad]), _pose())
    assert np.all(out.label[500:] == ug.PointClass.UNKNOWN)
    for name, layer in _layers(pipe).items():
        assert not np.isinf(layer).any(), name
    f32 = pipe.process(np.full((5, 3), 3e38, np.float32), _pose())
    assert np.all(f32.label == ug.PointClass.UNKNOWN)


def test_empty_frame_gives_empty_results_and_keeps_the_map():
    pipe = ug.Pipeline()
    pipe.process(_sensor_frame(), _pose())
    before = _layers(pipe)
    out = pipe.process(np.zeros((0, 3)), _pose())
    assert len(out) == 0 and out.timing["total"] >= 0.0
    assert _same_map(before, _layers(pipe))
    assert all(np.all(s.distance >= 0) for s in pipe.sensors.values())


def test_a_mount_putting_the_sensor_beyond_the_world_is_refused_before_any_change():
    cfg = ug.Config()
    cfg.mount.x = 6e4
    pipe = ug.Pipeline(cfg)
    with pytest.raises(ValueError, match="sensor_pose: the sensor's world position"):
        pipe.process(_sensor_frame(10), _pose(9e4))
    assert np.all(np.isnan(pipe.map.layers["elevation"]))


# ---- GridMap ------------------------------------------------------------------------------


@pytest.mark.parametrize("x, y", [(np.nan, 0), (np.inf, 0), (1e300, -1e300), (0, np.nan)])
def test_queries_outside_the_map_give_none(x, y):
    m = ug.GridMap()
    m.recentre(0.0, 0.0)
    assert m.query(x, y) is None and m.index_of(x, y) is None


@pytest.mark.parametrize("x", [np.nan, np.inf, 1e12, -1e6])
def test_recentre_refuses_non_finite_or_far_positions(x):
    m = ug.GridMap()
    m.recentre(3.0, 4.0)
    origin = m.origin.copy()
    with pytest.raises(ValueError, match="recentre: .* must be finite and within 100000 m"):
        m.recentre(x, 0.0)
    assert np.array_equal(m.origin, origin)


@pytest.mark.parametrize(
    "kwargs, error, message",
    [
        (dict(label=[1, 1, 9]), ValueError, r"label: values must be in 0\.\.5"),
        (dict(label=[1, 1, -1]), ValueError, r"label: values must be in 0\.\.5"),
        (dict(obstacle=[0, 0, 8]), ValueError, r"obstacle: values must be in 0\.\.7"),
        (dict(label=[1.0, 1.0, 1.0]), TypeError, "label: expected an integer array"),
        (dict(label=[1, 1]), ValueError, "label: expected 3 values, one per point"),
        (dict(height=[0.0]), ValueError, "height: expected 3 values, one per point"),
        (dict(sensor=(np.nan, 0, 1)), ValueError, "sensor: must be finite"),
        (dict(sensor=(1e9, 0, 1)), ValueError, "insert: sensor .* must be finite and within"),
        (dict(xyz=np.zeros((3, 4))), ValueError, r"xyz: expected shape \(N, 3\)"),
        (dict(stamp=np.nan), ValueError, "insert: stamp must be finite"),
    ],
)
def test_insert_names_bad_arrays_and_writes_nothing(kwargs, error, message):
    m = ug.GridMap()
    m.recentre(0.0, 0.0)
    args = dict(xyz=[[1.0, 1.0, 0.0], [1.2, 1.0, 0.0], [1.4, 1.0, 0.5]], label=[1, 1, 4],
                obstacle=[0, 0, 2], height=[0.0, 0.0, 0.5])  # fmt: skip
    args.update(kwargs)
    with pytest.raises(error, match=message):
        m.insert(**args)
    assert not np.any(m.layers["known"] > 0)


def test_insert_drops_points_without_a_usable_height():
    m = ug.GridMap()
    m.recentre(0.0, 0.0)
    xyz = [[1.0, 1.0, 1e30], [1.2, 1.0, np.inf], [1.4, 1.4, 0.5], [1.6, 1.6, 1e20]]
    m.insert(xyz, label=[1, 1, 4, 4], obstacle=[0, 0, 2, 2], height=[0, 0, np.nan, 1e20])
    for name in LAYER_NAMES:
        assert not np.isinf(m.layers[name]).any(), name


def test_unknown_layer_is_named():
    with pytest.raises(KeyError, match="no layer 'heigth'; layers: elevation"):
        ug.GridMap().layers["heigth"]


# ---- sector maps --------------------------------------------------------------------------


@pytest.mark.parametrize(
    "region, message",
    [
        (ug.SectorRegion("a", fov=float("nan")), "'a' has a non-finite value"),
        (ug.SectorRegion("a", range=float("inf")), "'a' has a non-finite value"),
        (ug.SectorRegion("a", sector_width=1e-9), "'a' has .* sectors, at most 100000"),
        (ug.SectorRegion("a", fov=100.0), "'a' has a fov over 360 degrees"),
        (ug.SectorRegion("a", range=-1.0), "'a' has an empty extent"),
        (ug.SectorRegion("a", kind="cartesian", nx=100000, ny=100000), "sectors, at most"),
        (ug.SectorRegion("a", kind="cartesian", nx=0), "'a' has an empty extent"),
        (ug.SectorRegion("a", kind="cartesian", x1=-1.0), "'a' has an empty extent"),
        (ug.SectorRegion("a", kind="cartesian", nx=2.5), "'a' nx must be a whole number"),
        (ug.SectorRegion("a", kind="sphere"), "kind must be 'polar' or 'cartesian'"),
        (ug.SectorRegion(""), "names must be unique and not empty"),
    ],
)
def test_bad_regions_are_named_and_the_old_ones_stay(region, message):
    pipe = ug.Pipeline()
    old = pipe.regions
    with pytest.raises(ValueError, match=message):
        pipe.set_regions([region])
    with pytest.raises(ValueError, match="names must be unique"):
        pipe.set_regions([ug.SectorRegion("b"), ug.SectorRegion("b")])
    assert pipe.regions == old


# ---- Config -------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "section, key, value, message",
    [
        ("vehicle", "height", -1.0, "vehicle.height: Input should be greater than 0"),
        ("vehicle", "height", float("nan"), "vehicle.height: Input should be a finite number"),
        ("vehicle", "height", float("inf"), "vehicle.height: Input should be a finite number"),
        ("vehicle", "height", "2", "vehicle.height: Input should be a valid number"),
        ("vehicle", "height", True, "vehicle.height: Input should be a valid number"),
        ("vehicle", "climb_limit_deg", 90.0, "vehicle.climb_limit_deg: Input should be less"),
        ("map", "trace_every", 0, "map.trace_every: Input should be greater than or equal"),
        ("map", "trace_every", 1.5, "map.trace_every: Input should be a valid integer"),
    ],
)
def test_out_of_range_or_mistyped_values_are_named(section, key, value, message):
    cfg = ug.Config()
    with pytest.raises(ug.ConfigError, match=message):
        setattr(getattr(cfg, section), key, value)
    with pytest.raises(ug.ConfigError, match=message):
        ug.Config.from_dict({section: {key: value}})


@pytest.mark.parametrize(
    "data, message",
    [
        ({"vehicle": {"heigth": 2.0}}, "vehicle.heigth: unknown key; did you mean 'height'"),
        ({"vehicel": {}}, "vehicel: unknown section; did you mean 'vehicle'"),
        ({"vehicle": 3}, "vehicle: expected a mapping"),
        ([1, 2], "configuration: expected a mapping of sections"),
        ({1: {}}, "a section name must be text"),
        ({"vehicle": {1: 2.0}}, "vehicle: every key must be text"),
        ({"map": {"voxel_size": 1e-6}}, "map.voxel_size: .* at most 1024 voxels"),
        ({"map": {"voxel_size": 0.01, "size": 400.0}}, "map.voxel_size: .* exceed 1 GiB"),
        ({"scan": {"min_range": 50.0, "max_range": 20.0}}, "scan.min_range: must be smaller"),
        ({"map": {"size": 1e9}}, "map.size: at most 4096 fields per side"),
    ],
)
def test_bad_configurations_are_named(data, message):
    with pytest.raises(ug.ConfigError, match=message):
        ug.Config.from_dict(data)


@pytest.mark.parametrize(
    "text, message",
    [
        (b"vehicle: {height: [", "not valid YAML"),
        (b"\xff\xfe\x00binary", "not a YAML text file"),
        (b"- 1\n- 2\n", "expected a mapping of sections"),
        (b"vehicle:\n  height: 1e-3\n", "a number was written as text"),
        # nested deeper than PyYAML's recursive parser goes (found by fuzz_loaders)
        (b"[" * 3000 + b"{" * 3000, "not valid YAML: nested too deeply"),
    ],
)
def test_bad_configuration_files_are_named(tmp_path, text, message):
    p = tmp_path / "robot.yaml"
    p.write_bytes(text)
    with pytest.raises(ug.ConfigError, match=message):
        ug.Config.from_yaml(p)
    with pytest.raises(ug.ConfigError, match="cannot read configuration file"):
        ug.Config.from_yaml(tmp_path / "missing.yaml")


def test_an_empty_configuration_file_gives_the_defaults(tmp_path):
    (tmp_path / "empty.yaml").write_bytes(b"")
    assert ug.Config.from_yaml(tmp_path / "empty.yaml") == ug.Config()

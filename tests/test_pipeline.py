"""ug.Pipeline, ug.GridMap and the virtual sensors from Python (paper Sec. VI, VII)."""

from __future__ import annotations

import numpy as np
import pytest

import undergrowth as ug
from undergrowth.synthetic import synthetic_scan

OB = ug.Obstacle
REQUIRED_LAYERS = {"elevation", "slope", "roughness", "rating", "critical", "obstacle"}
REQUIRED_LAYERS |= {"permeability", "known"}


def pose_xy_yaw(x: float, y: float, yaw: float = 0.0) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    m = np.eye(4)
    m[:2, :2] = [[c, -s], [s, c]]
    m[:2, 3] = [x, y]
    return m


def mount_with_pan(cfg: ug.Config, pan: float) -> np.ndarray:
    m = pose_xy_yaw(cfg.mount.x, cfg.mount.y, pan)
    m[2, 3] = cfg.mount.z
    return m


def lms_frame(name: str, pan_deg: float, seed: int = 0):
    """One vertical LMS291 scan of a synthetic scene in the sensor frame (pan applied by the
    mount pose, so the scan plane stays the sensor's x-z plane)."""
    scan = synthetic_scan(name, seed=seed, yaw_deg=0.0)
    return scan, scan.points - scan.sensor


@pytest.fixture
def pipe() -> ug.Pipeline:
    return ug.Pipeline()


def test_contract_of_a_frame(pipe):
    scan, pts = lms_frame("tree", 0.0)
    out = pipe.process(pts, np.eye(4), column=np.zeros(len(pts), np.int32))
    assert len(out) == len(pts)
    assert set(out.timing) == {"transform", "analysis", "map", "sensors", "total"}
    assert all(v >= 0.0 for v in out.timing.values())
    assert out.obstacle.dtype == np.uint8 and out.critical.dtype == np.bool_
    layers = pipe.map.layers
    assert set(layers) >= REQUIRED_LAYERS
    for name in layers:
        a = layers[name]
        assert a.shape == (200, 200) and a.dtype == np.float32, name
    known = layers["known"] == 1.0
    assert 0 < known.sum() < known.size
    for name in ("elevation", "rating", "critical", "obstacle"):
        assert np.all(np.isnan(layers[name][~known])), name
    assert pipe.map.resolution == pytest.approx(0.2)
    np.testing.assert_allclose(pipe.map.origin, [-20.0, -20.0])
    with pytest.raises(KeyError, match="layers"):
        layers["colour"]


def test_the_tree_is_in_the_map_and_in_the_front_sensor(pipe):
    scan, pts = lms_frame("tree", 0.0)
    pipe.process(pts, np.eye(4), column=np.zeros(len(pts), np.int32))
    obstacle = pipe.map.layers["obstacle"]
    # The trunk's front face: world x = 0.5 + 8.0 on the vehicle's x axis.
    row, col = pipe.map.index_of(8.55, 0.05)
    assert obstacle[row, col] == OB.INSURMOUNTABLE
    q = pipe.map.query(8.55, 0.05)
    assert q["obstacle"] == OB.INSURMOUNTABLE and q["parts"]
    front = pipe.sensors["front/critical"]
    distance, sector = front.nearest()
    assert distance == pytest.approx(8.5 - 0.4, abs=0.15)
    assert abs(front.angles[sector]) < np.radians(10.0)
    assert pipe.sensors["lanes/critical"].centers.shape == (7, 2)
    occ = pipe.map.occupancy()
    assert occ.dtype == np.int8 and occ[row, col] == 100 and np.sum(occ == -1) > 30000


def test_driving_past_a_trunk_keeps_it_in_memory_and_in_the_side_sensor():
    cfg = ug.Config()
    pipe = ug.Pipeline(cfg)
    scan, pts = lms_frame("tree", 0.0)  # trunk 8 m ahead of the sensor, on its x axis
    zero = np.zeros(len(pts), np.int32)
    # Seen once, with the scan plane panned 20 degrees left: the trunk at world (7.3, 2.9).
    pan = np.radians(20.0)
    pipe.process(pts, np.eye(4), column=zero, sensor_pose=mount_with_pan(cfg, pan))
    trunk = np.array([0.5 + 8.0 * np.cos(pan), 8.0 * np.sin(pan)])
    flat, flat_pts = lms_frame("flat", 0.0)
    zeros = np.zeros(len(flat_pts), np.int32)
    for k in range(1, 17):  # then 8 m straight on, looking ahead at empty ground
        pipe.process(flat_pts, pose_xy_yaw(0.5 * k, 0.0), column=zeros)
    assert pipe.map.query(*trunk)["obstacle"] == OB.INSURMOUNTABLE
    distance, _ = pipe.sensors["left/critical"].nearest()
    assert distance == pytest.approx(trunk[1] - 0.7, abs=0.25)
    assert np.isinf(pipe.sensors["right/critical"].distance).all()


@pytest.mark.parametrize(
    ("pose", "needle"),
    [
        (np.eye(3), r"pose: expected shape \(4, 4\)"),
        (np.full((4, 4), np.nan), "pose: must be finite"),
        (np.diag([2.0, 1.0, 1.0, 1.0]), "pose: rotation part is not a rotation"),
        (np.diag([1.0, 1.0, -1.0, 1.0]), "pose: rotation part is not a rotation"),
    ],
)
def test_bad_poses_are_rejected(pipe, pose, needle):
    with pytest.raises(ValueError, match=needle):
        pipe.process(np.zeros((3, 3)), pose)


def test_bad_sensor_pose_and_stamp(pipe):
    with pytest.raises(ValueError, match="sensor_pose"):
        pipe.process(np.zeros((3, 3)), np.eye(4), sensor_pose=np.zeros((4, 4)))
    with pytest.raises(ValueError, match="stamp"):
        pipe.process(np.zeros((3, 3)), np.eye(4), stamp=float("nan"))


def test_empty_and_nan_frames_leave_the_map_consistent(pipe):
    out = pipe.process(np.zeros((0, 3)), np.eye(4))
    assert len(out) == 0
    out = pipe.process(np.full((10, 3), np.nan), np.eye(4))
    assert np.all(out.label == ug.PointClass.UNKNOWN)
    assert np.nansum(pipe.map.layers["known"]) == 0


def test_custom_regions(pipe):
    pipe.set_regions(
        [
            ug.SectorRegion("ahead", kind="polar", origin_x=0.4, fov=np.radians(60.0),
                            sector_width=np.radians(20.0), range=15.0),
            ug.SectorRegion("box", kind="cartesian", x0=0.4, x1=10.4, y0=-1.0, y1=1.0, nx=5),
        ]
    )  # fmt: skip
    scan, pts = lms_frame("tree", 0.0)
    pipe.process(pts, np.eye(4), column=np.zeros(len(pts), np.int32))
    assert set(pipe.sensors) == {"ahead", "ahead/critical", "box", "box/critical"}
    assert pipe.sensors["ahead"].angles.shape == (3,)
    box = pipe.sensors["box/critical"]
    assert box.distance[4] == pytest.approx(8.1, abs=0.15)
    with pytest.raises(ValueError, match="unique"):
        pipe.set_regions([ug.SectorRegion("a"), ug.SectorRegion("a")])


def test_map_memory_is_under_16_mb(pipe):
    scan, pts = lms_frame("grass", 0.0)
    pipe.process(pts, np.eye(4), column=np.zeros(len(pts), np.int32))
    assert pipe.map.nbytes < 16 * 2**20


def test_standalone_map_groups_one_cluster_into_one_object():
    m = ug.GridMap()
    m.recentre(0.5, 0.5)
    xyz = [[2.1, 2.1, 1.0], [2.5, 2.1, 1.0], [2.9, 2.9, 1.0]]
    m.insert(xyz, label=[4, 4, 4], obstacle=[2, 2, 2], cluster=[7, 7, 7], height=[1, 1, 1])
    objects = {m.query(x, y)["object"] for x, y, _ in xyz}
    assert len(objects) == 1 and objects.pop() >= 0
    with pytest.raises(ValueError, match="one value per point|expected 3"):
        m.insert(xyz, label=[4, 4], obstacle=[2, 2, 2])

"""ROS bags: the real ROS 1 bag, ROS 2 bags written here by rosbags, message decoding."""

from __future__ import annotations

from types import SimpleNamespace as Msg

import numpy as np
import pytest
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer as Writer2
from rosbags.typesys import Stores, get_typestore

from undergrowth import io
from undergrowth.io.ros_msgs import (
    TfTree,
    laserscan_to_frame,
    pointcloud2_to_frame,
    quaternion_matrix,
    rotation_about,
)
from undergrowth.io.rosbag import RosbagLoader

BAG = "embag_rosbag/test.bag"
STORE = get_typestore(Stores.ROS2_HUMBLE)
T = STORE.types


def test_real_bag_has_five_luminar_clouds(shared_data):
    with io.open(shared_data / BAG) as loader:
        assert loader.name == "rosbag" and loader.topic == "/luminar_pointcloud"
        assert loader.topics() == {
            "/luminar_pointcloud": "sensor_msgs/msg/PointCloud2",
            "/base_scan": "sensor_msgs/msg/LaserScan",
            "/base_pose_ground_truth": "nav_msgs/msg/Odometry",
        }
        frames = list(loader)
    sizes = [len(f) for f in frames]
    assert len(frames) == 5 and sizes[0] == 35_707 and all(35_000 < s < 37_000 for s in sizes)
    first = frames[0]
    assert set(first.fields) == {"intensity", "time_sec", "time_nsec", "laser_id"}
    assert first.fields["laser_id"].dtype == np.uint16 and first.column is None
    assert np.isfinite(first.points).all() and first.points.dtype == np.float32
    stamps = np.array([f.stamp for f in frames])
    assert stamps[0] == pytest.approx(1583971570.0153, abs=1e-4)
    assert np.allclose(np.diff(stamps), 0.1, atol=0.01)  # 10 Hz
    # odometry runs on simulated time (60 s): 1.6e9 s away from the clouds, so no pose
    assert all(f.pose is None and f.pose_source == "none" for f in frames)


def test_real_bag_laser_scans_take_the_odometry_pose(shared_data):
    with RosbagLoader(shared_data / BAG, topic="/base_scan") as loader:
        frames = list(loader)
    assert len(frames) == 5 and [len(f) for f in frames] == [90] * 5
    f = frames[0]
    assert f.stamp == pytest.approx(60.2) and f.pose_source == "dataset"
    # odometry: x = 1 m, yaw = 180 deg (quaternion z = 1)
    assert np.allclose(f.pose[:3, 3], (1, 0, 0)) and np.allclose(f.pose[:2, :2], -np.eye(2))
    assert np.allclose(f.points[:, 2], 0.0)  # the scan plane
    assert np.all(np.hypot(f.points[:, 0], f.points[:, 1]) <= 5.0 + 1e-9)  # range_max
    bearing = np.arctan2(f.points[:, 1], f.points[:, 0])
    assert np.allclose(bearing, np.angle(np.exp(1j * f.fields["angle"])), atol=1e-6)


def test_real_bag_topic_selection_errors(shared_data):
    with pytest.raises(io.DataError, match="no topic '/nope'"):
        RosbagLoader(shared_data / BAG, topic="/nope")
    with pytest.raises(io.DataError, match="is nav_msgs/msg/Odometry, not PointCloud2"):
        RosbagLoader(shared_data / BAG, topic="/base_pose_ground_truth")
    with pytest.raises(io.DataError, match="not a nav_msgs/Odometry"):
        RosbagLoader(shared_data / BAG, pose_topic="/base_scan")


# -- ROS 2 bags written here --------------------------------------------------------------


def _header(t: float, frame: str):
    sec = int(t)
    return T["std_msgs/msg/Header"](
        stamp=T["builtin_interfaces/msg/Time"](sec=sec, nanosec=int(round((t - sec) * 1e9))),
        frame_id=frame,
    )


def _organised_cloud(t: float, height=4, width=6, pad=8):
    """An Ouster-like cloud: x y z float32, ring uint16, padding, then row padding."""
    rows, cols = np.divmod(np.arange(height * width), width)
    step = 20
    rec = np.zeros(height * width, dtype={"names": ["x", "y", "z", "ring"],
                   "formats": ["<f4", "<f4", "<f4", "<u2"], "offsets": [0, 4, 8, 16],
                   "itemsize": step})  # fmt: skip
    rec["x"], rec["y"], rec["z"], rec["ring"] = cols + 1.0, rows + 1.0, t, rows
    rec["x"][3] = np.nan  # a pixel without a return
    data = np.zeros((height, width * step + pad), np.uint8)
    data[:, : width * step] = rec.view(np.uint8).reshape(height, width * step)
    pf = T["sensor_msgs/msg/PointField"]
    fields = [pf(name=n, offset=o, datatype=d, count=1) for n, o, d in
              (("x", 0, 7), ("y", 4, 7), ("z", 8, 7), ("ring", 16, 4))]  # fmt: skip
    return T["sensor_msgs/msg/PointCloud2"](
        header=_header(t, "os_lidar"), height=height, width=width, fields=fields,
        is_bigendian=False, point_step=step, row_step=width * step + pad,
        data=data.ravel(), is_dense=False,
    )  # fmt: skip


def _odometry(t: float, x: float):
    g = T
    pose = g["geometry_msgs/msg/Pose"](
        position=g["geometry_msgs/msg/Point"](x=x, y=0.0, z=0.0),
        orientation=g["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0),
    )
    cov = np.zeros(36)
    still = g["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0)
    twist = g["geometry_msgs/msg/Twist"](linear=still, angular=still)
    return g["nav_msgs/msg/Odometry"](
        header=_header(t, "odom"),
        child_frame_id="base_link",
        pose=g["geometry_msgs/msg/PoseWithCovariance"](pose=pose, covariance=cov),
        twist=g["geometry_msgs/msg/TwistWithCovariance"](twist=twist, covariance=cov),
    )


def _static_mount(t: float):
    g = T
    tr = g["geometry_msgs/msg/TransformStamped"](
        header=_header(t, "base_link"),
        child_frame_id="os_lidar",
        transform=g["geometry_msgs/msg/Transform"](
            translation=g["geometry_msgs/msg/Vector3"](x=0.5, y=0.0, z=1.4),
            rotation=g["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0),
        ),
    )
    return g["tf2_msgs/msg/TFMessage"](transforms=[tr])


def _write_ros2_bag(path, storage):
    with Writer2(path, version=9, storage_plugin=storage) as w:
        cloud = w.add_connection("/ouster/points", "sensor_msgs/msg/PointCloud2", typestore=STORE)
        odom = w.add_connection("/odom", "nav_msgs/msg/Odometry", typestore=STORE)
        static = w.add_connection("/tf_static", "tf2_msgs/msg/TFMessage", typestore=STORE)
        w.write(static, 0, STORE.serialize_cdr(_static_mount(0.0), "tf2_msgs/msg/TFMessage"))
        for k in range(3):
            t = 10.0 + 0.1 * k
            w.write(
                odom,
                int(t * 1e9),
                STORE.serialize_cdr(_odometry(t + 0.01, float(k)), "nav_msgs/msg/Odometry"),
            )
            w.write(
                cloud,
                int(t * 1e9),
                STORE.serialize_cdr(_organised_cloud(t), "sensor_msgs/msg/PointCloud2"),
            )


@pytest.mark.parametrize("storage", [StoragePlugin.SQLITE3, StoragePlugin.MCAP])
def test_ros2_bag_organised_cloud_with_odometry_and_mount(tmp_path, storage):
    bag = tmp_path / "run"
    _write_ros2_bag(bag, storage)
    storage_file = next(bag.glob("*.db3" if storage == StoragePlugin.SQLITE3 else "*.mcap"))
    for path in (bag, storage_file):  # the folder and the bare storage file
        assert io.guess(path) == "rosbag"
        with io.open(path) as loader:
            assert len(loader) == 3 and loader.topic == "/ouster/points"
            frame = loader[2]
        assert len(frame) == 23  # 24 pixels, one without a return
        assert np.array_equal(frame.column, np.delete(np.arange(24) % 6, 3))
        assert np.array_equal(frame.fields["row"], np.delete(np.arange(24) // 6, 3))
        assert np.array_equal(frame.fields["ring"], frame.fields["row"].astype(np.uint16))
        assert np.allclose(frame.points[:, 2], 10.2) and frame.stamp == pytest.approx(10.2)
        # odom x = 2 at the nearest stamp, times the static base_link -> os_lidar mount
        assert np.allclose(frame.pose[:3, 3], (2.5, 0.0, 1.4))
        with RosbagLoader(path, max_pose_gap=0.005) as strict:  # 10 ms apart: too far
            assert strict[0].pose is None


def test_ros2_bag_tf_poses(tmp_path):
    bag = tmp_path / "tf"
    _write_ros2_bag(bag, StoragePlugin.SQLITE3)
    with RosbagLoader(bag, pose_topic="tf") as loader:
        frame = loader[0]
    assert np.allclose(frame.pose[:3, 3], (0.5, 0.0, 1.4))  # base_link_T_os_lidar, the tree root


def test_empty_bags_are_refused(tmp_path):
    with Writer1(tmp_path / "empty.bag"):
        pass
    with pytest.raises(io.DataError, match="no PointCloud2 or LaserScan topic .no topics at all"):
        io.open(tmp_path / "empty.bag")
    with Writer1(tmp_path / "silent.bag") as w:
        w.add_connection(
            "/points", "sensor_msgs/msg/PointCloud2", typestore=get_typestore(Stores.ROS1_NOETIC)
        )
    with pytest.raises(io.DataError, match="topic /points has no messages"):
        io.open(tmp_path / "silent.bag")
    (tmp_path / "junk.bag").write_bytes(b"#ROSBAG V2.0\nnot really")
    with pytest.raises(io.DataError, match="cannot open the bag"):
        io.open(tmp_path / "junk.bag")


# -- message decoding without a bag --------------------------------------------------------


def _cloud_msg(rec: np.ndarray, fields, height=1, big=False, row_step=None):
    width = rec.size // height
    return Msg(header=Msg(stamp=Msg(sec=5, nanosec=500_000_000)), height=height, width=width,
              fields=[Msg(name=n, offset=o, datatype=d, count=c) for n, o, d, c in fields],
              is_bigendian=big, point_step=rec.dtype.itemsize,
              row_step=row_step or width * rec.dtype.itemsize, data=rec.tobytes())  # fmt: skip


def test_big_endian_float64_and_count_fields():
    dt = np.dtype([("x", ">f8"), ("y", ">f8"), ("z", ">f8"), ("rgb", ">u1", (3,)), ("t", ">i4")])
    rec = np.zeros(3, dt)
    rec["x"], rec["z"], rec["rgb"][:, 2], rec["t"] = (1.0, 2.0, 3.0), 5.0, 7, (-1, 0, 1)
    msg = _cloud_msg(
        rec,
        [("x", 0, 8, 1), ("y", 8, 8, 1), ("z", 16, 8, 1), ("rgb", 24, 2, 3), ("t", 27, 5, 1)],
        big=True,
    )
    frame = pointcloud2_to_frame(msg)
    assert frame.points.dtype == np.float64 and np.array_equal(frame.points[:, 0], (1.0, 2.0, 3.0))
    assert frame.fields["rgb"].shape == (3, 3) and frame.fields["rgb"][:, 2].tolist() == [7, 7, 7]
    assert frame.fields["t"].tolist() == [-1, 0, 1] and frame.fields["t"].dtype.isnative
    assert frame.stamp == 5.5


@pytest.mark.parametrize(
    "fields, step_bytes, message",
    [
        ([("x", 0, 7, 1), ("y", 4, 7, 1), ("z", 8, 9, 1)], 12, "unknown PointField datatype 9"),
        ([("x", 0, 7, 1), ("y", 4, 7, 1), ("z", 10, 7, 1)], 12, "passes point_step"),
        ([("x", 0, 7, 1), ("y", 4, 7, 1)], 12, "lack x, y and z"),
        ([("x", 0, 7, 1), ("x", 4, 7, 1), ("z", 8, 7, 1)], 12, "repeated field names"),
    ],
)
def test_unknown_field_layouts_are_refused(fields, step_bytes, message):
    rec = np.zeros(4, dtype=[("b", "u1", (step_bytes,))])
    with pytest.raises(io.DataError, match=message):
        pointcloud2_to_frame(_cloud_msg(rec, fields), "cloud")


def test_truncated_cloud_data_is_refused():
    rec = np.zeros(4, dtype=[("x", "<f4"), ("y", "<f4"), ("z", "<f4")])
    msg = _cloud_msg(rec, [("x", 0, 7, 1), ("y", 4, 7, 1), ("z", 8, 7, 1)])
    msg.data = msg.data[:-3]
    with pytest.raises(io.DataError, match="truncated"):
        pointcloud2_to_frame(msg, "cloud")


def test_laserscan_pan_rotates_the_scan_plane():
    stamp = Msg(stamp=Msg(sec=1, nanosec=0))
    ranges = [1.0, 2.0, np.inf, 0.05]  # the last is nearer than range_min
    msg = Msg(header=stamp, angle_min=-np.pi / 2, angle_increment=np.pi / 2, time_increment=0.001,
              range_min=0.1, range_max=10.0, ranges=ranges, intensities=[])  # fmt: skip
    flat = laserscan_to_frame(msg)
    assert len(flat) == 2 and flat.fields["index"].tolist() == [0, 1]
    assert np.allclose(flat.points, [[0, -1, 0], [2, 0, 0]], atol=1e-12)
    assert np.allclose(flat.fields["time"], [0.0, 0.001])
    # panned by +90 deg about the plane's normal: the beam at -90 deg now points forward
    panned = laserscan_to_frame(msg, pan=np.pi / 2, pan_axis=(0, 0, 1))
    assert np.allclose(panned.points, [[1, 0, 0], [0, 2, 0]], atol=1e-12)
    # about an axis in the scan plane (x): the plane tilts, the beam along x stays put
    tilted = laserscan_to_frame(msg, pan=np.pi / 2, pan_axis=(1, 0, 0))
    assert np.allclose(tilted.points, [[0, 0, -1], [2, 0, 0]], atol=1e-12)
    kept = laserscan_to_frame(msg, keep_invalid=True)
    assert len(kept) == 4 and np.isnan(kept.points[2:]).all()


def test_rotations_and_tf_tree():
    assert np.allclose(rotation_about((0, 0, 1), np.pi / 2) @ (1, 0, 0), (0, 1, 0))
    assert np.allclose(
        quaternion_matrix(0, 0, np.sin(0.4), np.cos(0.4)), rotation_about((0, 0, 1), 0.8)
    )
    tf = TfTree()
    a = np.eye(4)
    a[0, 3] = 1.0
    b = np.eye(4)
    b[2, 3] = 2.0
    tf.add("/map", "odom", 0.0, a, static=True)
    for t, x in ((0.0, 0.0), (1.0, 10.0)):
        m = np.eye(4)
        m[1, 3] = x
        tf.add("odom", "base", t, m, static=False)
    tf.add("base", "lidar", 0.0, b, static=True)
    pose, gap = tf.lookup("map", "lidar", 0.8)
    assert np.allclose(pose[:3, 3], (1.0, 10.0, 2.0)) and gap == pytest.approx(0.2)
    assert tf.lookup(None, "lidar", 0.1)[0][1, 3] == 0.0
    assert tf.lookup("elsewhere", "lidar", 0.0) is None


def test_panned_line_scanner_takes_its_pan_from_joint_states(tmp_path):
    bag = tmp_path / "pan"
    with Writer2(bag, version=9) as w:
        scans = w.add_connection("/scan", "sensor_msgs/msg/LaserScan", typestore=STORE)
        joints = w.add_connection("/joint_states", "sensor_msgs/msg/JointState", typestore=STORE)
        for k, pan in enumerate((0.0, np.pi / 2, -np.pi / 2)):
            t = 1.0 + k
            state = T["sensor_msgs/msg/JointState"](
                header=_header(t - 0.01, ""), name=["tilt", "pan"], position=np.array([9.0, pan]),
                velocity=np.zeros(0), effort=np.zeros(0),
            )  # fmt: skip
            scan = T["sensor_msgs/msg/LaserScan"](
                header=_header(t, "laser"), angle_min=0.0, angle_max=0.0, angle_increment=0.1,
                time_increment=0.0, scan_time=0.0, range_min=0.1, range_max=30.0,
                ranges=np.array([4.0], np.float32), intensities=np.zeros(0, np.float32),
            )  # fmt: skip
            w.write(
                joints, int(t * 1e9) - 1, STORE.serialize_cdr(state, "sensor_msgs/msg/JointState")
            )
            w.write(scans, int(t * 1e9), STORE.serialize_cdr(scan, "sensor_msgs/msg/LaserScan"))
    with RosbagLoader(bag, pan_topic="/joint_states") as loader:
        assert loader.topic == "/scan" and loader.pose_source == "none"
        ends = np.array([loader[i].points[0] for i in range(3)])
    assert np.allclose(ends, [[4, 0, 0], [0, 4, 0], [0, -4, 0]], atol=1e-9)
    with pytest.raises(io.DataError, match="has no joint 'head'"):
        RosbagLoader(bag, pan_topic="/joint_states", pan_joint="head")[0]
    with pytest.raises(io.DataError, match="is not a sensor_msgs/JointState"):
        RosbagLoader(bag, pan_topic="/scan")

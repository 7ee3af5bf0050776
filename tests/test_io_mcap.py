"""The MCAP writer: read back with the mcap ROS 2 decoder and with rosbags (via RosbagLoader)."""

from __future__ import annotations

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

from undergrowth.io.mcap_writer import McapWriter, occupancy
from undergrowth.io.ros2_cdr import rotation_quaternion
from undergrowth.io.ros_msgs import quaternion_matrix, rotation_about
from undergrowth.io.rosbag import RosbagLoader


def read_ros2_messages(path):
    """(schema name, topic, log time [ns], decoded message) of every message in the file."""
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        return [
            (schema.name, channel.topic, message.log_time, ros_msg)
            for schema, channel, message, ros_msg in reader.iter_decoded_messages()
        ]


def _pose(yaw: float, t=(1.0, 2.0, 0.5)) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3] = rotation_about((0.2, 0.1, 1.0), yaw)
    m[:3, 3] = t
    return m


def test_real_kitti_frame_round_trip(tmp_path, shared_data):
    from undergrowth import io

    frame = io.open(shared_data / "semantickitti/sequences/00")[3]
    labels = (frame.fields["label"] & 0xFFFF).astype(np.uint16)
    path = tmp_path / "run.mcap"
    with McapWriter(path) as w:
        w.log_frame(frame.stamp, frame.points, labels, pose=frame.pose)
    with RosbagLoader(path, pose_topic="tf") as back:  # rosbags' CDR decoder and its TF
        got = back[0]
    assert np.array_equal(got.points, frame.points) and np.array_equal(got.fields["label"], labels)
    assert got.stamp == pytest.approx(frame.stamp, abs=1e-9)
    assert np.allclose(got.pose, frame.pose, atol=1e-9)


def test_clouds_grids_and_tf_decode_with_the_mcap_ros2_reader(tmp_path):
    rng = np.random.default_rng(3)
    points = rng.normal(size=(500, 3)).astype(np.float32)
    labels = rng.integers(0, 8, 500).astype(np.uint8)
    grid = rng.integers(-1, 101, (25, 40)).astype(np.int8)
    path = tmp_path / "out" / "map.mcap"
    with McapWriter(path, sensor_frame="velodyne", world_frame="map") as w:
        for k in range(3):
            w.write_pose(10.0 + k, _pose(0.3 * k))
            w.write_cloud(
                10.0 + k, points + k, labels, fields={"intensity": np.full(500, k, np.float32)}
            )
        w.write_grid(12.5, grid, (-4.0, 3.0), 0.2)
    msgs = list(read_ros2_messages(path))
    assert [m[1] for m in msgs].count("/undergrowth/points") == 3
    clouds = [m for m in msgs if m[0] == "sensor_msgs/msg/PointCloud2"]
    last = clouds[-1][3]
    assert [f.name for f in last.fields] == ["x", "y", "z", "label", "intensity"]
    assert (last.height, last.width, last.header.frame_id) == (1, 500, "velodyne")
    rec = np.frombuffer(bytes(last.data), dtype=np.dtype({
        "names": [f.name for f in last.fields], "offsets": [f.offset for f in last.fields],
        "formats": ["<f4", "<f4", "<f4", "u1", "<f4"], "itemsize": last.point_step}))  # fmt: skip
    assert np.array_equal(np.stack([rec["x"], rec["y"], rec["z"]], 1), points + 2)
    assert np.array_equal(rec["label"], labels) and np.all(rec["intensity"] == 2)
    assert clouds[-1][2] == 12_000_000_000
    (occ,) = [m[3] for m in msgs if m[0] == "nav_msgs/msg/OccupancyGrid"]
    assert (occ.info.width, occ.info.height) == (40, 25) and occ.header.frame_id == "map"
    assert occ.info.resolution == pytest.approx(0.2) and occ.info.origin.position.x == -4.0
    assert np.array_equal(np.array(occ.data, dtype=np.int8).reshape(25, 40), grid)
    tfs = [m[3].transforms[0] for m in msgs if m[0] == "tf2_msgs/msg/TFMessage"]
    q = tfs[2].transform.rotation
    assert tfs[2].child_frame_id == "velodyne" and tfs[2].header.frame_id == "map"
    assert np.allclose(quaternion_matrix(q.x, q.y, q.z, q.w), _pose(0.6)[:3, :3])
    with path.open("rb") as f:
        summary = make_reader(f).get_summary()
    assert {s.encoding for s in summary.schemas.values()} == {"ros2msg"}
    assert {c.message_encoding for c in summary.channels.values()} == {"cdr"}


def test_map_layers_become_occupancy_grids(tmp_path):
    rating = np.array([[0.0, 0.5], [1.0, np.nan]])
    elevation = np.array([[-1.0, 0.0], [np.nan, 3.0]])
    with McapWriter(tmp_path / "m.mcap") as w:
        w.log_map(1.0, {"rating": rating, "elevation": elevation}, (0.0, 0.0), 0.2)
    grids = {m[1]: m[3] for m in read_ros2_messages(tmp_path / "m.mcap")}
    assert list(grids["/undergrowth/map/rating"].data) == [0, 50, 100, -1]
    assert list(grids["/undergrowth/map/elevation"].data) == [0, 25, -1, 100]
    assert occupancy(np.full((2, 2), np.nan)).tolist() == [[-1, -1], [-1, -1]]


def test_a_failed_run_leaves_no_mcap(tmp_path):
    path = tmp_path / "broken.mcap"
    with pytest.raises(ValueError, match="grid must be a 2D int8"), McapWriter(path) as w:
        w.write_cloud(0.0, np.zeros((3, 3)))
        w.write_grid(0.0, np.zeros((3, 3)), (0, 0), 0.2)
    assert not list(tmp_path.iterdir())
    w2 = McapWriter(path)
    with pytest.raises(ValueError, match="labels|field 'label'"):
        w2.write_cloud(0.0, np.zeros((3, 3)), labels=np.zeros(2))
    with pytest.raises(ValueError, match="64-bit values beyond"):
        w2.write_cloud(0.0, np.zeros((1, 3)), fields={"big": np.array([2**40])})
    assert not path.exists()  # nothing until close()
    w2.write_cloud(0.0, np.zeros((1, 3)), fields={"small": np.array([7], np.int64)})
    w2.close()
    ((*_, msg),) = read_ros2_messages(path)
    assert [f.datatype for f in msg.fields] == [7, 7, 7, 5]  # int64 written as int32
    with pytest.raises(ValueError, match="closed"):
        w2.write_pose(0.0, np.eye(4))


@pytest.mark.parametrize("angle", [0.0, 0.5, np.pi - 1e-3, np.pi, -2.0])
@pytest.mark.parametrize("axis", [(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, -2, 0.5)])
def test_rotation_quaternion_inverts_quaternion_matrix(axis, angle):
    r = rotation_about(axis, angle)
    q = rotation_quaternion(r)
    assert np.allclose(quaternion_matrix(*q), r, atol=1e-9) and q[3] >= 0

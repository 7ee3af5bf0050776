"""ROS 1 bags (``.bag``) and ROS 2 bags (a folder with metadata.yaml, ``.db3``, ``.mcap``).

Read through ``rosbags`` (extra ``ros``). One frame per message of the chosen topic:
``sensor_msgs/PointCloud2`` (any field layout, ``ros_msgs.pointcloud2_to_frame``) or
``sensor_msgs/LaserScan`` (``ros_msgs.laserscan_to_frame``; the pan angle of a panned line
scanner comes from a ``sensor_msgs/JointState`` topic, joint ``pan_joint``, nearest stamp).

Poses, by ``pose_topic``: a ``nav_msgs/Odometry`` topic (its ``world_T_child`` pose, times
``child_T_sensor`` from TF when TF links the child frame to the cloud's frame), ``"tf"``
(``world_frame_T_sensor`` through /tf and /tf_static), ``"none"``, or None: the first
Odometry topic, else TF when the bag has /tf, else none. A pose is taken at the nearest
stamp (header stamps) and only when that is within ``max_pose_gap`` seconds of the frame;
otherwise the frame's pose is None (logged once).
"""

from __future__ import annotations

import bisect
import logging
import os
from pathlib import Path

import numpy as np

from undergrowth.io.base import DataError, Frame, check_index, require
from undergrowth.io.ros_msgs import (
    TfTree,
    laserscan_to_frame,
    pointcloud2_to_frame,
    pose_matrix,
    stamp_of,
)

__all__ = ["CLOUD", "SCAN", "RosbagLoader"]

log = logging.getLogger(__name__)

CLOUD = "sensor_msgs/msg/PointCloud2"
SCAN = "sensor_msgs/msg/LaserScan"
ODOM = "nav_msgs/msg/Odometry"
TF = "tf2_msgs/msg/TFMessage"
JOINTS = "sensor_msgs/msg/JointState"


def _open_reader(path: Path):
    highlevel = require("rosbags.highlevel", "ros", "Reading ROS bags")
    from rosbags.typesys import Stores, get_typestore

    if not path.exists():
        raise DataError(f"{path}: no such bag")
    bag = (
        path.parent if path.suffix == ".db3" and (path.parent / "metadata.yaml").exists() else path
    )
    try:
        reader = highlevel.AnyReader([bag], default_typestore=get_typestore(Stores.LATEST))
        reader.open()
    except Exception as e:  # rosbags raises its own errors for unreadable bags
        raise DataError(f"{path}: cannot open the bag ({type(e).__name__}: {e})") from None
    return reader


class RosbagLoader:
    """Frames of one PointCloud2 or LaserScan topic of a ROS 1 or ROS 2 bag (module doc).

    Args:
        path: a ``.bag``, a ROS 2 bag folder, a ``.db3`` or a ``.mcap``.
        topic: the frame topic; default the first PointCloud2 topic, else the first
            LaserScan topic.
        pose_topic: see the module doc.
        world_frame: the TF frame poses are given in (None: the root of the TF tree).
        max_pose_gap: [s] largest stamp difference between a frame and its pose.
        pan_topic, pan_joint, pan_axis: the JointState topic and joint of a panned
            LaserScan, and the pan axis in the scan's frame.
        keep_invalid: keep points without a return as NaN instead of dropping them.
    """

    name = "rosbag"

    def __init__(
        self,
        path: str | os.PathLike[str],
        topic: str | None = None,
        pose_topic: str | None = None,
        world_frame: str | None = None,
        max_pose_gap: float = 0.1,
        pan_topic: str | None = None,
        pan_joint: str = "pan",
        pan_axis=(0.0, 0.0, 1.0),
        keep_invalid: bool = False,
    ) -> None:
        self.path = Path(path)
        self.world_frame, self.max_pose_gap = world_frame, max_pose_gap
        self.pan_joint, self.pan_axis, self.keep_invalid = pan_joint, pan_axis, keep_invalid
        self.reader = _open_reader(self.path)
        try:
            self._index(topic, pose_topic, pan_topic)
        except BaseException:
            self.close()
            raise
        self._warned = False

    def topics(self) -> dict[str, str]:
        """Topic -> message type of the whole bag."""
        return {c.topic: c.msgtype for c in self.reader.connections}

    def _pick(self, topic: str | None) -> str:
        types = self.topics()
        if topic is None:
            for wanted in (CLOUD, SCAN):
                topic = next((t for t, m in types.items() if m == wanted), None)
                if topic:
                    return topic
            listing = ", ".join(f"{t} ({m})" for t, m in types.items()) or "no topics at all"
            raise DataError(f"{self.path}: no PointCloud2 or LaserScan topic ({listing})")
        if topic not in types:
            raise DataError(f"{self.path}: no topic {topic!r}; topics: {', '.join(types)}")
        if types[topic] not in (CLOUD, SCAN):
            raise DataError(f"{self.path}: {topic} is {types[topic]}, not PointCloud2/LaserScan")
        return topic

    def _index(self, topic: str | None, pose_topic: str | None, pan_topic: str | None) -> None:
        self.topic = self._pick(topic)
        self.msgtype = self.topics()[self.topic]
        types = self.topics()
        if pose_topic is None:
            odom = [t for t, m in types.items() if m == ODOM]
            has_tf = any(m == TF for m in types.values())
            pose_topic = odom[0] if odom else ("tf" if has_tf else "none")
        if pose_topic not in ("tf", "none") and types.get(pose_topic) != ODOM:
            raise DataError(f"{self.path}: pose topic {pose_topic!r} is not a nav_msgs/Odometry")
        if pan_topic is not None and types.get(pan_topic) != JOINTS:
            raise DataError(f"{self.path}: pan topic {pan_topic!r} is not a sensor_msgs/JointState")
        self.pose_topic, self.pan_topic = pose_topic, pan_topic
        self.tf, self.pan = TfTree(), ([], [])
        self.odom_stamps, self.odom_poses, self.odom_child = [], [], ""
        try:
            self.times = self._scan()
        except DataError:
            raise
        except Exception as e:  # rosbags' reader and deserialiser raise their own errors
            raise DataError(f"{self.path}: corrupt bag ({type(e).__name__}: {e})") from None
        if not self.times:
            raise DataError(f"{self.path}: topic {self.topic} has no messages")
        self.pose_source = "none" if pose_topic == "none" else "dataset"

    def _scan(self) -> list[int]:
        """One pass: bag times of the frame messages, and every pose, TF and pan message."""
        wanted = {self.topic, self.pose_topic, self.pan_topic}
        conns = [c for c in self.reader.connections if c.topic in wanted or c.msgtype == TF]
        times = []
        for conn, t, raw in self.reader.messages(connections=conns):
            if conn.topic == self.topic:
                times.append(t)
                continue
            msg = self.reader.deserialize(raw, conn.msgtype)
            if conn.msgtype == TF:
                static = conn.topic.endswith("tf_static")
                for tr in msg.transforms:
                    pose = pose_matrix(tr.transform.translation, tr.transform.rotation)
                    self.tf.add(tr.header.frame_id, tr.child_frame_id, stamp_of(tr.header),
                                pose, static)  # fmt: skip
            elif conn.msgtype == ODOM:
                pose = msg.pose.pose
                self.odom_stamps.append(stamp_of(msg.header))
                self.odom_poses.append(pose_matrix(pose.position, pose.orientation))
                self.odom_child = msg.child_frame_id.lstrip("/")
            elif conn.msgtype == JOINTS and self.pan_joint in msg.name:
                self.pan[0].append(stamp_of(msg.header))
                self.pan[1].append(float(msg.position[list(msg.name).index(self.pan_joint)]))
        return times

    def __len__(self) -> int:
        return len(self.times)

    def _message(self, j: int):
        t = self.times[j]
        nth = j - bisect.bisect_left(self.times, t)  # messages sharing one bag time, in order
        conns = [c for c in self.reader.connections if c.topic == self.topic]
        hits = self.reader.messages(connections=conns, start=t, stop=t + 1)
        for k, (conn, _, raw) in enumerate(hits):
            if k == nth:
                return self.reader.deserialize(raw, conn.msgtype)
        raise DataError(f"{self.path}: message {j} of {self.topic} vanished while reading")

    def __getitem__(self, i: int) -> Frame:
        j = check_index(i, len(self.times), self.path)
        what = f"{self.path}:{self.topic}[{j}]"
        try:
            msg = self._message(j)
        except DataError:
            raise
        except Exception as e:  # a message the bag's index points to but cannot be decoded
            raise DataError(f"{what}: corrupt message ({type(e).__name__}: {e})") from None
        if self.msgtype == CLOUD:
            frame = pointcloud2_to_frame(msg, what, self.keep_invalid)
        else:
            pan = self._pan(stamp_of(msg.header), what)
            frame = laserscan_to_frame(msg, pan, self.pan_axis, self.keep_invalid)
        if frame.stamp == 0.0:
            frame.stamp = 1e-9 * self.times[j]
        frame.name = f"{self.topic}[{j}]"
        frame.pose = self._pose(msg.header.frame_id, frame.stamp, what)
        frame.pose_source = "none" if frame.pose is None else "dataset"
        return frame

    def _pan(self, stamp: float, what: str) -> float | None:
        if self.pan_topic is None:
            return None
        stamps, angles = self.pan
        if not stamps:
            raise DataError(f"{what}: {self.pan_topic} has no joint {self.pan_joint!r}")
        k = int(np.argmin(np.abs(np.asarray(stamps) - stamp)))
        return angles[k]

    def _pose(self, sensor_frame: str, stamp: float, what: str) -> np.ndarray | None:
        found = None
        if self.pose_topic == "tf":
            found = self.tf.lookup(self.world_frame, sensor_frame, stamp)
        elif self.pose_topic != "none" and self.odom_stamps:
            stamps = np.asarray(self.odom_stamps)
            k = int(np.argmin(np.abs(stamps - stamp)))
            pose, gap = self.odom_poses[k], abs(stamps[k] - stamp)
            mount = (
                self.tf.lookup(self.odom_child, sensor_frame, stamp) if self.odom_child else None
            )
            if mount is not None:
                pose, gap = pose @ mount[0], max(gap, mount[1])
            found = (pose, gap)
        if found is not None and found[1] <= self.max_pose_gap:
            return found[0]
        if self.pose_topic != "none" and not self._warned:
            self._warned = True
            gap = "no transform" if found is None else f"a stamp gap of {found[1]:.3g} s"
            log.warning("%s: no pose from %s (%s); pose is None", what, self.pose_topic, gap)
        return None

    def close(self) -> None:
        """Closes the bag (also done when the loader is garbage-collected)."""
        if getattr(self, "reader", None) is not None:
            self.reader.close()
            self.reader = None

    def __enter__(self) -> RosbagLoader:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __del__(self) -> None:
        self.close()

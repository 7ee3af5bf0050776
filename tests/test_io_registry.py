"""The loader registry, path guessing, the Frame contract and the optional-import hints."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from undergrowth import io
from undergrowth.io.base import Dataloader, atomic_write
from undergrowth.io.mcap_writer import McapWriter
from undergrowth.io.odometry import KissIcpOdometry
from undergrowth.io.pcd_write import write_pcd
from undergrowth.io.ply import write_ply
from undergrowth.io.rosbag import RosbagLoader
from undergrowth.viz.rerun_viz import RerunVisualizer


def test_registry_lists_every_loader():
    assert io.loaders() == ["kitti", "pcd", "ply", "rellis", "rosbag", "semantickitti"]
    for name, cls in io.registry.items():
        assert cls.name == name


@pytest.mark.parametrize(
    "relative, expected",
    [
        ("semantickitti/sequences/00", "semantickitti"),
        ("semantickitti/sequences/00/velodyne", "semantickitti"),
        ("semantickitti/sequences/00/velodyne/000003.bin", "kitti"),
        ("patchwork_ouster128", "pcd"),
        ("patchwork_ouster128/000002.pcd", "pcd"),
        ("embag_rosbag/test.bag", "rosbag"),
    ],
)
def test_guess_from_the_real_data_layout(shared_data, relative, expected):
    assert io.guess(shared_data / relative) == expected


def test_every_real_loader_yields_frames_that_keep_the_contract(shared_data):
    for relative in ("semantickitti/sequences/10", "patchwork_ouster128", "embag_rosbag/test.bag"):
        loader = io.open(shared_data / relative)
        assert isinstance(loader, Dataloader) and loader.pose_source in io.base.POSE_SOURCES
        frame = loader[-1]
        n = len(frame)
        assert frame.points.shape == (n, 3) and frame.points.dtype.kind == "f"
        assert all(v.shape[0] == n for v in frame.fields.values())
        assert frame.column is None or (
            frame.column.shape == (n,) and frame.column.dtype == np.int32
        )
        assert frame.pose is None or frame.pose.shape == (4, 4)
        assert frame.pose_source == ("none" if frame.pose is None else "dataset")


def test_guess_and_open_errors(tmp_path):
    with pytest.raises(io.DataError, match="no such file or folder"):
        io.guess(tmp_path / "missing")
    (tmp_path / "notes.txt").write_text("x")
    with pytest.raises(io.DataError, match="cannot tell which loader"):
        io.open(tmp_path / "notes.txt")
    with pytest.raises(ValueError, match="unknown dataloader 'lidar'"):
        io.open(tmp_path / "notes.txt", dataloader="lidar")
    write_ply(tmp_path / "plys" / "a.ply", np.zeros((2, 3)))
    write_pcd(tmp_path / "pcds" / "a.pcd", np.zeros((2, 3)))
    assert io.guess(tmp_path / "plys") == "ply" and io.guess(tmp_path / "pcds") == "pcd"
    assert issubclass(io.DataError, ValueError)


def test_atomic_write_keeps_the_old_file_on_failure(tmp_path):
    path = tmp_path / "result.txt"
    path.write_text("complete")
    with pytest.raises(RuntimeError), atomic_write(path, "w") as f:
        f.write("half")
        raise RuntimeError("crash while writing")
    assert path.read_text() == "complete" and [p.name for p in tmp_path.iterdir()] == ["result.txt"]


@pytest.mark.parametrize(
    "module, extra, make",
    [
        ("rosbags", "ros", lambda p: RosbagLoader(p / "x.bag")),
        ("mcap", "mcap", lambda p: McapWriter(p / "x.mcap")),
        ("rerun", "rerun", lambda p: RerunVisualizer(p / "x.rrd")),
        ("kiss_icp", "odometry", lambda p: KissIcpOdometry()),
    ],
)
def test_a_missing_optional_package_says_which_extra_to_install(
    tmp_path, monkeypatch, module, extra, make
):
    for name in [m for m in sys.modules if m == module or m.startswith(module + ".")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, module, None)  # makes `import module` fail
    with pytest.raises(ImportError, match=rf"pip install 'undergrowth\[{extra}\]'"):
        make(tmp_path)
    assert not list(tmp_path.iterdir())

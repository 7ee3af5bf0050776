"""Visualisers behind one protocol: the null one, the Rerun .rrd writer, and the MCAP writer."""

from __future__ import annotations

import numpy as np
import pytest
from rerun.chunk import RrdReader

from undergrowth.io.mcap_writer import McapWriter
from undergrowth.viz.colors import CLASS_COLORS, OBSTACLE_COLORS, colors_of
from undergrowth.viz.rerun_viz import RerunVisualizer, layer_image
from undergrowth.viz.visualizer import NullVisualizer, Visualizer, open_visualizer


def _chunks(path):
    """entity path -> list of record batches logged to it."""
    out: dict[str, list] = {}
    for chunk in RrdReader(path).stream():
        out.setdefault(chunk.entity_path, []).append(chunk.to_record_batch())
    return out


def _column(batches, suffix):
    for batch in batches:
        for name in batch.schema.names:
            if name.endswith(suffix):
                return batch.column(name)
    raise KeyError(suffix)


def test_every_visualiser_follows_the_protocol(tmp_path):
    assert isinstance(NullVisualizer(), Visualizer)
    rr = RerunVisualizer(tmp_path / "a.rrd")
    mc = McapWriter(tmp_path / "a.mcap")
    assert isinstance(rr, Visualizer) and isinstance(mc, Visualizer)
    rr.close()
    mc.close()
    assert isinstance(open_visualizer("mcap", tmp_path / "b.mcap"), McapWriter)
    with pytest.raises(ValueError, match="unknown visualiser 'vtk'"):
        open_visualizer("vtk")
    with pytest.raises(ValueError, match="give a path"):
        open_visualizer("rerun")


def test_null_visualiser_counts_and_shows_nothing(tmp_path):
    with open_visualizer("null") as viz:
        viz.log_frame(0.0, np.zeros((5, 3)), np.zeros(5, np.uint8))
        viz.log_pose(0.0, np.eye(4))
        viz.log_map(0.0, {"rating": np.zeros((2, 2))}, (0.0, 0.0), 0.2)
    assert (viz.frames, viz.poses, viz.maps) == (1, 1, 1)


def test_rerun_recording_holds_points_colours_pose_and_map(tmp_path):
    rng = np.random.default_rng(0)
    points = rng.normal(size=(300, 3)).astype(np.float32)
    labels = rng.integers(0, 6, 300).astype(np.uint8)
    pose = np.eye(4)
    pose[:3, 3] = (4.0, -1.0, 0.3)
    layers = {
        "elevation": rng.normal(size=(10, 12)),
        "obstacle": rng.integers(0, 8, (10, 12)).astype(float),
        "rating": rng.random((10, 12)),
    }
    layers["elevation"][2, 3] = np.nan
    path = tmp_path / "run" / "run.rrd"
    with RerunVisualizer(path) as viz:
        viz.log_frame(0.5, points, labels, pose=pose)
        viz.log_frame(0.6, points[:10])
        viz.log_map(0.6, layers, (-1.0, -1.0), 0.5)
        assert not path.exists()  # written under a temporary name until closed
    assert sorted(p.name for p in path.parent.iterdir()) == ["run.rrd"]
    chunks = _chunks(path)
    assert {"/world/sensor", "/world/sensor/points", "/world/map", "/map/rating"} <= set(chunks)
    # The frames' rows may come in any order and any chunking: find the 300-point one.
    rows = []
    for batch in chunks["/world/sensor/points"]:
        names = batch.schema.names
        pos = next(n for n in names if n.endswith("Points3D:positions"))
        col = next((n for n in names if n.endswith("Points3D:colors")), None)
        for i in range(batch.num_rows):
            xyz = np.asarray(batch.column(pos)[i].values.flatten()).reshape(-1, 3)
            rgba = None if col is None else np.asarray(batch.column(col)[i].values)
            rows.append((xyz, rgba))
    first, colours = next((x, c) for x, c in rows if len(x) == len(points))
    assert np.array_equal(first, points)
    expected = (colors_of(labels, CLASS_COLORS) * 255 + 0.5).astype(np.uint32)
    packed = (expected[:, 0] << 24) | (expected[:, 1] << 16) | (expected[:, 2] << 8) | 0xFF
    assert np.array_equal(colours, packed)  # Rerun stores RGBA packed in a uint32
    translation = _column(chunks["/world/sensor"], "Transform3D:translation")[0].as_py()
    assert np.allclose(translation, [pose[:3, 3]])
    cells = np.asarray(_column(chunks["/world/map"], "Points3D:positions")[0].values.flatten())
    cells = cells.reshape(-1, 3)
    assert len(cells) == 119  # 10 x 12 cells, one without elevation
    assert np.allclose(cells[0], (-1.0 + 0.25, -1.0 + 0.25, layers["elevation"][0, 0]), atol=1e-6)


def test_layer_images_are_north_up_and_use_the_palette():
    layer = np.array([[1.0, 3.0], [np.nan, 6.0]])  # row 0 is the southern row
    img = layer_image("obstacle", layer)
    assert img.shape == (2, 2, 3) and img.dtype == np.uint8
    assert np.array_equal(img[1, 0], np.round(colors_of(np.array([1]), OBSTACLE_COLORS)[0] * 255))
    assert np.array_equal(img[0, 0], [153, 153, 153])  # NaN: grey
    ramp = layer_image("elevation", np.array([[0.0, 1.0]]))
    assert not np.array_equal(ramp[0, 0], ramp[0, 1])


def test_rerun_abort_leaves_nothing(tmp_path):
    with pytest.raises(ValueError, match="finite 4x4"), RerunVisualizer(tmp_path / "x.rrd") as viz:
        viz.log_pose(0.0, np.full((4, 4), np.nan))
    assert not list(tmp_path.iterdir())

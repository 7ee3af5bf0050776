"""PCD reader and writer: the real Ouster-128 files, round trips of random layouts, bad files."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from undergrowth import io
from undergrowth.io import lzf
from undergrowth.io.pcd import PcdLoader, read_pcd
from undergrowth.io.pcd_write import write_pcd

OUSTER = "patchwork_ouster128"


@pytest.mark.parametrize("name, returns", [("000000", 205_898), ("000002", 207_690)])
def test_real_ouster_frames_are_organised_1875_by_128(shared_data, name, returns):
    path = shared_data / OUSTER / f"{name}.pcd"
    cloud, header = read_pcd(path)
    assert (header.width, header.height, header.points, header.data) == (
        1875,
        128,
        240_000,
        "binary_compressed",
    )
    assert cloud.dtype.names == ("x", "y", "z", "timestamp", "intensity", "ring", "azimuth")
    assert cloud["timestamp"].dtype == np.float64 and cloud["ring"].dtype == np.uint16
    frame = io.open(path)[0]
    assert len(frame) == returns  # pixels stored as (0, 0, 0) have no return
    assert frame.points.dtype == np.float32 and np.isfinite(frame.points).all()
    assert frame.column.dtype == np.int32 and frame.column.max() == 1874
    # a column is one firing: its far returns share a bearing to within the beams' azimuth
    # offsets (a degree or two), and the bearing turns clockwise by 360/1875 deg per column
    p = frame.points.astype(np.float64)
    far = np.hypot(p[:, 0], p[:, 1]) > 3.0
    bearing, col = np.arctan2(p[far, 1], p[far, 0]), frame.column[far]
    mean = np.arctan2(
        np.bincount(col, np.sin(bearing), 1875), np.bincount(col, np.cos(bearing), 1875)
    )
    spread = np.degrees(np.abs(np.angle(np.exp(1j * (bearing - mean[col])))))
    assert np.median(spread) < 2.0
    step = np.degrees(np.angle(np.exp(1j * np.diff(mean))))
    assert np.median(step) == pytest.approx(-360.0 / 1875, abs=0.01)
    # the row index is the stored beam for every return
    assert np.array_equal(frame.fields["row"], frame.fields["ring"].astype(np.int32))
    assert np.array_equal(cloud["x"][frame.fields["index"]], frame.points[:, 0])
    assert frame.stamp > 1.6e9


def test_real_ouster_keep_invalid_returns_every_pixel_as_nan(shared_data):
    frame = PcdLoader(shared_data / OUSTER / "000000.pcd", keep_invalid=True)[0]
    assert len(frame) == 240_000 and "index" not in frame.fields
    assert np.isfinite(frame.points).all(axis=1).sum() == 205_898
    assert np.array_equal(frame.column, np.arange(240_000) % 1875)


def test_folder_loader_reads_files_in_name_order(shared_data):
    loader = io.open(shared_data / OUSTER)
    assert loader.name == "pcd" and len(loader) == 2
    assert [loader[0].name, loader[-1].name] == ["000000", "000002"]
    with pytest.raises(IndexError):
        loader[2]


_FIELD_DTYPES = st.sampled_from(["f4", "f8", "u1", "u2", "u4", "u8", "i1", "i2", "i4", "i8"])


@st.composite
def clouds(draw):
    n = draw(st.integers(0, 40))
    point_dtype = draw(st.sampled_from(["f4", "f8"]))
    finite = {"allow_nan": False, "allow_infinity": False}
    points = draw(
        hnp.arrays(point_dtype, (n, 3), elements=st.floats(-1e3, 1e3, width=32, **finite))
    )
    fields = {}
    for k in range(draw(st.integers(0, 4))):
        dtype = np.dtype(draw(_FIELD_DTYPES))
        shape = (n,) if draw(st.booleans()) else (n, draw(st.integers(2, 3)))
        elements = st.floats(-1e6, 1e6, width=32, **finite) if dtype.kind == "f" else None
        fields[f"f{k}"] = draw(hnp.arrays(dtype, shape, elements=elements))
    return points, fields


@settings(
    max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(cloud=clouds(), data=st.sampled_from(["ascii", "binary", "binary_compressed"]))
def test_write_then_read_gives_the_same_fields_for_any_layout(tmp_path, cloud, data):
    points, fields = cloud
    path = write_pcd(tmp_path / "c.pcd", points, fields, data=data)
    back, header = read_pcd(path)
    assert header.points == len(points) and header.data == data
    for i, axis in enumerate("xyz"):
        assert back[axis].dtype == points.dtype
        assert np.array_equal(back[axis], points[:, i])
    for name, values in fields.items():
        assert back[name].dtype == values.dtype, name
        assert np.array_equal(back[name], values), name


def test_organised_cloud_keeps_columns_and_rows(tmp_path):
    points = np.arange(36, dtype=np.float32).reshape(12, 3) + 1.0
    points[5] = np.nan
    path = write_pcd(tmp_path / "o.pcd", points, {"intensity": np.arange(12.0)}, width=4, height=3)
    frame = io.open(path)[0]
    assert len(frame) == 11
    assert np.array_equal(frame.column, np.delete(np.arange(12) % 4, 5))
    assert np.array_equal(frame.fields["row"], np.delete(np.arange(12) // 4, 5))
    assert np.array_equal(frame.fields["index"], np.delete(np.arange(12), 5))


def test_padding_fields_and_missing_count_line(tmp_path):
    body = np.zeros(2, dtype=[("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("_", "u1", (4,))])
    body["x"] = (1.0, 2.0)
    text = (
        "VERSION .7\nFIELDS x y z _\nSIZE 4 4 4 1\nTYPE F F F U\nWIDTH 2\nHEIGHT 1\n"
        "POINTS 2\nDATA binary\n"
    )
    # no COUNT line means COUNT 1 for every field; so the padding here is 1 byte, not 4
    raw = (
        text.encode()
        + np.zeros(2, dtype=[("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("_", "u1")]).tobytes()
    )
    (tmp_path / "p.pcd").write_bytes(raw)
    frame = io.open(tmp_path / "p.pcd", keep_invalid=True)[0]
    assert len(frame) == 2 and frame.fields == {}


def _pcd_text(**overrides) -> str:
    lines = {
        "FIELDS": "x y z",
        "SIZE": "4 4 4",
        "TYPE": "F F F",
        "COUNT": "1 1 1",
        "WIDTH": "2",
        "HEIGHT": "1",
        "POINTS": "2",
        "DATA": "ascii",
    }
    lines.update(overrides)
    return "VERSION 0.7\n" + "".join(f"{k} {v}\n" for k, v in lines.items() if v is not None)


@pytest.mark.parametrize(
    "overrides, body, message",
    [
        ({"TYPE": "F F X"}, "1 2 3\n4 5 6\n", "unknown TYPE 'X'"),
        ({"SIZE": "4 4 3"}, "1 2 3\n4 5 6\n", "TYPE F SIZE 3"),
        ({"POINTS": "3"}, "1 2 3\n4 5 6\n", "POINTS 3 is not WIDTH x HEIGHT"),
        ({"WIDTH": "3", "POINTS": "3"}, "1 2 3\n4 5 6\n", "6 values in the ascii data"),
        ({"SIZE": "4 4"}, "1 2 3\n4 5 6\n", "SIZE has 2 entries for 3 FIELDS"),
        ({"DATA": "binary_lz4"}, "", "DATA 'binary_lz4'"),
        ({"DATA": None}, "1 2 3\n", "no DATA line"),
        ({"WIDTH": None}, "1 2 3\n4 5 6\n", "no WIDTH line"),
        ({"FIELDS": "x y w"}, "1 2 3\n4 5 6\n", "lack x, y and z"),
        ({}, "1 2 3\n4 five 6\n", "no number"),
        ({"COUNT": "1 1 " + "1" + "0" * 30}, "1 2 3\n", "bytes per point"),  # found by fuzzing
    ],
)
def test_bad_headers_and_bodies_name_the_file_and_the_fault(tmp_path, overrides, body, message):
    path = tmp_path / "bad.pcd"
    path.write_text(_pcd_text(**overrides) + body)
    with pytest.raises(io.DataError, match=message) as err:
        io.open(path)[0]
    assert str(path) in str(err.value)


def test_truncated_binary_is_refused(tmp_path):
    path = write_pcd(tmp_path / "t.pcd", np.ones((100, 3), np.float32), data="binary")
    path.write_bytes(path.read_bytes()[:-7])
    with pytest.raises(io.DataError, match="truncated or POINTS is wrong"):
        read_pcd(path)


def test_corrupt_lzf_is_refused(tmp_path):
    points = np.random.default_rng(1).normal(size=(200, 3)).astype(np.float32)
    path = write_pcd(tmp_path / "c.pcd", np.repeat(points, 3, axis=0), data="binary_compressed")
    raw = bytearray(path.read_bytes())
    start = raw.index(b"DATA binary_compressed\n") + len(b"DATA binary_compressed\n") + 8
    raw[start] = 0xFF  # a back-reference as the very first token: before the start of output
    path.write_bytes(bytes(raw))
    with pytest.raises(io.DataError, match="corrupt LZF"):
        read_pcd(path)
    path.write_bytes(bytes(raw[: start + 20]))  # cut short
    with pytest.raises(io.DataError, match="compressed data"):
        read_pcd(path)


def test_missing_file_and_empty_folder(tmp_path):
    with pytest.raises(io.DataError, match="no such"):
        PcdLoader(tmp_path / "nope.pcd")
    with pytest.raises(io.DataError, match="no .pcd files"):
        PcdLoader(tmp_path)


def test_writer_refuses_what_pcd_cannot_hold(tmp_path):
    with pytest.raises(ValueError, match="field name"):
        write_pcd(tmp_path / "a.pcd", np.zeros((1, 3)), {"bad name": np.zeros(1)})
    with pytest.raises(ValueError, match="WIDTH x HEIGHT"):
        write_pcd(tmp_path / "a.pcd", np.zeros((4, 3)), width=3, height=2)
    assert not list(tmp_path.iterdir())


@settings(max_examples=60, deadline=None)
@given(
    st.binary(max_size=3000)
    | st.lists(st.sampled_from([b"ab", b"abc", b"\0" * 7]), max_size=400).map(b"".join)
)
def test_lzf_round_trip(data):
    packed = lzf.compress(data)
    assert lzf.decompress(packed, len(data)) == data


def test_lzf_decodes_a_hand_made_stream():
    # literal "ab", then a back-reference of length 7 at distance 2 (overlapping: "ababab a")
    stream = bytes([1]) + b"ab" + bytes([(5 << 5) | 0, 1])
    assert lzf.decompress(stream, 9) == b"ababababa"
    with pytest.raises(lzf.LzfError, match="not 10"):
        lzf.decompress(stream, 10)
    with pytest.raises(lzf.LzfError, match="more than 8"):
        lzf.decompress(stream, 8)
    with pytest.raises(lzf.LzfError, match="passes the end"):
        lzf.decompress(bytes([5]) + b"ab", 6)

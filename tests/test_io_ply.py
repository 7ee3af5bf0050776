"""PLY reader and writer: round trips of random vertex properties, other elements, bad files."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from undergrowth import io
from undergrowth.io.ply import PlyLoader, read_ply, write_ply

FORMATS = ["ascii", "binary_little_endian", "binary_big_endian"]


@st.composite
def vertices(draw):
    n = draw(st.integers(0, 30))
    finite = {"allow_nan": False, "allow_infinity": False, "width": 32}
    points = draw(
        hnp.arrays(
            draw(st.sampled_from(["f4", "f8"])), (n, 3), elements=st.floats(-1e4, 1e4, **finite)
        )
    )
    fields = {}
    for k in range(draw(st.integers(0, 4))):
        dtype = np.dtype(draw(st.sampled_from(["u1", "i1", "u2", "i2", "u4", "i4", "f4", "f8"])))
        elements = st.floats(-1e6, 1e6, **finite) if dtype.kind == "f" else None
        fields[f"p{k}"] = draw(hnp.arrays(dtype, (n,), elements=elements))
    return points, fields


@settings(
    max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(cloud=vertices(), fmt=st.sampled_from(FORMATS))
def test_write_then_read_gives_the_same_properties(tmp_path, cloud, fmt):
    points, fields = cloud
    path = write_ply(tmp_path / "v.ply", points, fields, fmt=fmt)
    frame = io.open(path)[0]
    assert frame.points.dtype == points.dtype and np.array_equal(frame.points, points)
    assert set(frame.fields) == set(fields)
    for name, values in fields.items():
        assert frame.fields[name].dtype == values.dtype and np.array_equal(
            frame.fields[name], values
        )
    assert frame.column is None and frame.pose is None


def _binary_with_faces_first(order: str) -> bytes:
    header = (
        "ply\nformat binary_{} 1.0\ncomment faces before vertices\nelement face 2\n"
        "property list uchar int vertex_indices\nproperty uchar flags\nelement vertex 3\n"
        "property float x\nproperty float y\nproperty float z\nproperty ushort intensity\n"
        "element edge 1\nproperty int a\nend_header\n"
    ).format("little_endian" if order == "<" else "big_endian")
    faces = b""
    for idx in ([0, 1, 2], [2, 1]):
        faces += np.array([len(idx)], "u1").tobytes() + np.array(idx, order + "i4").tobytes()
        faces += np.array([7], "u1").tobytes()
    dtype = np.dtype(
        [("x", order + "f4"), ("y", order + "f4"), ("z", order + "f4"), ("i", order + "u2")]
    )
    verts = np.array([(1, 2, 3, 10), (4, 5, 6, 20), (7, 8, 9, 30)], dtype=dtype)
    return header.encode() + faces + verts.tobytes() + np.array([5], order + "i4").tobytes()


@pytest.mark.parametrize("order", ["<", ">"])
def test_elements_with_lists_before_the_vertices_are_skipped(tmp_path, order):
    path = tmp_path / "mesh.ply"
    path.write_bytes(_binary_with_faces_first(order))
    frame = PlyLoader(path)[0]
    assert np.array_equal(frame.points, [[1, 2, 3], [4, 5, 6], [7, 8, 9]])
    assert frame.fields["intensity"].tolist() == [10, 20, 30]
    assert frame.fields["intensity"].dtype.isnative


def test_ascii_with_faces_first(tmp_path):
    text = (
        "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
        "element vertex 2\nproperty double x\nproperty double y\nproperty double z\n"
        "property uchar red\nend_header\n3 0 1 1\n1.5 2 3 255\n-4 5e-1 6 0\n"
    )
    (tmp_path / "a.ply").write_text(text)
    frame = io.open(tmp_path / "a.ply")[0]
    assert np.array_equal(frame.points, [[1.5, 2, 3], [-4, 0.5, 6]])
    assert frame.fields["red"].tolist() == [255, 0] and frame.fields["red"].dtype == np.uint8


_XYZ = "property float x\nproperty float y\nproperty float z\n"


def _ply(elements: str, body: str = "", fmt: str = "ascii") -> str:
    return f"ply\nformat {fmt} 1.0\n{elements}end_header\n{body}"


@pytest.mark.parametrize(
    "text, message",
    [
        (_ply("element face 1\nproperty uchar a\n", "1\n"), "no vertex element"),
        (_ply("element vertex 1\nproperty half x\n", "1\n"), "unknown PLY property type 'half'"),
        (_ply("element vertex 0\n", fmt="binary_middle_endian"), "format 'binary_middle_endian'"),
        ("plx\nformat ascii 1.0\nend_header\n", "not a PLY file"),
        (_ply("element vertex 3\n" + _XYZ, "1 2 3\n"), "1 vertex lines, the header declares 3"),
        (_ply("element vertex 1\nproperty float x\n", "1\n"), "lack x, y and z"),
        (_ply("element vertex 1\nproperty list uchar float x\n", "1 2\n"), "list property 'x'"),
        (_ply("element vertex 1\n" + _XYZ, "1 2 zz\n"), "no number"),
        (_ply("element vertex\n"), "cannot read the PLY header line"),
    ],
)
def test_bad_files_name_the_file_and_the_fault(tmp_path, text, message):
    path = tmp_path / "bad.ply"
    path.write_text(text)
    with pytest.raises(io.DataError, match=message) as err:
        PlyLoader(path)[0]
    assert str(path) in str(err.value)


def test_truncated_binary_vertices(tmp_path):
    path = write_ply(tmp_path / "t.ply", np.ones((50, 3), np.float32))
    path.write_bytes(path.read_bytes()[:-5])
    with pytest.raises(io.DataError, match="truncated or the vertex count is wrong"):
        read_ply(path)


def test_a_failed_write_leaves_no_file(tmp_path):
    with pytest.raises(ValueError, match="field 'b'"):
        write_ply(tmp_path / "x.ply", np.zeros((2, 3)), {"b": np.zeros(2, dtype=bool)})
    assert not list(tmp_path.iterdir())

"""ug.Config: defaults, YAML, errors naming the key, one mapping to the C++ side."""

from __future__ import annotations

import math

import pytest
import yaml

import undergrowth as ug
from undergrowth.config import schema


def test_ravon_defaults_from_design():
    c = ug.Config()
    assert (c.vehicle.length, c.vehicle.width, c.vehicle.height) == (2.4, 1.4, 2.0)
    assert (c.vehicle.wheel_diameter, c.vehicle.ground_clearance) == (0.8, 0.3)
    assert c.vehicle.climb_limit_deg == c.vehicle.descent_limit_deg == 45.0
    assert (c.vehicle.max_speed, c.vehicle.creep_speed) == (2.0, 0.05)
    assert c.vehicle.front_x - c.vehicle.length == pytest.approx(-2.0)  # footprint rear
    assert (c.mount.x, c.mount.y, c.mount.z) == (0.5, 0.0, 1.4)
    assert c.scan.max_range == 20.0


def test_every_cpp_field_is_a_python_field_with_the_same_default():
    c = ug.Config()
    core = c.to_core()
    entries = schema()
    assert len(entries) >= 25
    for e in entries:
        value = getattr(getattr(c, e["section"]), e["key"])
        assert value == e["default"]
        assert core.get(e["section"], e["key"]) == value
        assert e["doc"]


def test_changed_values_reach_the_cpp_side():
    c = ug.Config()
    c.vehicle.height = 2.5
    c.scan.ignore_footprint = False
    core = c.to_core()
    assert core.get("vehicle", "height") == 2.5
    assert core.get("scan", "ignore_footprint") is False


def test_yaml_round_trip(tmp_path):
    c = ug.Config()
    c.vehicle.height = 2.25
    c.scan.d_min = 1.0e-3
    path = tmp_path / "robot.yaml"
    c.to_yaml(path)
    assert ug.Config.from_yaml(path) == c
    assert [p.name for p in tmp_path.iterdir()] == ["robot.yaml"]  # no temporary left behind
    text = path.read_text()
    assert "# [m] height including sensors" in text


def test_partial_yaml_keeps_other_defaults(tmp_path):
    path = tmp_path / "c.yaml"
    path.write_text("vehicle:\n  height: 1.5\n")
    c = ug.Config.from_yaml(path)
    assert c.vehicle.height == 1.5
    assert c.vehicle.length == 2.4


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("vehicle:\n  lenght: 2.0\n", "vehicle.lenght: unknown key; did you mean 'length'?"),
        ("vehicle:\n  height: -1.0\n", "vehicle.height: Input should be greater than 0"),
        ("vehicle:\n  climb_limit_deg: 90\n", "vehicle.climb_limit_deg: Input should be less"),
        ("vehicle:\n  height: tall\n", "vehicle.height: Input should be a valid number"),
        ("vehicle:\n  height: true\n", "vehicle.height: Input should be a valid number"),
        ("scan:\n  d_min: 1e-3\n", "write 1.0e-3"),
        ("scan:\n  ignore_footprint: 1\n", "scan.ignore_footprint: Input should be a valid bool"),
        ("vehicel:\n  height: 2.0\n", "vehicel: unknown section; did you mean 'vehicle'?"),
        ("scan:\n  ground_band: 0.5\n", "scan.ground_band: must be smaller"),
        ("- 1\n- 2\n", "expected a mapping of sections"),
        ("vehicle: 3\n", "vehicle: expected a mapping"),
        ("vehicle: [\n", "not valid YAML"),
    ],
)
def test_bad_yaml_names_the_key(tmp_path, text, needle):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(ug.ConfigError) as err:
        ug.Config.from_yaml(path)
    assert needle in str(err.value)
    assert str(path) in str(err.value)


def test_missing_file_is_a_config_error(tmp_path):
    with pytest.raises(ug.ConfigError, match="cannot read"):
        ug.Config.from_yaml(tmp_path / "nope.yaml")


def test_empty_yaml_gives_defaults(tmp_path):
    path = tmp_path / "empty.yaml"
    path.write_text("")
    assert ug.Config.from_yaml(path) == ug.Config()


def test_assignment_is_checked():
    c = ug.Config()
    with pytest.raises(ug.ConfigError, match="vehicle.height"):
        c.vehicle.height = -2.0
    with pytest.raises(ug.ConfigError, match="did you mean 'height'"):
        c.vehicle.heigth = 2.0
    with pytest.raises(ug.ConfigError, match="scan.max_range"):
        c.scan.max_range = math.nan
    with pytest.raises(ug.ConfigError):
        c.vehicle = None
    assert c.vehicle.height == 2.0


def test_relations_are_checked_when_the_analyzer_is_built():
    c = ug.Config()
    c.vehicle.ground_clearance = 2.5  # above the 2.0 m height
    with pytest.raises(ug.ConfigError, match="vehicle.ground_clearance"):
        ug.ScanAnalyzer(c)


def test_config_is_copied_into_the_analyzer():
    c = ug.Config()
    a = ug.ScanAnalyzer(c)
    c.vehicle.height = 3.0
    assert a.config.vehicle.height == 2.0


def test_dump_config_text_loads_back_to_the_defaults():
    data = yaml.safe_load(ug.Config().to_yaml_text())
    assert ug.Config.from_dict(data) == ug.Config()
    assert set(data) == {
        "vehicle", "mount", "scan", "vegetation", "terrain", "cluster", "rating", "map", "sensors"
    }  # fmt: skip


def test_yaml_nested_deeper_than_the_limit_is_refused_before_parsing(tmp_path):
    from undergrowth.config import MAX_YAML_NESTING

    path = tmp_path / "deep.yaml"
    n = MAX_YAML_NESTING
    path.write_text("vehicle: " + "[" * n + "]" * n + "\n")  # parses; then a bad value
    with pytest.raises(ug.ConfigError) as err:
        ug.Config.from_yaml(path)
    assert "nested too deeply" not in str(err.value)
    path.write_text("vehicle: " + "[" * (n + 1) + "]" * (n + 1) + "\n")
    with pytest.raises(ug.ConfigError, match="nested too deeply"):
        ug.Config.from_yaml(path)

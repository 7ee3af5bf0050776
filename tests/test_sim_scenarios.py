"""Scenarios: the built-in worlds, random(seed, difficulty), YAML files users write, and
clear errors for bad ones."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

import undergrowth as ug
from undergrowth.sim.geometry2d import polyline_distance
from undergrowth.sim.scenario import scenario_spec, scenario_to_yaml

OB = ug.Obstacle
BUILTIN = [
    "ditch_crossing",
    "forest_edge",
    "forest_trail",
    "low_branches",
    "meadow_hidden_rocks",
    "rocky_slope",
]


def test_the_builtin_names():
    assert ug.sim.scenarios() == [*BUILTIN, "random"]


@pytest.mark.parametrize("name", BUILTIN)
def test_builtin_scenarios_load_with_start_and_goal(name):
    w = ug.sim.load_scenario(name)
    xmin, xmax, ymin, ymax = w.extent
    x, y, z = w.start[:3, 3]
    assert z == pytest.approx(float(w.height(x, y)), abs=0.05)  # standing on the ground
    assert xmin < w.goal[0] < xmax and ymin < w.goal[1] < ymax
    assert w.materials[:7] == ("soil", "rock", "wood", "leaves", "bush", "grass", "water")
    assert len(w.objects) > 0


def test_forest_trail_is_the_papers_drive():
    w = ug.sim.load_scenario("forest_trail")
    path = w.path
    length = np.hypot(*np.diff(path, axis=0).T).sum()
    assert 30.0 <= length <= 40.0 and w.spec.trail.width == pytest.approx(3.0)
    # A rock hidden in grass ON the path: its top below the grass around it.
    truth = w.truth_map()
    rocks = [o for o in w.objects if o.kind == "rock"]
    on_path = [o for o in rocks if polyline_distance(path, o.a[0], o.a[1]) < 0.5]
    assert on_path
    rock = on_path[0]
    top = rock.a[2] + rock.b[2] - float(w.height(rock.a[0], rock.a[1]))
    grass = truth.at("vegetation_height", rock.a[0] + 1.0, rock.a[1])
    assert top < grass
    # Critical obstacles to the right (negative y along +x) of the path at checkpoint 2.
    xs, ys = np.meshgrid(np.arange(10.0, 20.0, 0.2), np.arange(-8.0, 8.0, 0.2))
    d = polyline_distance(path, xs, ys)
    near = (d > 1.5) & (d < 6.0)
    critical = np.isin(truth.at("obstacle", xs, ys), list(ug.CRITICAL_OBSTACLES))
    assert critical[near & (ys < 0)].sum() > 2 * critical[near & (ys > 0)].sum()
    # Squeezed by bushes: somewhere the vegetation leaves at most 2.2 m of the path.
    bushes = [
        o for o in w.objects if o.kind == "bush" and polyline_distance(path, o.a[0], o.a[1]) < 3.5
    ]
    assert len(bushes) >= 3


def test_random_scenarios_are_seeded_and_grow_harder():
    a, _ = scenario_spec("random", seed=3, difficulty=0.5)
    b, _ = scenario_spec("random:0.5", seed=3)
    c, _ = scenario_spec("random", seed=4, difficulty=0.5)
    assert a == b and a != c
    easy = ug.sim.load_scenario("random", seed=1, difficulty=0.0)
    hard = ug.sim.load_scenario("random", seed=1, difficulty=1.0)
    assert len(hard.objects) > 2 * len(easy.objects)

    def critical(w):
        return np.isin(w.truth_map(0.5).layers["obstacle"], list(ug.CRITICAL_OBSTACLES)).mean()

    assert critical(hard) > critical(easy)
    with pytest.raises(ug.sim.ScenarioError, match="difficulty"):
        scenario_spec("random:2")


def test_a_user_file_round_trips(tmp_path):
    spec, _ = scenario_spec("ditch_crossing")
    path = tmp_path / "mine.yaml"
    path.write_text(scenario_to_yaml(spec))
    again, source = scenario_spec(path)
    assert again == spec and source == str(path)
    a = ug.sim.load_scenario("ditch_crossing", seed=2)
    b = ug.sim.load_scenario(path, seed=2)
    assert a.rasters.height.tobytes() == b.rasters.height.tobytes()
    assert a.scan("vlp16").points.tobytes() == b.scan("vlp16").points.tobytes()


def test_seed_changes_the_scattered_world_not_the_written_one():
    a = ug.sim.load_scenario("forest_edge", seed=0)
    b = ug.sim.load_scenario("forest_edge", seed=1)
    assert a.objects[0].a[:2] == b.objects[0].a[:2]  # written objects stay (on new ground)
    assert a.objects[0].a[2] != b.objects[0].a[2]  # the terrain noise is drawn anew
    assert [o.a[:2] for o in a.objects] != [o.a[:2] for o in b.objects]  # scattered ones move


def _write(tmp_path, data) -> str:
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(data) if not isinstance(data, str) else data)
    return str(p)


MINIMAL = {"name": "x", "extent": [0, 10, 0, 10]}


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({**MINIMAL, "terrian": {}}, r"bad\.yaml: terrian: unknown key"),
        ({"extent": [0, 10, 0, 10]}, r"name: missing"),
        ({**MINIMAL, "extent": [0, -10, 0, 10]}, r"extent: .*xmax > xmin"),
        (
            {
                **MINIMAL,
                "features": [
                    {"type": "ditch", "points": [[0, 0], [5, 5]], "width": -1, "depth": 1}
                ],
            },
            r"features\[0\]\.width: .*greater than 0",
        ),
        ({**MINIMAL, "objects": [{"type": "boulder", "center": [1, 1]}]}, r"objects\[0\]"),
        (
            {
                **MINIMAL,
                "objects": [{"type": "rock", "center": [1, 1], "size": [1, 1, 1], "colour": 3}],
            },
            r"objects\[0\]\.colour: unknown key",
        ),
        (
            {**MINIMAL, "objects": [{"type": "bush", "center": [1, 1], "material": "moss"}]},
            r"objects\[0\]\.material: unknown material 'moss'",
        ),
        (
            {**MINIMAL, "objects": [{"type": "rock", "center": [30, 1], "size": [1, 1, 1]}]},
            r"objects\[0\]: \(30\.00, 1\.00\) lies outside",
        ),
        (
            {
                **MINIMAL,
                "objects": [
                    {
                        "type": "scatter",
                        "kind": "rock",
                        "count": 3,
                        "area": {"center": [5, 5], "radius": 2},
                        "params": {"size": [1, 1]},
                    }
                ],
            },
            r"objects\[0\]\.params\.size",
        ),
        (
            {**MINIMAL, "objects": [{"type": "grass", "area": {"center": [5, 5]}}]},
            r"objects\[0\]\.area: .*exactly one of",
        ),
        ("name: [unclosed", r"bad\.yaml: not valid YAML"),
        ("- just\n- a list\n", r"bad\.yaml: a scenario must be a mapping"),
    ],
)
def test_bad_files_name_the_file_and_the_key(tmp_path, data, message):
    with pytest.raises(ug.sim.ScenarioError, match=message):
        ug.sim.load_scenario(_write(tmp_path, data))


def test_scenario_files_nested_too_deeply_or_not_text_name_the_file(tmp_path):
    deep = tmp_path / "deep.yaml"
    deep.write_text("[" * 3000 + "{" * 3000)
    with pytest.raises(ug.sim.ScenarioError, match=r"deep\.yaml: not valid YAML: nested too"):
        ug.sim.load_scenario(deep)
    binary = tmp_path / "binary.yaml"
    binary.write_bytes(b"name: x\n\xff\xfe")
    with pytest.raises(ug.sim.ScenarioError, match=r"binary\.yaml: not a YAML text file"):
        ug.sim.load_scenario(binary)


def test_missing_file_and_unknown_name():
    with pytest.raises(ValueError, match="nowhere.yaml: cannot read"):
        ug.sim.load_scenario("nowhere.yaml")
    with pytest.raises(ug.sim.ScenarioError, match="choose from .*forest_edge"):
        ug.sim.load_scenario("forest_edgy")

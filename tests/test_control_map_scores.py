"""Open-loop map scores along a trail (control.map_scores, sim-eval --open-loop)."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from undergrowth import Obstacle, sim
from undergrowth.cli import app
from undergrowth.control.evaluate import map_eval
from undergrowth.control.map_scores import (
    GROUND_BANDS,
    TrailScoring,
    _dilate,
    ground_scores,
    snapshot_scores,
    trail_scores,
)
from undergrowth.sim.results import TruthMap

runner = CliRunner()


def test_scoring_rejects_bad_distances():
    with pytest.raises(ValueError, match="corridor"):
        TrailScoring(corridor=0.0)
    with pytest.raises(ValueError, match="recall_reach"):
        TrailScoring(recall_reach=(5.0, 2.0))


# A truth map of 0.2 m cells over [-10, 10]^2 with one OVERHANGING cell at (5.1, 0.1), a
# straight trail along y = 0, and the robot at the origin heading +x.
def _scene():
    obstacle = np.zeros((100, 100), np.uint8)
    truth = TruthMap(layers={"obstacle": obstacle}, origin=np.array([-10.0, -10.0]),
                     resolution=0.2)  # fmt: skip
    row, col = truth.index(5.1, 0.1)
    obstacle[row, col] = int(Obstacle.OVERHANGING)
    trail = np.array([[-10.0, 0.0], [10.0, 0.0]])
    cells = np.array([[5.1, 0.1]])
    near = _dilate(obstacle > 0, 3)  # 0.6 m
    return truth, trail, cells, near


def _score(xy, kinds, yaw=0.0):
    truth, trail, cells, near = _scene()
    pose = np.eye(4)
    pose[:2, :2] = [[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]]
    return snapshot_scores(np.array(xy, float).reshape(-1, 2), np.array(kinds), pose, trail,
                           truth, cells, near)  # fmt: skip


def test_a_critical_field_on_the_truth_cell_finds_it_and_is_not_false():
    c = _score([[5.1, 0.1]], [int(Obstacle.OVERHANGING)])
    assert c["false"] == 0 and c["truth"] == 1 and c["found"] == 1


def test_false_fields_are_counted_by_type_only_near_the_trail_and_in_reach():
    step, neg = int(Obstacle.STEP), int(Obstacle.NEGATIVE)
    c = _score([[7.0, 0.5], [7.0, 3.0], [0.5, 0.0], [8.0, -1.0], [12.0, 0.0]],
               [step, step, step, neg, neg])  # fmt: skip
    # (7, 0.5) and (8, -1) are false; (7, 3) is off the corridor, (0.5, 0) too close and
    # (12, 0) out of reach
    assert c["false"] == 2 and c["false STEP"] == 1 and c["false NEGATIVE"] == 1
    assert c["truth"] == 1 and c["found"] == 0


def test_a_field_within_the_tolerance_is_true_but_finds_nothing_farther_than_found_within():
    c = _score([[5.6, 0.1]], [int(Obstacle.OVERHANGING)])
    assert c["false"] == 0 and c["found"] == 0 and c["truth"] == 1


def test_truth_behind_the_robot_is_not_scored():
    c = _score([[5.1, 0.1]], [int(Obstacle.OVERHANGING)], yaw=np.pi)
    assert c["truth"] == 0 and c["found"] == 0
    assert _score(np.zeros((0, 2)), [])["truth"] == 1  # nothing found with no critical field


# Ground: terrain at z = 0.1 x (a gentle rise), tall grass (0.8 m) for x in [4, 6), medium
# grass (0.4 m) for x in [6, 8), a rock (TACTILE) at (3.1, 0.1), bare elsewhere.
def _ground_truth():
    n = 100
    cx = -10.0 + (np.arange(n) + 0.5) * 0.2
    ground = np.tile((0.1 * cx).astype(np.float32), (n, 1))
    veg = np.zeros((n, n), np.float32)
    veg[:, (cx >= 4.0) & (cx < 6.0)] = 0.8
    veg[:, (cx >= 6.0) & (cx < 8.0)] = 0.4
    obstacle = np.zeros((n, n), np.uint8)
    truth = TruthMap(layers={"obstacle": obstacle, "ground_height": ground,
                             "vegetation_height": veg}, origin=np.array([-10.0, -10.0]),
                     resolution=0.2)  # fmt: skip
    obstacle[truth.index(3.1, 0.1)] = int(Obstacle.TACTILE)
    return truth


def test_ground_scores_by_vegetation_band_with_known_errors():
    truth = _ground_truth()
    xy = np.array([[2.1, 0.1], [4.9, 0.1], [5.1, 0.3], [6.5, 0.1], [3.1, 0.1], [2.1, 4.0],
                   [12.0, 0.1], [0.5, 0.1], [7.1, -0.1]])  # fmt: skip
    z = 0.1 * xy[:, 0] + np.array([0.01, 0.5, 0.1, -0.4, 0.6, 0.9, 0.9, 0.9, np.nan])
    c = ground_scores(xy, z, np.eye(4), np.array([[-10.0, 0.0], [10.0, 0.0]]), truth)
    # the rock's field, the one off the corridor, the ones out of reach and the unknown one
    # are not scored
    assert c["ground bare"] == 1 and c["high bare"] == 0 and c["low bare"] == 0
    assert c["abs bare"] == pytest.approx(0.01, abs=1e-4)
    assert c["ground tall"] == 2 and c["high tall"] == 1 and c["low tall"] == 0
    assert c["abs tall"] == pytest.approx(0.6, abs=1e-4)
    assert c["ground medium"] == 1 and c["low medium"] == 1 and c["high medium"] == 0
    assert c["ground low"] == 0
    strict = ground_scores(xy, z, np.eye(4), np.array([[-10.0, 0.0], [10.0, 0.0]]), truth,
                           TrailScoring(ground_error=0.05))  # fmt: skip
    assert strict["high tall"] == 2  # 0.1 m high now counts
    with pytest.raises(ValueError, match="elevations"):
        ground_scores(xy, z[:3], np.eye(4), np.array([[-10.0, 0.0], [10.0, 0.0]]), truth)
    with pytest.raises(ValueError, match="ground_error"):
        TrailScoring(ground_error=-0.1)
    assert [b[0] for b in GROUND_BANDS] == ["bare", "low", "medium", "tall"]


def test_trail_scores_on_an_easy_course():
    world = sim.load_scenario("random", seed=10000, difficulty=0.1)
    s = trail_scores(world, scoring=TrailScoring(period=2.0))
    length = float(np.sum(np.hypot(*np.diff(np.asarray(world.path), axis=0).T)))
    assert s["snapshots"] == pytest.approx(length / 2.0, abs=1.5)
    assert 0 <= s["found"] <= s["truth"]
    assert s["false"] == sum(s["false_by_type"].values())
    assert set(s["false_by_type"]) <= {o.name for o in Obstacle}
    g = s["ground"]
    assert g["bare"]["fields"] > 1000 and g["bare"]["mean_abs_m"] < 0.05  # bare ground is easy
    for band in g.values():
        assert band["high"] + band["low"] <= band["fields"] and band["mean_abs_m"] >= 0.0
    no_trail = sim.load_scenario("meadow_hidden_rocks")
    assert no_trail.path is None
    with pytest.raises(ValueError, match="trail"):
        trail_scores(no_trail)


def test_map_eval_sums_its_courses():
    rep = map_eval(2, seed=10, scoring=TrailScoring(period=4.0))
    rows, s = rep["courses"], rep["summary"]
    assert [r["course_seed"] for r in rows] == [10000, 10001]
    assert s["courses"] == 2 and s["false"] == sum(r["false"] for r in rows)
    assert s["found"] == sum(r["found"] for r in rows) <= s["truth"]
    assert s["false"] == sum(s["false_by_type"].values())
    for band, g in s["ground"].items():
        assert g["fields"] == sum(r["ground"][band]["fields"] for r in rows if band in r["ground"])
        assert 0.0 <= g["high_share"] <= 1.0 and 0.0 <= g["low_share"] <= 1.0


def test_sim_eval_open_loop_writes_json_and_rejects_what_does_not_apply(tmp_path):
    out = tmp_path / "map.json"
    r = runner.invoke(app, ["sim-eval", "--open-loop", "--courses", "1", "--seed", "10",
                            "--workers", "1", "--json", str(out)])  # fmt: skip
    assert r.exit_code == 0, r.output
    rep = json.loads(out.read_text())
    assert rep["summary"]["courses"] == 1 and rep["settings"]["corridor"] == 1.5
    assert "bare" in rep["summary"]["ground"] and "mean |error|" in r.output
    r = runner.invoke(app, ["sim-eval", "--open-loop", "--courses", "1", "-p", "speed=1"])
    assert r.exit_code == 2 and "--param" in r.output
    r = runner.invoke(app, ["sim-eval", "--open-loop", "--courses", "1", "--systems", "naive"])
    assert r.exit_code == 2 and "ours" in r.output

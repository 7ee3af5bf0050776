"""undergrowth sim-eval and the closed-loop part of undergrowth demo."""

import json

from typer.testing import CliRunner

from undergrowth.cli import app

runner = CliRunner()


def test_sim_eval_runs_two_tiny_courses_and_writes_valid_json(tmp_path):
    out = tmp_path / "eval.json"
    r = runner.invoke(app, ["sim-eval", "--courses", "2", "--seed", "1", "--sensor", "vlp16",
                            "--max-time", "2", "--workers", "1", "--json", str(out)])  # fmt: skip
    assert r.exit_code == 0, r.output
    assert "sim-eval" in r.output
    rep = json.loads(out.read_text())
    assert rep["settings"]["courses"] == 2 and rep["settings"]["sensor"] == "vlp16"
    assert len(rep["courses"]) == 2 * 3
    assert {c["system"] for c in rep["courses"]} == {"ours", "naive", "ground_only"}
    assert {c["course_seed"] for c in rep["courses"]} == {1000, 1001}
    for name, s in rep["summary"].items():
        assert s["courses"] == 2 and 0.0 <= s["success_rate"] <= 1.0, name
    for c in rep["courses"]:
        assert c["time_s"] <= 2.0 and c["ended"] in ("timeout", "reached", "stalled")
        # the same course has the same passage for every system; the easy courses are wide
        assert 0.7 < c["passage_tactile_m"] <= c["passage_m"] <= 3.0
    for seed in (1000, 1001):
        assert len({c["passage_m"] for c in rep["courses"] if c["course_seed"] == seed}) == 1
    for s in rep["summary"].values():
        assert s["narrowest_passage_m"] == min(c["passage_m"] for c in rep["courses"])
    assert "narrowest passage" in r.output


def test_sim_eval_rejects_unknown_systems_and_sensors(tmp_path):
    r = runner.invoke(app, ["sim-eval", "--courses", "1", "--systems", "ours,magic"])
    assert r.exit_code == 2 and "magic" in r.output
    r = runner.invoke(app, ["sim-eval", "--courses", "1", "--sensor", "kinect"])
    assert r.exit_code == 2 and "kinect" in r.output


def test_sim_eval_takes_control_parameters_and_the_truth_system(tmp_path):
    out = tmp_path / "eval.json"
    r = runner.invoke(app, ["sim-eval", "--courses", "1", "--seed", "2", "--systems", "truth",
                            "--max-time", "3", "--workers", "1", "--param", "replan_period=0.5",
                            "-p", "squeeze_margin=0.1", "--json", str(out)])  # fmt: skip
    assert r.exit_code == 0, r.output
    rep = json.loads(out.read_text())
    assert rep["settings"]["control_params"] == {"replan_period": 0.5, "squeeze_margin": 0.1}
    assert [c["system"] for c in rep["courses"]] == ["truth"]
    assert rep["courses"][0]["time_s"] <= 3.0


def test_sim_eval_rejects_bad_control_parameters_before_driving():
    for bad, word in (("nope=1", "nope"), ("replan_period", "NAME=VALUE"),
                      ("lookahead=fast", "lookahead"), ("lookahead=nan", "lookahead")):  # fmt: skip
        r = runner.invoke(app, ["sim-eval", "--courses", "1", "--param", bad])
        assert r.exit_code == 2 and word in r.output, (bad, r.output)


def test_demo_closed_loop_writes_fig_11_12_and_the_drive_table(tmp_path):
    from undergrowth.demo import forest_trail_drive

    summary, res = forest_trail_drive(tmp_path, max_time=4.0)
    assert summary["time_s"] <= 4.0 and summary["collisions"] == 0
    assert {"reached", "mean_speed_mps", "creep_time_s", "tactile_contacts", "back_offs"} <= set(
        summary
    )
    for picture in summary["pictures"]:
        assert (tmp_path / picture).stat().st_size > 30000
    assert len(res.path) == len(res.t) > 100

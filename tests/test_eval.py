"""undergrowth eval: the metric code on hand-made predictions, the truth mappings, the naive
baseline on a known scene, and the evaluation end to end on real frames and a simulated drive,
serially, on local processes and on a local Ray instance."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

import undergrowth as ug
from undergrowth import eval as ugeval
from undergrowth.cli import app
from undergrowth.eval.metrics import Counts, Prediction, Scope, count, prf, scores
from undergrowth.eval.systems import EvalFrame, NaiveGrid
from undergrowth.eval.truth import Truth, rellis_truth, semantickitti_truth

runner = CliRunner()
TRUTH_FIELDS = [f for f in Truth.__dataclass_fields__ if f != "tactile"]


def _truth(n: int, **masks) -> Truth:
    fields = [f for f in TRUTH_FIELDS if f != "instance"]
    kw = {f: np.zeros(n, bool) for f in fields}
    for k, idx in masks.items():
        kw[k][list(idx)] = True
    return Truth(**kw, instance=np.full(n, -1, np.int64))


def _pred(n: int, ground=(), traversable=(), critical=()) -> Prediction:
    out = [np.zeros(n, bool) for _ in range(3)]
    for a, idx in zip(out, (ground, traversable, critical), strict=True):
        a[list(idx)] = True
    return Prediction(*out)


def _points(n: int, r: float = 5.0) -> np.ndarray:
    pts = np.zeros((n, 3))
    pts[:, 0] = r
    pts[:, 2] = -1.5
    return pts


def test_prf_known_values():
    s = prf(3, 1, 2)
    assert s["precision"] == pytest.approx(0.75)
    assert s["recall"] == pytest.approx(0.6)
    assert s["f1"] == pytest.approx(6 / 9)
    assert s["iou"] == pytest.approx(0.5)
    assert all(math.isnan(v) for v in prf(0, 0, 0).values())
    assert math.isnan(prf(0, 0, 4)["precision"]) and prf(0, 0, 4)["recall"] == 0.0


def test_ground_protocols_on_a_hand_made_frame():
    # 0-4 ground, 5-6 low vegetation, 7 high vegetation, 8-9 solid
    t = _truth(10, ground=range(5), vegetation=range(5, 8), low_vegetation=(5, 6),
               solid=(8, 9))  # fmt: skip
    # predicted ground: 0-3 (miss 4), low veg 5, high veg 7, solid 8
    p = _pred(10, ground=(0, 1, 2, 3, 5, 7, 8))
    c = count(t, p, _points(10))
    # protocol A: vegetation out -> TP 4, FP 1 (solid 8), FN 1 (ground 4)
    assert (c.n["ga_tp"], c.n["ga_fp"], c.n["ga_fn"]) == (4, 1, 1)
    # protocol B: low vegetation is ground -> TP 5, FP 2 (7, 8), FN 2 (4, 6)
    assert (c.n["gb_tp"], c.n["gb_fp"], c.n["gb_fn"]) == (5, 2, 2)
    s = scores(c)
    assert s["ground_a_f1"] == pytest.approx(8 / 10)
    assert s["ground_b_precision"] == pytest.approx(5 / 7)
    assert s["ground_b_iou"] == pytest.approx(5 / 9)


def test_traversable_solid_and_false_critical_scores():
    # 0-3 ground (0-1 grass), 4-5 low vegetation, 6-9 solid (9 above the vehicle's top)
    t = _truth(10, ground=range(4), grass=(0, 1), vegetation=(4, 5), low_vegetation=(4, 5),
               solid=(6, 7, 8, 9))  # fmt: skip
    pts = _points(10)
    pts[9, 2] = 1.0
    p = _pred(10, traversable=(0, 1, 2, 4, 6), critical=(1, 5, 7, 8))
    c = count(t, p, pts, Scope(max_range=20.0, near=15.0, solid_top=0.5))
    s = scores(c)
    assert (c.n["tr_tp"], c.n["tr_fp"], c.n["tr_fn"]) == (4, 1, 2)
    assert s["solid_recall"] == pytest.approx(2 / 3)  # 9 is above the top: not scored
    assert s["false_critical_grass"] == pytest.approx(1 / 2)
    assert s["false_critical_ground"] == pytest.approx(0.0)  # 2, 3 (not grass), none critical
    assert s["false_critical_vegetation"] == pytest.approx(1 / 2)
    assert math.isnan(s["negative_recall"]) and math.isnan(s["overhang_recall"])
    assert s["solid_flagged"] == s["solid_recall"]  # caution defaults to critical
    p.caution = np.zeros(10, bool)
    p.caution[[0, 6, 9]] = True  # touch grass 0 and solid 6 (9 is above the top)
    s = scores(count(t, p, pts, Scope(max_range=20.0, near=15.0, solid_top=0.5)))
    assert s["solid_flagged"] == pytest.approx(1.0) and s["solid_recall"] == pytest.approx(2 / 3)
    assert s["flagged_grass"] == pytest.approx(1.0)  # 0 touched, 1 critical


def test_range_scope_and_ignored_points_are_not_scored():
    t = _truth(4, ground=range(4), ignored=(3,))
    pts = _points(4)
    pts[1, 0] = 25.0  # beyond max_range
    pts[2, 0] = 17.0  # scored for ground, beyond near
    p = _pred(4, critical=(0, 1, 2, 3))
    c = count(t, p, pts, Scope(max_range=20.0, near=15.0))
    assert c.n["scored"] == 2
    assert c.n["ga_fn"] == 2
    assert c.n["ground_near"] == 1 and c.n["ground_fc"] == 1


def test_mismatched_shapes_are_clear_errors():
    t = _truth(3, ground=(0,))
    with pytest.raises(ValueError, match="prediction has 2 points"):
        count(t, _pred(2), _points(3))
    with pytest.raises(ValueError, match="points"):
        count(t, _pred(3), np.zeros((2, 3)))
    with pytest.raises(ValueError, match="Prediction.critical"):
        Prediction(np.zeros(3, bool), np.zeros(3, bool), np.zeros(2, bool))


@settings(max_examples=40, deadline=None)
@given(st.integers(1, 40), st.integers(1, 40), st.integers(0, 2**31 - 1))
def test_counts_pool_by_addition(n1, n2, seed):
    """Counting two frames and adding equals counting their concatenation."""
    rng = np.random.default_rng(seed)

    def rand(n):
        t = Truth(*(rng.random(n) < 0.4 for _ in range(10)), instance=np.full(n, -1))
        p = Prediction(*(rng.random(n) < 0.5 for _ in range(4)))
        pts = rng.uniform(-25, 25, (n, 3))
        return t, p, pts

    a, b = rand(n1), rand(n2)

    def cat(x, y, fields):
        return [np.concatenate([getattr(x, f), getattr(y, f)]) for f in fields]

    pred_fields = ("ground", "traversable", "critical", "caution")
    whole = count(Truth(*cat(a[0], b[0], TRUTH_FIELDS)), Prediction(*cat(a[1], b[1], pred_fields)),
                  np.vstack([a[2], b[2]]))  # fmt: skip
    pooled = count(*a) + count(*b)
    assert pooled.n == whole.n
    assert pooled.frames == 2
    assert Counts.from_dict(pooled.as_dict()).n == pooled.n


def test_semantickitti_and_rellis_mappings():
    labels = np.array([40, 72, 70, 70, 10 | (3 << 16), 50, 0, 1, 252], np.uint32)
    pts = np.zeros((9, 3))
    pts[:, 2] = -1.0
    pts[3, 2] = -1.5  # low vegetation
    t = semantickitti_truth(labels, pts)
    assert t.ground.tolist() == [1, 1, 0, 0, 0, 0, 0, 0, 0]
    assert t.grass.tolist() == [0, 1, 0, 0, 0, 0, 0, 0, 0]
    assert t.low_vegetation.tolist() == [0, 0, 0, 1, 0, 0, 0, 0, 0]
    assert t.solid.tolist() == [0, 0, 0, 0, 1, 1, 0, 0, 1]
    assert t.ignored.tolist() == [0, 0, 0, 0, 0, 0, 1, 1, 0]
    assert t.instance[4] == 10 * 65536 + 3 and t.instance[5] == -1  # stuff has no instance
    assert t.traversable.tolist() == [1, 1, 0, 1, 0, 0, 0, 0, 0]
    r = rellis_truth(np.array([3, 1, 19, 4, 6, 7, 9], np.uint32), np.zeros((7, 3)))
    assert r.ground.tolist() == [1, 1, 0, 0, 0, 0, 0]
    assert r.grass.tolist() == [1, 0, 0, 0, 0, 0, 0]
    assert r.solid.tolist() == [0, 0, 0, 1, 0, 0, 0]
    assert r.water.tolist() == [0, 0, 0, 0, 1, 0, 0]
    assert r.ignored.tolist() == [0, 0, 0, 0, 0, 1, 1]
    with pytest.raises(ValueError, match="labels"):
        semantickitti_truth(labels[:3], pts)


def test_naive_grid_calls_a_box_and_tall_grass_walls():
    """Known scene: flat ground at -1.5 m, a 1 m box at x=5, a 0.6 m grass patch at x=10."""
    g = np.mgrid[0:15:0.1, -2:2:0.1].reshape(2, -1).T
    ground = np.column_stack([g, np.full(len(g), -1.5)])
    box = np.array([[5.2, y, z] for y in np.arange(-0.4, 0.4, 0.1)
                    for z in np.arange(-1.4, -0.5, 0.1)])  # fmt: skip
    grass = np.array([[10.2 + 0.05 * i, 0.2, -1.5 + 0.1 * j] for i in range(5)
                      for j in range(1, 7)])  # fmt: skip
    pts = np.vstack([ground, box, grass])
    frame = EvalFrame(points=pts, sensor_pose=np.eye(4), vehicle_from_sensor=np.eye(4))
    cfg = ug.Config.preset("kitti")
    pred, ms = NaiveGrid(cfg).predict(frame)
    n0, n1 = len(ground), len(ground) + len(box)
    assert pred.ground[:n0].all()
    assert pred.critical[n0:n1].mean() > 0.85
    assert pred.critical[n1:].mean() > 0.6  # the baseline's known failure: grass is a wall
    far = np.abs(ground[:, 0] - 2.0) < 0.5
    assert pred.traversable[:n0][far].all() and not pred.critical[:n0].any()
    assert ms["naive"] >= 0


def test_eval_on_two_real_frames_end_to_end(tmp_path, shared_data):
    seq = shared_data / "semantickitti/sequences/00"
    r = runner.invoke(app, ["eval", str(seq), "--frames", "0:2", "-o", str(tmp_path)])
    assert r.exit_code == 0, r.output
    out = (tmp_path / "eval_latest").resolve()
    rep = json.loads((out / "report.json").read_text())
    systems = rep["scores"]["systems"]
    assert {"undergrowth", "naive"} <= set(systems)
    ours = systems["undergrowth"]
    assert ours["counts"]["frames"] == 2
    for k in ("ground_a_f1", "ground_b_f1", "traversable_f1", "solid_recall"):
        assert 0.0 <= ours[k] <= 1.0
    assert ours["ground_a_f1"] > 0.9  # a road scene: the load-bearing surface is easy
    assert ours["ground_a_f1"] >= ours["ground_b_f1"] - 0.05
    assert rep["timing"]["pipeline"]["ms_median"] > 0
    md = (out / "report.md").read_text()
    assert "| undergrowth |" in md and "ground F1" in md
    assert (out / "scores.png").stat().st_size > 10_000
    assert (out / "compare_00.png").stat().st_size > 10_000
    rows = (out / "per_frame.csv").read_text().splitlines()
    assert len(rows) == 1 + 2 * len(systems)
    assert not list(tmp_path.glob("*.incomplete"))


def test_kitti_walls_stay_solid_with_the_bush_rule(tmp_path, shared_data):
    """The bush rule (a penetrable cluster just over the robot's height is no tree) judges
    single vertical scans only: on SemanticKITTI's ring-scanner frames it took buildings' walls
    for bushes and cut the solid recall from 0.62 to 0.33 (2026-12-18). With the rule on and
    off the scores must be the same."""
    seq = str(shared_data / "semantickitti/sequences/00")
    off = tmp_path / "off.yaml"
    kitti = Path(ug.__file__).parent / "presets" / "kitti.yaml"
    off.write_text(kitti.read_text() + "\ncluster:\n  bush_above: 0.0\n")
    got = {}
    for name, config in (("on", None), ("off", str(off))):
        spec = ugeval.source_spec(seq, frames="0:2", systems=("undergrowth",), config=config)
        got[name] = ugeval.pooled(ugeval.evaluate([spec]))["systems"]["undergrowth"]
    assert got["on"]["solid_recall"] == pytest.approx(got["off"]["solid_recall"])
    assert got["on"]["solid_recall"] > 0.55


def test_patchwork_is_scored_with_the_same_code(shared_data):
    pytest.importorskip("pypatchworkpp", reason="Patchwork++ (extra 'bench') not installed")
    spec = ugeval.source_spec(str(shared_data / "semantickitti/sequences/00"), frames="0:1")
    res = ugeval.evaluate([spec])
    s = ugeval.pooled(res)["systems"]["patchworkpp"]
    assert s["ground_a_f1"] > 0.9  # its home ground
    t = ugeval.timing(res)
    assert t["patchworkpp"]["x_patchworkpp"] == pytest.approx(1.0)
    assert t["analysis"]["x_patchworkpp"] > 0


def test_linefit_is_scored_with_the_same_code(shared_data):
    pytest.importorskip("linefit", reason="LineFit (extra 'bench') not installed")
    spec = ugeval.source_spec(str(shared_data / "semantickitti/sequences/00"), frames="0:1",
                              systems=("linefit",))  # fmt: skip
    res = ugeval.evaluate([spec])
    s = ugeval.pooled(res)["systems"]["linefit"]
    assert s["ground_a_f1"] > 0.9 and s["counts"]["frames"] == 1
    assert res[0].ms["linefit"][0] > 0


def test_missing_peers_are_left_out_with_a_hint(monkeypatch):
    import importlib.util

    from undergrowth.eval.systems import available

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "linefit" else real(name, *a))  # fmt: skip
    names, hints = available(("undergrowth", "linefit", "naive"))
    assert names == ("undergrowth", "naive")
    assert len(hints) == 1 and "pip install 'undergrowth[bench]'" in hints[0]


def _sim_spec(frames="0:3", **kw):
    return ugeval.source_spec("forest_edge", frames=frames, systems=("undergrowth", "naive"), **kw)


def test_eval_on_a_short_simulated_drive():
    res = ugeval.evaluate([_sim_spec("0:12", map_every=5)])
    r = res[0]
    assert r.kind == "sim" and len(r.frames) == 12
    bands = r.map_bands
    assert [b["band"] for b in bands] == [list(b) for b in ugeval.runner.BANDS]
    assert sum(b["cells"] for b in bands) > 0
    for b in bands:
        assert b["found"] <= b["truth_critical"] and b["false"] <= b["ours_critical"]
    s = ugeval.pooled(res)["systems"]
    # tall grass fills forest_edge: the naive grid walls it in, we do not
    assert s["undergrowth"]["false_critical_grass"] < 0.05
    assert s["naive"]["false_critical_grass"] > 5 * s["undergrowth"]["false_critical_grass"]
    assert s["undergrowth"]["traversable_f1"] > s["naive"]["traversable_f1"]


def _strip_time(results):
    return [{k: v for k, v in r.as_dict().items() if k not in ("ms", "seconds")}
            for r in results]  # fmt: skip


def test_workers_give_the_serial_report():
    specs = [_sim_spec("0:2"), _sim_spec("2:4", seed=0)]
    specs[1].name = "forest_edge_b"
    serial = ugeval.evaluate(specs)
    parallel = ugeval.evaluate(specs, workers=2)
    assert _strip_time(serial) == _strip_time(parallel)


def test_ray_gives_the_serial_report():
    ray = pytest.importorskip("ray", reason="Ray (extra 'cluster') not installed")
    specs = [_sim_spec("0:2"), _sim_spec("2:3")]
    specs[1].name = "forest_edge_b"
    serial = ugeval.evaluate(specs)
    on_ray = ugeval.evaluate(specs, workers=2, ray="local")
    assert not ray.is_initialized()  # the instance it started is shut down again
    assert _strip_time(serial) == _strip_time(on_ray)


def test_isolated_timing_reports_time_and_memory():
    from undergrowth.eval.timing import measure_all

    t = measure_all(_sim_spec("0:2"), ("analysis", "naive"), frames=2, repeat=1)
    for name in ("analysis", "naive"):
        assert t[name]["ms_median"] > 0 and t[name]["points_per_s"] > 0
        assert t[name]["peak_mib"] >= 0 and t[name]["frames"] == 2


def test_cli_errors_name_what_is_wrong(tmp_path):
    r = runner.invoke(app, ["eval", "no_such_place", "-o", str(tmp_path)])
    assert r.exit_code == 2 and "neither an existing path nor a simulator scenario" in r.output
    r = runner.invoke(app, ["eval", "forest_edge", "--systems", "undergrowth,magic"])
    assert r.exit_code == 2 and "magic" in r.output
    seq = tmp_path / "seq"
    (seq / "velodyne").mkdir(parents=True)
    np.zeros((10, 4), np.float32).tofile(seq / "velodyne/000000.bin")
    r = runner.invoke(app, ["eval", str(seq), "-o", str(tmp_path)])
    assert r.exit_code == 2 and "no labels" in r.output
    r = runner.invoke(app, ["eval", "forest_edge", "--frames", "5:5", "-o", str(tmp_path)])
    assert r.exit_code == 2 and "selects no frame" in r.output
    assert not list(tmp_path.glob("eval_*"))


def test_cli_eval_on_a_scenario_prints_the_table(tmp_path):
    r = runner.invoke(app, ["eval", "forest_edge", "--frames", "0:2", "--systems",
                            "undergrowth,naive", "-o", str(tmp_path)])  # fmt: skip
    assert r.exit_code == 0, r.output
    assert "| naive |" in r.output and "Map against the truth map" in r.output


def _rellis_from_sim(tmp_path, frames=2):
    """Off-road frames with grass in the RELLIS-3D layout, made by the simulator (OS1-64)."""
    from undergrowth import sim
    from undergrowth.sim.export import save_rellis

    world = sim.load_scenario("forest_edge", seed=0)
    s = sim.sensor("os1_64")
    seq = tmp_path / "00000"
    poses = []
    for k in range(frames):
        vehicle = world.vehicle_pose(1.0 * k, 0.0, 0.0)
        mount = world.sensor_pose(vehicle)
        save_rellis(seq, k, world.scan(s, mount, 0.1 * k), world.reflectivity)
        poses.append(mount[:3].ravel())
    np.savetxt(seq / "poses.txt", poses)
    return seq


def test_eval_reads_rellis_folders_and_scores_grass(tmp_path):
    seq = _rellis_from_sim(tmp_path)
    spec = ugeval.source_spec(str(seq), preset="ravon", systems=("undergrowth", "naive"))
    assert spec.dataloader == "rellis"
    res = ugeval.evaluate([spec])
    s = ugeval.pooled(res)["systems"]
    c = s["undergrowth"]["counts"]
    assert c["frames"] == 2 and c["grass_near"] > 1000  # grass, labelled 3, was scored
    assert s["undergrowth"]["false_critical_grass"] < 0.05
    assert s["naive"]["false_critical_grass"] > 0.2  # the grid walls the grass in
    assert s["undergrowth"]["traversable_f1"] > s["naive"]["traversable_f1"] + 0.03


def test_save_rellis_refuses_a_sensor_of_another_layout(tmp_path):
    from undergrowth import sim
    from undergrowth.sim.export import save_rellis

    world = sim.load_scenario("forest_edge", seed=0)
    scan = world.scan(sim.sensor("hdl64"), world.sensor_pose(), 0.0)
    with pytest.raises(ValueError, match="os1_64"):
        save_rellis(tmp_path, 0, scan, world.reflectivity)
    assert not list(tmp_path.rglob("*.bin"))

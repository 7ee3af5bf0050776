"""Determinism: the same input gives bit-identical output whatever the order of frames in a
batch and the number of threads or processes (parallel.map_tasks, ``undergrowth run -j N``,
the evaluation runner, and separate ScanAnalyzer/Pipeline objects used from Python threads).

The C++ core keeps no shared mutable state (no statics, no random numbers); each object owns
its scratch memory, so one object per thread is the rule (DESIGN.md). The bindings release
the GIL inside analyze_scan, analyze_cloud and process, so threads do run in parallel."""

from __future__ import annotations

import hashlib
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from typer.testing import CliRunner

import undergrowth as ug
from undergrowth.cli import app
from undergrowth.io.pcd_write import write_pcd
from undergrowth.parallel import map_tasks

SENSOR = np.array([0.5, 0.0, 1.4])


def _frame(k: int, n: int = 6000) -> np.ndarray:
    """Sensor-frame points of ground, a bush and a trunk, different for every k."""
    rng = np.random.default_rng(k)
    r = rng.uniform(1.5, 18.0, n)
    a = rng.uniform(-np.pi, np.pi, n)
    z = rng.normal(0.0, 0.02, n)
    bush = (np.abs(r - 6.0) < 0.6) & (np.abs(a) < 0.2)
    z[bush] = rng.uniform(0.0, 0.8, bush.sum())
    trunk = (np.abs(r - 9.0) < 0.2) & (np.abs(a - 1.0) < 0.03)
    z[trunk] = rng.uniform(0.0, 3.0, trunk.sum())
    return np.stack([0.5 + r * np.cos(a), r * np.sin(a), z], axis=1) - SENSOR


def _pose(k: int) -> np.ndarray:
    m = np.eye(4)
    yaw = 0.05 * k
    m[:2, :2] = [[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]]
    m[:2, 3] = 0.7 * k, 0.2 * k
    return m


def _digest(*arrays: np.ndarray) -> str:
    h = hashlib.sha256()
    for a in arrays:
        h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()


def drive_digest(frames: int) -> str:
    """A Pipeline over `frames` frames: the digest of every output and every map layer."""
    pipe = ug.Pipeline()
    parts = []
    for k in range(frames):
        out = pipe.process(_frame(k), _pose(k), stamp=0.1 * k)
        parts += [out.label, out.obstacle, out.rating, out.cluster, out.ground_distance]
    parts += [pipe.map.layers[name] for name in ug.memory.LAYER_NAMES]
    parts += [s.distance for s in pipe.sensors.values()]
    return _digest(*parts)


def analysis_digest(k: int) -> str:
    """One frame's scan analysis, by a fresh analyzer."""
    r = ug.ScanAnalyzer().analyze_cloud(_frame(k) + SENSOR, SENSOR)
    return _digest(r.label, r.obstacle, r.rating, r.cluster, r.ground_distance, r.ground)


def test_same_input_same_bits_in_one_object_and_in_fresh_ones():
    assert drive_digest(6) == drive_digest(6)
    a = ug.ScanAnalyzer()
    pts = _frame(3) + SENSOR
    first = a.analyze_cloud(pts, SENSOR)
    a.analyze_cloud(_frame(4) + SENSOR, SENSOR)  # scratch memory reused in between
    again = a.analyze_cloud(pts, SENSOR)
    for name in ("label", "obstacle", "rating", "cluster", "ground_distance", "ground"):
        assert np.array_equal(getattr(first, name).view(np.uint8),
                              getattr(again, name).view(np.uint8)), name  # fmt: skip


def test_per_frame_analysis_does_not_depend_on_batch_order():
    forward = [analysis_digest(k) for k in range(6)]
    backward = [analysis_digest(k) for k in reversed(range(6))][::-1]
    assert forward == backward


def test_threads_with_their_own_objects_give_the_serial_bits():
    serial = [drive_digest(4) for _ in range(4)]
    with ThreadPoolExecutor(max_workers=4) as pool:
        threaded = list(pool.map(drive_digest, [4] * 4))
    assert threaded == serial
    with ThreadPoolExecutor(max_workers=3) as pool:
        shuffled = list(pool.map(analysis_digest, [5, 0, 3, 1, 4, 2]))
    assert shuffled == [analysis_digest(k) for k in (5, 0, 3, 1, 4, 2)]


def test_the_bindings_release_the_gil():
    """While one thread is inside the C++ analysis, another keeps running Python."""
    n = 2_000_000
    rng = np.random.default_rng(0)
    pts = np.c_[rng.uniform(-25, 25, (n, 2)), rng.normal(0, 0.05, n)]
    analyzer = ug.ScanAnalyzer()
    inside = threading.Event()
    done = threading.Event()

    def work():
        inside.set()
        analyzer.analyze_cloud(pts, SENSOR)
        done.set()

    t = threading.Thread(target=work)
    t.start()
    inside.wait()
    time.sleep(0.05)  # let the worker get past the argument checks into C++
    spins = 0
    start = time.perf_counter()
    while not done.is_set() and time.perf_counter() - start < 0.2:
        spins += 1
    t.join()
    assert spins > 10_000, f"only {spins} Python steps ran while the analysis ran"


def test_map_tasks_on_processes_gives_the_serial_results_in_order():
    items = [3, 1, 2]
    serial = map_tasks(analysis_digest, items)
    parallel = map_tasks(analysis_digest, items, workers=2)
    assert parallel == serial
    assert map_tasks(analysis_digest, items[::-1], workers=2) == serial[::-1]


@pytest.fixture(scope="module")
def recordings(tmp_path_factory):
    root = tmp_path_factory.mktemp("recordings")
    paths = []
    for name, offset in (("a", 0), ("b", 10)):
        folder = root / name
        folder.mkdir()
        for k in range(3):
            write_pcd(folder / f"{k:06d}.pcd", _frame(offset + k).astype(np.float32))
        paths.append(folder)
    return paths


def _labels(out) -> dict[str, bytes]:
    return {f"{p.parent.parent.parent.name}/{p.name}": p.read_bytes()
            for p in sorted(out.glob("*/latest/labels/*.label"))}  # fmt: skip


def test_run_on_workers_and_in_any_order_gives_the_serial_labels(tmp_path, recordings):
    runner = CliRunner()
    a, b = map(str, recordings)
    outs = {}
    for tag, args in (("serial", [a, b]), ("parallel", [a, b, "-j", "2"]),
                      ("swapped", [b, a, "-j", "2"])):  # fmt: skip
        r = runner.invoke(app, ["run", *args, "-o", str(tmp_path / tag)])
        assert r.exit_code == 0, r.output
        outs[tag] = _labels(tmp_path / tag)
    assert len(outs["serial"]) == 6
    assert outs["serial"] == outs["parallel"] == outs["swapped"]


def test_eval_gives_the_same_scores_whatever_the_order_of_sources():
    from undergrowth import eval as ugeval

    def spec(name, frames):
        s = ugeval.source_spec("forest_edge", frames=frames, systems=("undergrowth",))
        s.name = name
        return s

    def scores(results):
        return {r.name: {k: v for k, v in r.as_dict().items() if k not in ("ms", "seconds")}
                for r in results}  # fmt: skip

    specs = [spec("first", "0:2"), spec("second", "2:4")]
    serial = scores(ugeval.evaluate(specs))
    assert scores(ugeval.evaluate(specs[::-1], workers=2)) == serial


def test_one_analyzer_shared_by_threads_takes_turns_and_stays_correct():
    """Sharing one object is not the way to go parallel, but it must not corrupt results."""
    shared = ug.ScanAnalyzer()
    frames = [_frame(k) + SENSOR for k in range(8)]

    def digest(k: int) -> str:
        r = shared.analyze_cloud(frames[k], SENSOR)
        return _digest(r.label, r.obstacle, r.rating, r.cluster, r.ground_distance, r.ground)

    expected = [digest(k) for k in range(8)]
    with ThreadPoolExecutor(max_workers=4) as pool:
        assert list(pool.map(digest, list(range(8)) * 3)) == expected * 3


def test_reading_the_map_while_another_thread_processes_is_safe():
    pipe = ug.Pipeline()
    stop = threading.Event()

    def read():
        while not stop.is_set():
            for name in ug.memory.LAYER_NAMES:
                assert pipe.map.layers[name].shape == pipe.map.shape
            pipe.sensors  # noqa: B018

    reader = threading.Thread(target=read)
    reader.start()
    try:
        for k in range(6):
            pipe.process(_frame(k), _pose(k), stamp=0.1 * k)
    finally:
        stop.set()
        reader.join()
    assert drive_digest(6) == _digest_of(pipe, 6)


def _digest_of(pipe: ug.Pipeline, frames: int) -> str:
    """drive_digest's value for a pipeline that has already processed the frames."""
    fresh = ug.Pipeline()
    parts = []
    for k in range(frames):
        out = fresh.process(_frame(k), _pose(k), stamp=0.1 * k)
        parts += [out.label, out.obstacle, out.rating, out.cluster, out.ground_distance]
    for name in ug.memory.LAYER_NAMES:
        assert np.array_equal(pipe.map.layers[name].view(np.uint32),
                              fresh.map.layers[name].view(np.uint32)), name  # fmt: skip
    parts += [fresh.map.layers[name] for name in ug.memory.LAYER_NAMES]
    parts += [s.distance for s in fresh.sensors.values()]
    return _digest(*parts)

"""Replays the loaders' fuzz corpus and every input the fuzzer crashed on (fuzz/regressions):
each must give a Frame or a DataError/ConfigError, never another exception. The C++ targets'
corpus is replayed by ctest (FuzzReplay.scan, FuzzReplay.map)."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

FUZZ = Path(__file__).resolve().parents[1] / "fuzz"


def _harness():
    spec = importlib.util.spec_from_file_location("fuzz_loaders", FUZZ / "fuzz_loaders.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("fuzz_loaders", module)
    spec.loader.exec_module(module)
    return module


INPUTS = sorted(
    p
    for folder in (FUZZ / "corpus" / "loaders", FUZZ / "regressions" / "loaders")
    for p in folder.iterdir()
    if p.is_file() and not p.name.startswith(".")
)


@pytest.mark.parametrize("path", INPUTS, ids=[f"{p.parent.name}/{p.name}" for p in INPUTS])
def test_loader_fuzz_input_is_handled(path):
    _harness().one_input(path.read_bytes())


def test_the_corpus_covers_every_format():
    kinds = _harness().KINDS
    seen = {kinds[p.read_bytes()[0] % len(kinds)] for p in INPUTS if p.stat().st_size}
    assert seen >= {"pcd", "ply", "bin", "label", "cloud2", "yaml"}

"""Side by side, each alone in its own process on the same frames: our scan analysis, our
whole pipeline, Patchwork++ and the naive grid. Prints ms per frame (median), points per
second, the ratio to Patchwork++ and the peak memory each adds.

    .venv/bin/python bench/bench_compare.py [--frames 10] [--repeat 3] [--scenario forest_edge]

Frames: SemanticKITTI 00 from ../shared/data (skipped, saying so, when absent) and a simulated
HDL-64 drive through the scenario. Patchwork++ is the ``bench`` extra.
"""

from __future__ import annotations

import argparse
import math

from _common import DATA, machine
from undergrowth.eval import source_spec
from undergrowth.eval.timing import ISOLATED, measure_all


def _print(title: str, t: dict) -> None:
    print(f"\n{title}")
    print(f"  {'':14s} {'ms/frame':>9s} {'Mpoints/s':>10s} {'x Patchwork++':>14s} {'peak MiB':>9s}")
    for name, r in t.items():
        if "skipped" in r:
            print(f"  {name:14s} skipped: {r['skipped']}")
            continue
        x = r["x_patchworkpp"]
        xs = "-" if math.isnan(x) else f"{x:.2f}"
        print(f"  {name:14s} {r['ms_median']:9.2f} {r['points_per_s'] / 1e6:10.2f} {xs:>14s} "
              f"{r['peak_mib']:9.1f}")  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=10)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--scenario", default="forest_edge")
    args = ap.parse_args()
    print(machine())
    seq = DATA / "semantickitti/sequences/00"
    if seq.is_dir():
        spec = source_spec(str(seq), frames=f"0:{args.frames}")
        _print(f"SemanticKITTI 00, {args.frames} frames x {args.repeat}",
               measure_all(spec, ISOLATED, args.frames, args.repeat))  # fmt: skip
    else:
        print(f"\n(SemanticKITTI frames absent: {seq}; set UNDERGROWTH_DATA)")
    spec = source_spec(args.scenario, frames=f"0:{args.frames}")
    _print(f"simulated HDL-64 in {args.scenario}, {args.frames} frames x {args.repeat}",
           measure_all(spec, ISOLATED, args.frames, args.repeat))  # fmt: skip


if __name__ == "__main__":
    main()

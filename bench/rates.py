"""Critical false-positive rates in synthetic grass, per sensor model (prints figures).

A critical point in grass makes the robot evade what it could drive through. Run:
    python bench/rates.py [--seeds N]
"""

from __future__ import annotations

import argparse
import collections

import undergrowth as ug
from undergrowth.synthetic import synthetic_scan


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--seeds", type=int, default=500)
    args = ap.parse_args()
    analyzer = ug.ScanAnalyzer()
    print(f"{'scene':12s} {'sensor':7s} {'scans with a critical point':>28s}  by type")
    for name in ("grass", "hidden_rock"):
        for beams in ("lms291", "hdl64", "os1_64", "vlp16"):
            hits = 0
            types: collections.Counter[str] = collections.Counter()
            for seed in range(args.seeds):
                scan = synthetic_scan(name, seed=seed, beams=beams)
                res = analyzer.analyze_scan(scan.points, scan.sensor)
                critical = res.critical & ~scan.is_material("rock")
                hits += bool(critical.any())
                types.update(ug.Obstacle(o).name for o in res.obstacle[critical])
            share = 100.0 * hits / args.seeds
            print(f"{name:12s} {beams:7s} {share:27.1f} %  {dict(types)}")


if __name__ == "__main__":
    main()

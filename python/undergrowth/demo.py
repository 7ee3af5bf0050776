"""The demo: analyse the built-in synthetic scans and write pictures and a summary."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from undergrowth import Config, Obstacle, PointClass, ScanAnalyzer
from undergrowth.config import atomic_write_text
from undergrowth.synthetic import EXPECTED, MATERIALS, scan_names, synthetic_scan
from undergrowth.viz.figures import scan_gallery, side_view

GALLERY = ["rock", "grass", "tree", "branch", "ditch", "ledge"]


def _verdicts(scan, res) -> dict[str, dict[str, int]]:
    """Obstacle counts per material of the scene."""
    out = {}
    for i, m in enumerate(MATERIALS):
        sel = scan.material == i
        if sel.any():
            values, counts = np.unique(res.obstacle[sel], return_counts=True)
            out[m] = {Obstacle(v).name: int(c) for v, c in zip(values, counts, strict=True)}
    return out


def _found(name: str, verdicts: dict[str, dict[str, int]]) -> bool:
    """True if every expected (material, obstacle) is that material's most common obstacle
    among its judged points (NONE counts only where NONE is expected)."""
    for material, wanted in EXPECTED.get(name, []):
        counts = dict(verdicts.get(material, {}))
        if wanted != "NONE":
            counts.pop("NONE", None)
        if not counts or max(counts, key=counts.get) != wanted:
            return False
    return True


def run_demo(output: Path, config: Config | None = None) -> list[dict]:
    """Analyses every synthetic scan; returns one summary row per scan."""
    output = Path(output)
    output.mkdir(parents=True, exist_ok=True)
    for old in output.glob("scan_*.png"):
        old.unlink()
    analyzer = ScanAnalyzer(config)
    rows = []
    gallery = []
    for name in scan_names():
        scan = synthetic_scan(name, seed=0)
        res = analyzer.analyze_scan(scan.points, scan.sensor)
        z = scan.points[:, 2]
        title = f"{name}: {scan.description}"
        png = side_view(
            output / f"scan_{name}.png",
            scan.s,
            z,
            res.label,
            res.ground,
            res.obstacle,
            title,
            float(scan.sensor[2]),
        )
        if name in GALLERY:
            gallery.append((title, scan.s, z, res.obstacle, res.ground))
        verdicts = _verdicts(scan, res)
        rows.append(
            {
                "scan": name,
                "description": scan.description,
                "points": len(res),
                "classes": {c.name.lower(): int(np.sum(res.label == c)) for c in PointClass},
                "obstacles": verdicts,
                "expected": [f"{m}: {o}" for m, o in EXPECTED.get(name, [])],
                "found": _found(name, verdicts),
                "critical_points": int(res.critical.sum()),
                "ground_nodes": int(res.ground.shape[0]),
                "picture": png.name,
            }
        )
    gallery.sort(key=lambda g: GALLERY.index(g[0].split(":")[0]))
    scan_gallery(output / "gallery.png", gallery)
    atomic_write_text(output / "summary.json", json.dumps(rows, indent=2) + "\n")
    return rows

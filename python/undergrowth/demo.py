"""The demo: analyse the built-in synthetic scans and write a picture per scan and a summary."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from undergrowth import Config, PointClass, ScanAnalyzer
from undergrowth.config import atomic_write_text
from undergrowth.synthetic import MATERIALS, scan_names, synthetic_scan
from undergrowth.viz.figures import side_view


def run_demo(output: Path, config: Config | None = None) -> list[dict]:
    """Analyses every synthetic scan; returns one summary row per scan."""
    output = Path(output)
    analyzer = ScanAnalyzer(config)
    rows = []
    for name in scan_names():
        scan = synthetic_scan(name, seed=0)
        res = analyzer.analyze_scan(scan.points, scan.sensor)
        png = side_view(
            output / f"scan_{name}.png",
            scan.s,
            scan.points[:, 2],
            res.label,
            ground=res.ground,
            obstacle=res.obstacle,
            title=f"{name}: {scan.description}",
            sensor_z=float(scan.sensor[2]),
        )
        counts = {c.name.lower(): int(np.sum(res.label == c)) for c in PointClass}
        terrain = scan.is_material("terrain")
        judged = terrain & (res.label != PointClass.UNKNOWN)
        ground_ok = float(np.mean(res.label[judged] == PointClass.GROUND)) if judged.any() else 0.0
        rows.append(
            {
                "scan": name,
                "description": scan.description,
                "points": len(res),
                "classes": counts,
                "materials": {
                    m: int(np.sum(scan.material == i))
                    for i, m in enumerate(MATERIALS)
                    if np.any(scan.material == i)
                },
                "ground_nodes": int(res.ground.shape[0]),
                "terrain_labelled_ground": round(ground_ok, 3),
                "critical_points": int(res.critical.sum()),
                "picture": png.name,
            }
        )
    atomic_write_text(output / "summary.json", json.dumps(rows, indent=2) + "\n")
    return rows

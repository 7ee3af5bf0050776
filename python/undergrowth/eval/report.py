"""The evaluation report: ``report.json`` (everything) and ``report.md`` (the tables).

    results/eval_<timestamp>/report.md, report.json, per_frame.csv,
                             scores.png, compare_<source>.png (its last frame per system)
    results/eval_latest -> eval_<timestamp>

Written into ``eval_<timestamp>.incomplete`` and renamed when complete.
"""

from __future__ import annotations

import csv
import json
import math
import os
import platform
import time
from pathlib import Path
from typing import Any

from undergrowth import __version__
from undergrowth.config import atomic_write_text
from undergrowth.eval.metrics import Counts, scores
from undergrowth.eval.runner import SourceResult, pooled, timing

__all__ = ["COLUMNS", "build_report", "markdown", "write_report"]

#: (key, header, format) of the score table.
COLUMNS = (
    ("ground_a_f1", "ground F1 (veg. out)", "pct"),
    ("ground_b_f1", "ground F1 (low veg. = ground)", "pct"),
    ("traversable_f1", "traversable F1", "pct"),
    ("solid_recall", "solid recall <=15 m", "pct"),
    ("solid_flagged", "solid avoided or touched", "pct"),
    ("object_recall", "objects found", "pct"),
    ("false_critical_grass", "false critical: grass", "pct"),
    ("false_critical_ground", "false critical: ground", "pct"),
    ("false_critical_vegetation", "false critical: low veg.", "pct"),
    ("flagged_grass", "grass to touch", "pct"),
)
SIM_COLUMNS = (
    ("negative_recall", "negative recall", "pct"),
    ("overhang_recall", "overhang recall", "pct"),
    ("hidden_rock_recall", "hidden rocks flagged", "pct"),
)


def _fmt(v: Any, kind: str) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "-"
    if kind == "pct":
        return f"{100 * v:.1f}"
    return f"{v:.2f}"


def _clean(obj: Any) -> Any:
    """NaN -> None so the JSON is standard."""
    if isinstance(obj, float):
        return None if math.isnan(obj) or math.isinf(obj) else obj
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_clean(v) for v in obj]
    return obj


def build_report(
    results: list[SourceResult],
    command: str = "",
    workers: int = 1,
    ray: str | None = None,
    extra_timing: dict | None = None,
) -> dict[str, Any]:
    rep = {
        "undergrowth": __version__,
        "date": time.strftime("%Y-%m-%d %H:%M:%S"),
        "command": command,
        "machine": {
            "python": platform.python_version(),
            "cpus": os.cpu_count(),
            "platform": platform.platform(),
        },
        "run_on": "ray" if ray else (f"{workers} processes" if workers > 1 else "serial"),
        "sources": [
            {
                "name": r.name,
                "kind": r.kind,
                "loader": r.loader,
                "preset": r.preset,
                "frames": len(r.frames),
                "points": sum(r.points),
                "scope": r.scope,
                "seconds": r.seconds,
            }
            for r in results
        ],
        "scores": pooled(results),
        "timing": timing(results),
        "map_bands": {r.name: r.map_bands for r in results if r.map_bands},
        "results": [r.as_dict() for r in results],
    }
    if extra_timing:
        rep["timing_isolated"] = extra_timing
    return _clean(rep)


def _table(rows: list[tuple[str, dict[str, Any]]], columns) -> list[str]:
    head = "| system | " + " | ".join(h for _, h, _ in columns) + " |"
    lines = [head, "|" + "---|" * (len(columns) + 1)]
    for name, s in rows:
        lines.append(f"| {name} | " + " | ".join(_fmt(s.get(k), f) for k, _, f in columns) + " |")
    return lines


def markdown(rep: dict[str, Any]) -> str:
    """The report's tables as markdown (scores in percent)."""
    src = rep["sources"]
    lines = [f"# undergrowth eval ({rep['date']}, undergrowth {rep['undergrowth']})", ""]
    if rep.get("command"):
        lines += ["```", rep["command"], "```", ""]
    lines.append(
        "Sources: "
        + "; ".join(
            f"{s['name']} ({s['loader']}, preset {s['preset']}, {s['frames']} frames, scored "
            f"within {s['scope']['max_range']:g} m, obstacles within {s['scope']['near']:g} m)"
            for s in src
        )
        + f". Run {rep['run_on']}."
    )
    lines += ["", "## Pooled over all sources (percent)", ""]
    systems = rep["scores"]["systems"]
    any_sim = any(s["kind"] == "sim" for s in src)
    cols = COLUMNS + (SIM_COLUMNS if any_sim else ())
    lines += _table(list(systems.items()), cols)
    if len(src) > 1:
        for name, per in rep["scores"]["sources"].items():
            lines += ["", f"### {name}", ""]
            lines += _table(list(per.items()), COLUMNS)
    lines += ["", "## Time per frame (same frames, same process)", ""]
    lines += ["| stage | ms per frame (median) | points/s | x Patchwork++ |", "|---|---|---|---|"]
    for stage, t in rep["timing"].items():
        lines.append(
            f"| {stage} | {_fmt(t['ms_median'], 'f')} | "
            f"{_fmt(t['points_per_s'] / 1e6, 'f')} M | "
            f"{_fmt(t['x_patchworkpp'], 'f')} |"
        )
    iso = rep.get("timing_isolated")
    if iso:
        lines += ["", "## Each system alone in its own process (--timing)", ""]
        lines += [
            "| system | ms per frame (median) | points/s | x Patchwork++ | peak memory |",
            "|---|---|---|---|---|",
        ]
        for stage, t in iso.items():
            lines.append(
                f"| {stage} | {_fmt(t['ms_median'], 'f')} | "
                f"{_fmt(t['points_per_s'] / 1e6, 'f')} M | "
                f"{_fmt(t.get('x_patchworkpp'), 'f')} | "
                f"{_fmt(t['peak_mib'], 'f')} MiB |"
            )
    for name, bands in rep.get("map_bands", {}).items():
        lines += ["", f"## Map against the truth map: {name} (cells, all checkpoints)", ""]
        lines += [
            "| band [m] | known cells | truth critical | found | our critical | false | "
            "false-critical rate | false, by our type |",
            "|---|---|---|---|---|---|---|---|",
        ]
        for b in bands:
            rate = b["false"] / b["truth_free"] if b["truth_free"] else math.nan
            rec = b["found"] / b["truth_critical"] if b["truth_critical"] else math.nan
            lines.append(
                f"| {b['band'][0]:g}-{b['band'][1]:g} | {b['cells']} | "
                f"{b['truth_critical']} | {b['found']} ({_fmt(rec, 'pct')} %) | "
                f"{b['ours_critical']} | {b['false']} | {_fmt(rate, 'pct')} % | "
                f"{_by_type(b.get('false_by_type', []))} |"
            )
    lines += [
        "",
        "Definitions: `python -c 'import undergrowth.eval.metrics as m; "
        "help(m)'` and the README's Evaluation section.",
        "",
    ]
    return "\n".join(lines)


def _by_type(counts: list[int]) -> str:
    from undergrowth import Obstacle

    parts = [f"{Obstacle(i).name.lower()} {c}" for i, c in enumerate(counts) if c > 0]
    return ", ".join(parts) or "-"


def _per_frame_csv(path: Path, results: list[SourceResult]) -> None:
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        keys = (
            "ground_a_f1",
            "ground_b_f1",
            "traversable_f1",
            "solid_recall",
            "false_critical_grass",
        )
        w.writerow(["source", "frame", "system", "points", *keys])
        for r in results:
            for system, frames in r.per_frame.items():
                for name, n, c in zip(r.frames, r.points, frames, strict=True):
                    s = scores(Counts(dict(c), 1))
                    w.writerow(
                        [
                            r.name,
                            name,
                            system,
                            n,
                            *(("" if math.isnan(s[k]) else f"{s[k]:.4f}") for k in keys),
                        ]
                    )


def write_report(rep: dict[str, Any], results: list[SourceResult], output: Path) -> Path:
    """Writes the report folder; returns it."""
    from undergrowth.run import _link_latest, _timestamp_dir

    root = Path(output)
    root.mkdir(parents=True, exist_ok=True)
    out = _timestamp_dir(root, prefix="eval_")
    work = out.with_name(out.name + ".incomplete")
    work.mkdir(parents=True)
    atomic_write_text(work / "report.json", json.dumps(rep, indent=1) + "\n")
    atomic_write_text(work / "report.md", markdown(rep))
    _per_frame_csv(work / "per_frame.csv", results)
    from undergrowth.eval.figures import compare_figure, scores_figure

    scores_figure(work / "scores.png", rep, title=", ".join(s["name"] for s in rep["sources"]))
    for r in results:
        if r.snapshot is not None:
            compare_figure(work / f"compare_{r.name}.png", r.snapshot,
                           title=f"{r.name}, frame {r.snapshot['frame']}: critical red, "
                                 "traversable green")  # fmt: skip
    os.replace(work, out)
    _link_latest(root, out, name="eval_latest")
    return out

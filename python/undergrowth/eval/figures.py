"""Pictures of an evaluation: the scores side by side, and one frame as each system sees it."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from undergrowth.viz.figures import _pyplot

__all__ = ["compare_figure", "scores_figure"]

#: (key, label) of the bars, higher is better except where marked.
BARS = (
    ("ground_a_f1", "ground F1"),
    ("traversable_f1", "traversable F1"),
    ("solid_recall", "solid recall"),
    ("solid_flagged", "solid avoided or touched"),
    ("false_critical_grass", "false critical on grass (lower is better)"),
)
SYSTEM_COLORS = {
    "undergrowth": "#2e7d32",
    "patchworkpp": "#1565c0",
    "linefit": "#6a1b9a",
    "naive": "#9e9e9e",
}


def scores_figure(path: Path, rep: dict[str, Any], title: str = "") -> Path:
    """Grouped bars of the pooled scores per system."""
    plt = _pyplot()
    systems = rep["scores"]["systems"]
    names = list(systems)
    fig, ax = plt.subplots(figsize=(9, 0.6 + 0.75 * len(BARS)))
    h = 0.8 / max(1, len(names))
    for j, name in enumerate(names):
        vals = [systems[name].get(k) for k, _ in BARS]
        vals = [np.nan if v is None else 100 * v for v in vals]
        y = np.arange(len(BARS)) + (j - (len(names) - 1) / 2) * h
        ax.barh(y, vals, height=h, color=SYSTEM_COLORS.get(name, "#795548"), label=name)
        for yy, v in zip(y, vals, strict=True):
            if not math.isnan(v):
                ax.text(v + 0.5, yy, f"{v:.1f}", va="center", fontsize=7)
    ax.set_yticks(np.arange(len(BARS)), [label for _, label in BARS], fontsize=8)
    ax.invert_yaxis()
    ax.set_xlim(0, 108)
    ax.set_xlabel("percent")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=len(names), fontsize=8)
    ax.set_title(title or "pooled scores", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)


def compare_figure(path: Path, snapshot: dict[str, Any], title: str = "",
                   radius: float = 20.0) -> Path:  # fmt: skip
    """One frame from above, once per system: critical points red, traversable green, the
    rest grey; truth in the first panel (solid red, ground and low vegetation green)."""
    plt = _pyplot()
    pts = np.asarray(snapshot["points"])
    systems = snapshot["systems"]
    panels = [("truth", snapshot["truth_solid"], snapshot["truth_traversable"])]
    panels += [(n, v["critical"], v["traversable"]) for n, v in systems.items()]
    keep = np.hypot(pts[:, 0], pts[:, 1]) <= radius
    fig, axes = plt.subplots(1, len(panels), figsize=(3.6 * len(panels), 3.9), squeeze=False)
    for ax, (name, crit, trav) in zip(axes[0], panels, strict=True):
        crit, trav = np.asarray(crit)[keep], np.asarray(trav)[keep]
        color = np.full((int(keep.sum()), 3), 0.72)
        color[trav] = (0.30, 0.69, 0.31)
        color[crit] = (0.83, 0.18, 0.18)
        p = pts[keep]
        order = np.argsort(crit)  # critical on top
        ax.scatter(p[order, 0], p[order, 1], c=color[order], s=0.4, linewidths=0)
        ax.set_aspect("equal")
        ax.set_xlim(-radius, radius)
        ax.set_ylim(-radius, radius)
        ax.set_title(name, fontsize=9)
        ax.tick_params(labelsize=7)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)

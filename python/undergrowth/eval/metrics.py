"""One metric code for every system: confusion counts per frame, pooled by adding them.

A system's verdict on a frame is a ``Prediction``: per point, is it ground, is it traversable,
is it critical. ``count`` compares it with the ``Truth`` and returns ``Counts``, plain integers
that add up over frames, sequences and workers; ``scores`` turns counts into the figures:

    ground_a_*      ground segmentation, vegetation left out (Patchwork++ paper protocol)
    ground_b_*      vegetation below 1.30 m under the sensor counted as ground (Patchwork paper)
                    (* = precision, recall, f1, iou)
    traversable_*   truth: ground plus low vegetation; prediction: not critical, rating < 0.5
    solid_recall    truth solid points within ``near`` m and below the vehicle's top, found
                    critical
    solid_flagged   ... found critical or to be tested with the bumper (rating >= 0.5: the
                    robot does not drive on at speed); for peers the same as solid_recall
    flagged_grass   share of grass points within ``near`` m rated >= 0.5 (the robot creeps)
    false_critical_ground / _grass / _vegetation   share of those points within ``near`` m
                    called critical (vegetation: the low, drivable part)
    negative_recall, overhang_recall   (simulator) truth negative / low-branch points within
                    ``near`` m found critical

Points beyond ``max_range`` (horizontal, from the sensor) and ignored points are not scored.
A score whose denominator is empty is NaN, never 0 or 1.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np

from undergrowth.eval.truth import Truth

__all__ = ["Counts", "Prediction", "Scope", "count", "prf", "scores"]


@dataclass
class Prediction:
    """A system's per-point verdicts, each (N,) bool aligned with the frame's points.
    ``caution``: critical or to be tested by touch (default: ``critical``)."""

    ground: np.ndarray
    traversable: np.ndarray
    critical: np.ndarray
    caution: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.caution is None:
            self.caution = self.critical
        n = None
        for name in ("ground", "traversable", "critical", "caution"):
            a = np.asarray(getattr(self, name))
            if a.ndim != 1:
                raise ValueError(f"Prediction.{name}: expected (N,), got shape {a.shape}")
            if n is not None and a.shape[0] != n:
                raise ValueError(f"Prediction.{name}: {a.shape[0]} values, ground has {n}")
            n = a.shape[0]
            setattr(self, name, a.astype(bool, copy=False))

    def __len__(self) -> int:
        return int(self.ground.shape[0])


@dataclass(frozen=True)
class Scope:
    """Where points are scored. Ranges are horizontal from the sensor [m]; ``solid_top`` is
    the vehicle's top in the sensor frame [m] (solid points above it are harmless)."""

    max_range: float = 20.0
    near: float = 15.0
    solid_top: float = math.inf


#: The integer counters of one frame; ``Counts`` holds them.
COUNTERS = (
    "points",
    "scored",
    "ga_tp",
    "ga_fp",
    "ga_fn",
    "gb_tp",
    "gb_fp",
    "gb_fn",
    "tr_tp",
    "tr_fp",
    "tr_fn",
    "solid",
    "solid_hit",
    "solid_flag",
    "grass_flag",
    "ground_near",
    "ground_fc",
    "grass_near",
    "grass_fc",
    "veg_near",
    "veg_fc",
    "negative",
    "negative_hit",
    "overhang",
    "overhang_hit",
)


@dataclass
class Counts:
    """Confusion counts; ``a + b`` pools two frames (or sequences)."""

    n: dict[str, int] = field(default_factory=lambda: dict.fromkeys(COUNTERS, 0))
    frames: int = 0

    def __add__(self, other: Counts) -> Counts:
        return Counts({k: self.n[k] + other.n[k] for k in COUNTERS}, self.frames + other.frames)

    def as_dict(self) -> dict[str, int]:
        return {"frames": self.frames, **self.n}

    @classmethod
    def from_dict(cls, d: dict[str, int]) -> Counts:
        missing = [k for k in COUNTERS if k not in d]
        if missing:
            raise ValueError(f"counts lack {', '.join(missing)}")
        return cls({k: int(d[k]) for k in COUNTERS}, int(d["frames"]))

    @classmethod
    def total(cls, items: Iterable[Counts]) -> Counts:
        out = cls()
        for c in items:
            out = out + c
        return out


def _n(mask: np.ndarray) -> int:
    return int(np.count_nonzero(mask))


def count(truth: Truth, pred: Prediction, points, scope: Scope = Scope()) -> Counts:
    """The counts of one frame. points: (N, 3) in the sensor frame."""
    pts = np.asarray(points, dtype=np.float64)
    n = len(truth)
    if not (pts.ndim == 2 and pts.shape[0] == n and pts.shape[1] >= 3):
        raise ValueError(f"count: points {pts.shape} do not match the truth's {n} points")
    if len(pred) != n:
        raise ValueError(f"count: the prediction has {len(pred)} points, the truth {n}")
    r = np.hypot(pts[:, 0], pts[:, 1])
    finite = np.isfinite(pts[:, :3]).all(axis=1)
    inside = finite & (r <= scope.max_range) & ~truth.ignored
    near = inside & (r <= scope.near)
    c: dict[str, int] = dict.fromkeys(COUNTERS, 0)
    c["points"] = n
    c["scored"] = _n(inside)
    g, pg = truth.ground, pred.ground
    # protocol A: vegetation is not scored
    a = inside & ~truth.vegetation
    c["ga_tp"], c["ga_fp"], c["ga_fn"] = _n(a & g & pg), _n(a & ~g & pg), _n(a & g & ~pg)
    # protocol B: low vegetation is ground, the rest is not
    gb = g | truth.low_vegetation
    c["gb_tp"], c["gb_fp"] = _n(inside & gb & pg), _n(inside & ~gb & pg)
    c["gb_fn"] = _n(inside & gb & ~pg)
    t, pt = truth.traversable, pred.traversable
    c["tr_tp"], c["tr_fp"] = _n(inside & t & pt), _n(inside & ~t & pt)
    c["tr_fn"] = _n(inside & t & ~pt)
    crit = pred.critical
    solid = near & truth.solid & (pts[:, 2] <= scope.solid_top)
    c["solid"], c["solid_hit"] = _n(solid), _n(solid & crit)
    c["solid_flag"] = _n(solid & (crit | pred.caution))
    c["grass_flag"] = _n(near & truth.grass & (crit | pred.caution))
    for key, mask in (
        ("ground", truth.ground & ~truth.grass),
        ("grass", truth.grass),
        ("veg", truth.low_vegetation & ~truth.grass),
    ):
        sel = near & mask
        c[f"{key}_near"], c[f"{key}_fc"] = _n(sel), _n(sel & crit)
    neg = near & truth.negative
    c["negative"], c["negative_hit"] = _n(neg), _n(neg & crit)
    ov = near & truth.overhanging
    c["overhang"], c["overhang_hit"] = _n(ov), _n(ov & crit)
    return Counts(c, 1)


def _ratio(a: int, b: int) -> float:
    return a / b if b > 0 else math.nan


def prf(tp: int, fp: int, fn: int) -> dict[str, float]:
    """Precision, recall, F1 and IoU; NaN where undefined."""
    p, r = _ratio(tp, tp + fp), _ratio(tp, tp + fn)
    f1 = _ratio(2 * tp, 2 * tp + fp + fn)
    return {"precision": p, "recall": r, "f1": f1, "iou": _ratio(tp, tp + fp + fn)}


def scores(c: Counts) -> dict[str, float]:
    """The figures of (pooled) counts; see the module docstring."""
    n = c.n
    out: dict[str, float] = {}
    for prefix, key in (("ground_a", "ga"), ("ground_b", "gb"), ("traversable", "tr")):
        for name, v in prf(n[f"{key}_tp"], n[f"{key}_fp"], n[f"{key}_fn"]).items():
            out[f"{prefix}_{name}"] = v
    out["solid_recall"] = _ratio(n["solid_hit"], n["solid"])
    out["solid_flagged"] = _ratio(n["solid_flag"], n["solid"])
    out["flagged_grass"] = _ratio(n["grass_flag"], n["grass_near"])
    out["false_critical_ground"] = _ratio(n["ground_fc"], n["ground_near"])
    out["false_critical_grass"] = _ratio(n["grass_fc"], n["grass_near"])
    out["false_critical_vegetation"] = _ratio(n["veg_fc"], n["veg_near"])
    out["negative_recall"] = _ratio(n["negative_hit"], n["negative"])
    out["overhang_recall"] = _ratio(n["overhang_hit"], n["overhang"])
    return out

"""The navigation layer above the behaviours: a route over a grid of critical cells.

RAVON's behaviours avoid obstacles locally (paper Sec. VII); where to go comes from above.
A purely reactive layer is trapped by an obstacle wider than its sector maps reach (a ditch
12 m across the trail, two branches forming a V), so the closed loop replans a route every
``ControlParams.replan_period`` seconds over the critical cells the system's own short-term
memory holds (``ug.Pipeline``'s map for ours), and the path sensor the behaviours read follows
that route instead of the bare trail. The behaviours still read only the virtual sensors and
the path sensor; the planner never sees the world.

The same wavefront measures how wide a course's way is (``widest_passage`` over the
simulator's truth map, ``evaluate.course_passage``): ``sim-eval`` reports it per course, so a
failure on a course no one could drive is told from a failure of the system.

Planning (numpy and the C++ core, no dependency): cells are blocked within ``clearance``
[m] of a critical cell (the robot's half width and a margin: the robot's centre line may not
pass closer); every other cell costs 1 per metre plus ``near_cost`` falling linearly to 0
over ``band`` [m] beyond the blocked zone (keep clear where there is room). The cost to come
is a wavefront from the start (Dijkstra over the 8-neighbourhood, in the C++ core: exactly
the fixed point of sweeping the Bellman equation, which the planner did in numpy before, at
a fraction of the cost); the route descends it from the reachable cell nearest the target.
Unknown cells are free: the route is optimistic and the behaviours, which see the obstacles
as they appear, keep the robot off them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from undergrowth import _core

__all__ = ["Grid", "distance_cells", "distance_to_polyline", "plan", "widest_passage"]

_SQ2 = math.sqrt(2.0)
_STEPS = [(-1, -1, _SQ2), (-1, 0, 1.0), (-1, 1, _SQ2), (0, -1, 1.0),
          (0, 1, 1.0), (1, -1, _SQ2), (1, 0, 1.0), (1, 1, _SQ2)]  # fmt: skip


@dataclass(frozen=True)
class Grid:
    """A boolean grid of critical cells: row = y, column = x, cell [0, 0] at world origin
    (x0, y0) (its corner), cells of `resolution` [m]."""

    critical: np.ndarray
    x0: float
    y0: float
    resolution: float
    tactile: np.ndarray | None = None  # cells to test with the bumper (rating >= 0.5)

    @classmethod
    def from_points(cls, xy: np.ndarray, center: tuple[float, float], half_size: float,
                    resolution: float = 0.2, tactile_xy: np.ndarray | None = None,
                    fence: tuple[float, float, float, float] | None = None) -> Grid:  # fmt: skip
        """The cells within half_size [m] of center that hold any of the world points xy
        (critical) or tactile_xy (tactile); cells outside fence (x0, x1, y0, y1) [m] are
        critical too."""
        n = int(math.ceil(2.0 * half_size / resolution))
        x0, y0 = center[0] - 0.5 * n * resolution, center[1] - 0.5 * n * resolution
        empty = cls(np.zeros((n, n), bool), float(x0), float(y0), float(resolution))
        tactile = None if tactile_xy is None else empty.mask(tactile_xy)
        critical = empty.mask(xy)
        if fence is not None:
            cx, cy = empty.axes()
            out_x = (cx < fence[0]) | (cx > fence[1])
            out_y = (cy < fence[2]) | (cy > fence[3])
            critical |= out_y[:, None] | out_x[None, :]
        return cls(critical, float(x0), float(y0), float(resolution), tactile)

    def mask(self, xy: np.ndarray) -> np.ndarray:
        """True on the cells that hold any of the world points xy (K, 2), the grid's shape."""
        ny, nx = self.critical.shape
        out = np.zeros((ny, nx), bool)
        pts = np.asarray(xy, dtype=float).reshape(-1, 2)
        c = np.floor((pts[:, 0] - self.x0) / self.resolution).astype(np.int64)
        r = np.floor((pts[:, 1] - self.y0) / self.resolution).astype(np.int64)
        ok = (r >= 0) & (r < ny) & (c >= 0) & (c < nx)
        out[r[ok], c[ok]] = True
        return out

    def cell(self, x: float, y: float) -> tuple[int, int]:
        """(row, column) of a world position, clipped into the grid."""
        ny, nx = self.critical.shape
        r = min(max(math.floor((y - self.y0) / self.resolution), 0), ny - 1)
        c = min(max(math.floor((x - self.x0) / self.resolution), 0), nx - 1)
        return r, c

    def axes(self) -> tuple[np.ndarray, np.ndarray]:
        """World x of the columns' centres (nx,) and y of the rows' centres (ny,)."""
        ny, nx = self.critical.shape
        return (self.x0 + (np.arange(nx) + 0.5) * self.resolution,
                self.y0 + (np.arange(ny) + 0.5) * self.resolution)  # fmt: skip

    def center(self, rc: np.ndarray) -> np.ndarray:
        """World (x, y) of cell centres (K, 2) from (row, column) pairs (K, 2)."""
        rc = np.asarray(rc, dtype=float).reshape(-1, 2)
        return np.column_stack([self.x0 + (rc[:, 1] + 0.5) * self.resolution,
                                self.y0 + (rc[:, 0] + 0.5) * self.resolution])  # fmt: skip


def _relax(d: np.ndarray, cost: np.ndarray, limit: float = math.inf) -> np.ndarray:
    """Cost to come: d[u] = min(d[u], d[v] + step(u, v) * cost[u]) over the 8 neighbours v,
    at its fixed point (the C++ core's Dijkstra; exactly what sweeping it until nothing changes
    gives); with a finite limit exact below it and at least limit elsewhere."""
    return _core.relax_wavefront(np.ascontiguousarray(d, dtype=np.float64),
                                 np.ascontiguousarray(cost, dtype=np.float64), limit)  # fmt: skip


def distance_cells(critical: np.ndarray, limit: int) -> np.ndarray:
    """Chamfer distance [cells] of every cell to the nearest critical cell, up to limit
    (cells farther away get limit)."""
    # From the critical cells alone, stopped at the limit: min(., limit) makes it what a start
    # of `limit` everywhere else gives.
    d = np.where(critical, 0.0, np.inf)
    return np.minimum(_relax(d, np.ones_like(d), float(limit)), float(limit))


def plan(
    grid: Grid, start: tuple[float, float], target: tuple[float, float], clearance: float,
    band: float = 1.5, near_cost: float = 3.0, tactile_cost: float = 8.0,
    extra: np.ndarray | None = None, comfort: float = 0.0, squeeze_cost: float = 20.0,
) -> np.ndarray | None:  # fmt: skip
    """World (x, y) waypoints (K, 2) from start to the reachable cell nearest target, or None
    if the start is boxed in. Cells within clearance [m] of a critical cell are blocked (the
    start's own blocked zone is left through its cheapest way out); within clearance of a
    tactile cell they cost tactile_cost more per metre (a bumper test is slow: go round when
    there is room). extra: a cost per metre added to every cell (the grid's shape), e.g. for
    leaving the trail. comfort [m]: cells closer than this to a critical cell (but not blocked)
    cost squeeze_cost more per metre: a gap the behaviours' evasion would still call blocked
    (its corridor is wider than the blocked zone) is taken only when going round is far longer
    (squeeze_cost times the squeeze's length)."""
    res = grid.resolution
    hard = int(math.ceil(clearance / res))
    soft = hard + max(1, int(math.ceil(band / res)))
    dist = distance_cells(grid.critical, soft)
    blocked = dist * res < clearance
    cost = 1.0 + near_cost * np.clip((soft - dist) / max(soft - hard, 1), 0.0, 1.0)
    if grid.tactile is not None and grid.tactile.any():
        cost = cost + tactile_cost * (distance_cells(grid.tactile, hard) * res < clearance)
    if comfort > clearance:
        cost = cost + squeeze_cost * (dist * res < comfort)
    if extra is not None:
        cost = cost + extra
    cost = np.where(blocked, np.inf, cost) * res
    sr, sc = grid.cell(*start)
    if blocked[sr, sc]:  # inside the blocked zone (a field marked around it): get out first
        cost = np.where(blocked, 20.0 * res, cost)
    # cost to come from the start (one wavefront); the reachable cell nearest the target is
    # the goal, and the route descends the wavefront from it back to the start
    come = _relax(_seed(blocked.shape, (sr, sc)), cost)
    ok = np.isfinite(come) & ~blocked
    ok = ok if ok.any() else np.isfinite(come)
    if not ok.any():
        return None
    tr, tc = grid.cell(*target)
    rr, cc = np.nonzero(ok)
    k = int(np.argmin((rr - tr) ** 2 + (cc - tc) ** 2))
    goal = (int(rr[k]), int(cc[k]))
    cells = [goal]
    ny, nx = blocked.shape
    r, c = goal
    for _ in range(ny * nx):
        if (r, c) == (sr, sc):
            break
        best, nxt = come[r, c], None
        for dr, dc, _ in _STEPS:
            q, p = r + dr, c + dc
            if 0 <= q < ny and 0 <= p < nx and come[q, p] < best:
                best, nxt = come[q, p], (q, p)
        if nxt is None:
            return None
        r, c = nxt
        cells.append(nxt)
    cells.reverse()
    return grid.center(np.array(cells))


def widest_passage(
    blocked: np.ndarray, resolution: float, start: tuple[int, int], goal: tuple[int, int],
    limit: float = 3.0,
) -> float:  # fmt: skip
    """[m] the largest clearance c (at most limit) for which a path of 8-neighbour cells runs
    from start to goal (row, column) with every cell's centre at least c from the centre of
    the nearest blocked cell (chamfer distance, ``distance_cells``): the half width of the
    widest body that could pass, ignoring its length and turns (an upper bound of what a
    vehicle can drive). 0.0 where no path avoids the blocked cells at all; cells outside the
    grid are out of bounds, not blocked."""
    blocked = np.asarray(blocked, dtype=bool)
    if blocked.ndim != 2 or blocked.size == 0:
        raise ValueError(f"passage: need a non-empty 2-D grid, got shape {blocked.shape}")
    if not (resolution > 0.0 and math.isfinite(resolution)):
        raise ValueError(f"passage: resolution must be > 0, got {resolution}")
    ny, nx = blocked.shape
    for name, (r, c) in (("start", start), ("goal", goal)):
        if not (0 <= r < ny and 0 <= c < nx):
            raise ValueError(f"passage: {name} cell {(r, c)} outside the grid {blocked.shape}")
    cap = int(math.ceil(limit / resolution)) + 1
    dist = distance_cells(blocked, cap) * resolution
    start, goal = (int(start[0]), int(start[1])), (int(goal[0]), int(goal[1]))

    def passes(c: float) -> bool:  # one wavefront over the cells at least c from blocked ones
        ok = dist >= c - 1e-9
        if not (ok[start] and ok[goal]):
            return False
        return bool(
            np.isfinite(_relax(_seed(blocked.shape, start), np.where(ok, 1.0, np.inf))[goal])
        )

    # the answer is one of the distances the grid holds: bisect over them (exact)
    values = np.unique(np.minimum(dist[dist > 0.0], limit))
    if len(values) == 0 or not passes(float(values[0])):
        return 0.0
    lo, hi = 0, len(values) - 1  # passes(values[lo]) holds
    while lo < hi:
        mid = (lo + hi + 1) // 2
        lo, hi = (mid, hi) if passes(float(values[mid])) else (lo, mid - 1)
    return float(values[lo])


def distance_to_polyline(grid: Grid, polyline: np.ndarray) -> np.ndarray:
    """[m] distance of every cell centre to a world polyline (K, 2), the grid's shape."""
    ny, nx = grid.critical.shape
    px, py = np.meshgrid(*grid.axes())
    best = np.full((ny, nx), np.inf)
    w = np.asarray(polyline, dtype=float).reshape(-1, 2)
    for a, b in zip(w[:-1], w[1:], strict=True):
        d = b - a
        t = np.clip(((px - a[0]) * d[0] + (py - a[1]) * d[1]) / max(float(d @ d), 1e-12), 0, 1)
        best = np.minimum(best, np.hypot(px - a[0] - t * d[0], py - a[1] - t * d[1]))
    return best


def _seed(shape: tuple[int, int], rc: tuple[int, int]) -> np.ndarray:
    d = np.full(shape, np.inf)
    d[rc] = 0.0
    return d

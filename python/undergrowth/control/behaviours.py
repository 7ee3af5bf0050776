"""Behaviour modules in the style of iB2C (the behaviour-based network RAVON runs, paper
Sec. III and VII), and the fusion nodes that combine them.

Every behaviour B has, per control cycle,

- a stimulation s in [0, 1]: how relevant B finds the situation it sees,
- an inhibition i in [0, 1]: the strongest activity of the behaviours that inhibit B,
- an activity a = s (1 - i): how much of B's output the network takes,
- a target rating r in [0, 1]: how far from its goal B is (0: content),
- an output: a :class:`Command` (speed [m/s], curvature [1/m], crab [rad]).

Behaviours read only a :class:`Perception`: the virtual sensors (sector maps, paper Sec. VII),
the bumper, and the path sensor (bearing and distance of the path ahead in the vehicle
frame). Each can be run alone: ``behaviour.evaluate(perception, inhibition)``.

Fusion (see :func:`weighted_fusion`, :func:`maximum_fusion`, :func:`min_speed_fusion`):

- motion (what to do): the activity-weighted average of the outputs,
  u = sum(a_k u_k) / sum(a_k), the fusion's activity the largest a_k;
- safety (how fast at most): every speed-limit behaviour k allows
  v_k' = v_max - a_k (v_max - v_k); the smallest allowed speed wins.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from undergrowth.control.vehicle import ControlParams, clamp, tightest_curvature

__all__ = [
    "BackOff",
    "Behaviour",
    "Command",
    "EvadeCritical",
    "FollowPath",
    "Perception",
    "SlowDown",
    "State",
    "StopCritical",
    "Swept",
    "TactileCreep",
    "Track",
    "TurnAround",
    "critical_behind",
    "driven_over",
    "fence_points",
    "maximum_fusion",
    "min_speed_fusion",
    "obstacle_points",
    "swept_side_clearance",
    "to_vehicle_frame",
    "weighted_fusion",
]


@dataclass(frozen=True)
class Command:
    """speed [m/s] along vehicle x (negative: backwards), curvature [1/m] (positive: left),
    crab [rad] (parallel-steering angle)."""

    speed: float = 0.0
    curvature: float = 0.0
    crab: float = 0.0


@dataclass
class Perception:
    """What behaviours may read. sensors: name -> SectorMap (``ug.Pipeline.sensors`` or a
    baseline's); bumper: ``sim.contact.BumperReading`` (or any object with ``deflection``,
    ``rigid``, ``point``); path_bearing [rad] and path_distance [m]: the look-ahead point of
    the path in the vehicle frame; goal_distance [m]; speed [m/s], curvature [1/m] and crab
    angle [rad] the vehicle drives now; t [s]; routed: the path is a route the navigation
    layer planned round the critical cells of the map (marks included), not the bare trail;
    fence: vehicle-frame (x, y) [m] points (K, 2) of the operating area's border near the
    robot (a geofence, ``fence_points``), read as critical obstacles, or None; track:
    vehicle-frame (x, y) [m] points (K, 2) of the way the robot came, oldest first
    (odometry, ``Track``), or None; swept: vehicle-frame poses (K, 3) of the forward driving
    behind it (odometry, ``Swept``), or None."""

    sensors: dict[str, Any]
    bumper: Any = None
    path_bearing: float = 0.0
    path_distance: float = math.inf
    goal_distance: float = math.inf
    speed: float = 0.0
    curvature: float = 0.0
    t: float = 0.0
    crab: float = 0.0
    routed: bool = False
    fence: np.ndarray | None = None
    track: np.ndarray | None = None
    swept: np.ndarray | None = None
    _points: dict[bool, np.ndarray] = field(default_factory=dict, repr=False)

    def points(self, critical: bool, vehicle: Any) -> np.ndarray:
        """(K, 3) x, y [m] (vehicle frame) and rating of the obstacles the sector maps hold
        (critical maps only, or all maps), and the fence's points (rating 1)."""
        if critical not in self._points:
            pts = obstacle_points(self.sensors, critical, vehicle)
            if self.fence is not None and len(self.fence):
                f = np.asarray(self.fence, dtype=float).reshape(-1, 2)
                pts = np.concatenate([pts, np.column_stack([f, np.ones(len(f))])])
            self._points[critical] = pts
        return self._points[critical]


def to_vehicle_frame(xy: np.ndarray, x: float, y: float, yaw: float) -> np.ndarray:
    """World (x, y) [m] points (K, 2) in the frame of a vehicle at (x, y) heading yaw [rad]."""
    w = np.asarray(xy, dtype=float).reshape(-1, 2) - (x, y)
    c, s = math.cos(yaw), math.sin(yaw)
    return np.column_stack([c * w[:, 0] + s * w[:, 1], -s * w[:, 0] + c * w[:, 1]])


class Track:
    """Odometry's trail of the way the robot came: world (x, y) [m] of the vehicle origin
    every step [m] of forward driving, up to length [m]; backing along it uses it up (points
    within step of the robot, from the newest, are dropped), so a second back-off goes on
    along the older way. ``local(x, y, yaw)`` gives it in the vehicle frame."""

    def __init__(self, step: float = 0.2, length: float = 8.0) -> None:
        if step <= 0.0 or length < step:
            raise ValueError(f"track: need 0 < step <= length, got {step}, {length}")
        self.step, self.keep = float(step), max(2, int(math.ceil(length / step)) + 1)
        self.points: list[tuple[float, float]] = []

    def update(self, x: float, y: float, speed: float) -> None:
        if speed >= 0.0:
            last = self.points[-1] if self.points else None
            if last is None or math.hypot(x - last[0], y - last[1]) >= self.step:
                self.points.append((float(x), float(y)))
                del self.points[: max(0, len(self.points) - self.keep)]
        else:
            while self.points and math.hypot(x - self.points[-1][0],
                                             y - self.points[-1][1]) < self.step:  # fmt: skip
                self.points.pop()

    def local(self, x: float, y: float, yaw: float) -> np.ndarray:
        return to_vehicle_frame(np.asarray(self.points).reshape(-1, 2), x, y, yaw)


class Swept:
    """Odometry's memory of the ground the robot drove over forward: world poses (x, y [m],
    yaw [rad]) of the vehicle every step [m] of forward driving, up to length [m]. Unlike the
    ``Track`` it is not used up by backing off: what the footprint covered driving forward,
    behind a bumper that reported nothing rigid, holds nothing rigid (a rigid contact stops
    the robot within the bumper's travel, before its footprint). ``local(x, y, yaw)`` gives
    the poses in the current vehicle frame, (K, 3): x, y, heading."""

    def __init__(self, step: float = 0.2, length: float = 30.0) -> None:
        if step <= 0.0 or length < step:
            raise ValueError(f"swept: need 0 < step <= length, got {step}, {length}")
        self.step, self.keep = float(step), max(2, int(math.ceil(length / step)) + 1)
        self.poses: list[tuple[float, float, float]] = []

    def update(self, x: float, y: float, yaw: float, speed: float) -> None:
        if speed <= 0.0:
            return
        last = self.poses[-1] if self.poses else None
        if last is None or math.hypot(x - last[0], y - last[1]) >= self.step:
            self.poses.append((float(x), float(y), float(yaw)))
            del self.poses[: max(0, len(self.poses) - self.keep)]

    def local(self, x: float, y: float, yaw: float) -> np.ndarray:
        if not self.poses:
            return np.zeros((0, 3))
        a = np.asarray(self.poses, dtype=float)
        xy = to_vehicle_frame(a[:, :2], x, y, yaw)
        return np.column_stack([xy, a[:, 2] - yaw])


def driven_over(
    points: np.ndarray, poses: np.ndarray | None, front_x: float, rear_x: float,
    half_width: float, inset: float,
) -> np.ndarray:  # fmt: skip
    """Mask of vehicle-frame (x, y) points (K, >= 2) that lay, at one of the poses (vehicle
    frame, (M, 3), ``Swept.local``), inside the footprint [rear_x, front_x] x [-half_width,
    half_width] shrunk by inset [m] on every side."""
    pts = np.asarray(points, dtype=float)
    if poses is None or len(poses) == 0 or len(pts) == 0:
        return np.zeros(len(pts), dtype=bool)
    dx = pts[None, :, 0] - poses[:, None, 0]
    dy = pts[None, :, 1] - poses[:, None, 1]
    c, s = np.cos(poses[:, 2])[:, None], np.sin(poses[:, 2])[:, None]
    lx, ly = c * dx + s * dy, -s * dx + c * dy
    inside = (lx <= front_x - inset) & (lx >= rear_x + inset) & (np.abs(ly) <= half_width - inset)
    return inside.any(axis=0)


def fence_points(
    fence: tuple[float, float, float, float], x: float, y: float, yaw: float,
    reach: float = 8.0, step: float = 0.2, inset: float = 0.2,
) -> np.ndarray:  # fmt: skip
    """The geofence as a virtual sensor: vehicle-frame (x, y) [m] points (K, 2), every step
    [m] along the border of the operating area fence = (x0, x1, y0, y1) [m] (world frame)
    moved inset [m] inwards, within reach [m] of the robot at (x, y, yaw). The behaviours
    read them as critical obstacles: the route keeps inside the area, and so must an
    evasion or a back-off (the simulator's terrain ends there)."""
    x0, x1, y0, y1 = fence[0] + inset, fence[1] - inset, fence[2] + inset, fence[3] - inset
    if x1 <= x0 or y1 <= y0:
        raise ValueError(f"fence {fence}: no area left inside an inset of {inset} m")
    parts = []
    for fixed, lo, hi, vertical in ((x0, y0, y1, True), (x1, y0, y1, True),
                                    (y0, x0, x1, False), (y1, x0, x1, False)):  # fmt: skip
        d = abs((x if vertical else y) - fixed)
        if d > reach:
            continue
        half = math.sqrt(reach * reach - d * d)
        centre = y if vertical else x
        a, b = max(lo, centre - half), min(hi, centre + half)
        if b < a:
            continue
        t = np.arange(a, b + 0.5 * step, step)
        parts.append(
            np.column_stack(
                [np.full(len(t), fixed), t] if vertical else [t, np.full(len(t), fixed)]
            )
        )
    return to_vehicle_frame(np.concatenate(parts) if parts else np.zeros((0, 2)), x, y, yaw)


@dataclass(frozen=True)
class State:
    """One behaviour's cycle: stimulation, inhibition, activity, target rating, output."""

    name: str
    s: float
    i: float
    a: float
    r: float
    u: Command


def obstacle_points(sensors: dict[str, Any], critical: bool, vehicle: Any) -> np.ndarray:
    """Obstacles of the sector maps as vehicle-frame points with their rating, (K, 3).

    A polar sector gives the point on its bearing line at its footprint distance; a Cartesian
    cell of the front lanes the point at that distance ahead of the bumper in the lane's
    middle; a side cell the point that far beside the footprint."""
    rows = []
    hw, fx = 0.5 * vehicle.width, vehicle.front_x
    for name, m in sensors.items():
        if m.critical != critical:
            continue
        d = np.asarray(m.distance, dtype=float)
        ok = np.isfinite(d)
        if not ok.any():
            continue
        base = name.split("/")[0]
        if m.kind == "polar":
            th = np.asarray(m.angles)[ok]
            r = _range_on_bearing(d[ok], th, hw)
            xy = np.column_stack([fx + r * np.cos(th), r * np.sin(th)])
        else:
            c = np.asarray(m.centers)[ok]
            if base == "left":
                xy = np.column_stack([c[:, 0], hw + d[ok]])
            elif base == "right":
                xy = np.column_stack([c[:, 0], -hw - d[ok]])
            elif base == "rear":
                xy = np.column_stack([vehicle.front_x - vehicle.length - d[ok], c[:, 1]])
            else:
                xy = np.column_stack([fx + d[ok], c[:, 1]])
        rows.append(np.column_stack([xy, np.asarray(m.rating, dtype=float)[ok]]))
    return np.concatenate(rows) if rows else np.zeros((0, 3))


def _range_on_bearing(d: np.ndarray, th: np.ndarray, hw: float) -> np.ndarray:
    """[m] range r from the bumper's middle along bearing th whose footprint distance is d:
    r cos(th) while r |sin(th)| <= hw (straight ahead of the bumper), else the root of
    hypot(r cos, r |sin| - hw) = d."""
    c, s = np.cos(th), np.abs(np.sin(th))
    ahead = d / np.maximum(c, 1e-6)
    beside = s * hw + np.sqrt(np.maximum(d * d - (hw * c) ** 2, 0.0))
    return np.where(ahead * s <= hw, ahead, beside)


def corridor(points: np.ndarray, curvature: Any, half_width: float, front_x: float):
    """For vehicle-frame points (K, >= 2): (along [m], lateral [m]) relative to the arc the
    front axle drives at `curvature` (a number, or an array of B curvatures: (B, K) results);
    along is measured from the bumper. Points with lateral <= half_width lie in the swept
    corridor."""
    x, y = points[:, 0], points[:, 1]
    k = np.atleast_1d(np.asarray(curvature, dtype=float))[:, None]
    straight = np.abs(k) < 1e-4
    ks = np.where(straight, 1e-4, k)
    radius = 1.0 / ks
    dist = np.hypot(x, y - radius)
    angle = np.arctan2(x, np.sign(radius) * (radius - y))
    angle = np.where(angle < -0.5 * np.pi, angle + 2 * np.pi, angle)
    along = np.where(straight, x, np.abs(radius) * angle) - front_x
    lateral = np.where(straight, np.abs(y), np.abs(dist - np.abs(radius)))
    if np.ndim(curvature) == 0:
        return along[0], lateral[0]
    return along, lateral


def clearance(
    points: np.ndarray, curvature: Any, half_width: float, front_x: float, body: Any = None
) -> Any:
    """[m] free distance ahead of the bumper along the arc (inf if nothing blocks it); an
    array of curvatures gives an array. body: (rear_x, half width, margin, pivot_x) [m] of
    the footprint: the body turns about pivot_x (with RAVON's counter-phase steering the
    middle between the axles), so beside the body closer than margin an obstacle ahead of the
    pivot blocks (0) a turn towards it, and one behind the pivot a turn away from it: the
    rear swings out of the turn and would sweep into it."""
    many = np.ndim(curvature) > 0
    if len(points) == 0:
        return np.full(np.shape(curvature), np.inf) if many else math.inf
    ks = np.atleast_1d(curvature)
    along, lateral = corridor(points, ks, half_width, front_x)
    block = (lateral <= half_width) & (along > -front_x)
    free = np.where(block, np.maximum(along, 0.0), np.inf).min(axis=1)
    if body is not None:
        pivot = body[3]
        x, y, beside = _beside(points, body, front_x)
        turn = np.sign(ks) * (np.abs(ks) > 0.05)
        for side in (1.0, -1.0):
            near = beside & (np.sign(y) == side)
            if np.any(near & (x >= pivot)):
                free = np.where(turn == side, 0.0, free)
            if np.any(near & (x < pivot)):
                free = np.where(turn == -side, 0.0, free)
    return free if many else float(free[0])


def _beside(points: np.ndarray, body: Any, front_x: float):
    """(x, y, mask) of the points beside the footprint closer than body's margin."""
    rear_x, hw, margin = body[:3]
    x, y = points[:, 0], points[:, 1]
    return x, y, (x >= rear_x) & (x <= front_x) & (np.abs(y) - hw < margin)


def _arc_end(curvature: np.ndarray, crab: np.ndarray, length: np.ndarray):
    """Vehicle-frame end points of arcs (or crab lines) of the given lengths from the origin."""
    k = np.where(np.abs(curvature) < 1e-6, 1e-6, curvature)
    a = k * length
    x = np.where(crab != 0.0, length * np.cos(crab), np.sin(a) / k)
    y = np.where(crab != 0.0, length * np.sin(crab), (1.0 - np.cos(a)) / k)
    return x, y


def crab_clearance(
    points: np.ndarray, crab: Any, half_width: float, front_x: float, body: Any = None
) -> Any:
    """[m] free distance ahead of the bumper when moving straight at crab angle(s) [rad]
    (parallel steering): the points turned by -crab about the bumper's middle, then the
    straight corridor. body: as for :func:`clearance`; a crab towards an obstacle beside the
    body closer than margin is blocked (0): the whole side moves into it."""
    crabs = np.atleast_1d(np.asarray(crab, dtype=float))
    out = np.full(len(crabs), np.inf)
    for k, b in enumerate(crabs):
        c, s = math.cos(b), math.sin(b)
        x, y = points[:, 0] - front_x, points[:, 1]
        turned = np.column_stack([c * x + s * y + front_x, -s * x + c * y])
        out[k] = clearance(turned, 0.0, half_width, front_x)
    if body is not None and len(points):
        _, y, beside = _beside(points, body, front_x)
        for side in (1.0, -1.0):
            if np.any(beside & (np.sign(y) == side)):
                out = np.where(np.sign(crabs) * (np.abs(crabs) > 1e-3) == side, 0.0, out)
    return out if np.ndim(crab) > 0 else float(out[0])


def _track_reach(track: np.ndarray) -> float:
    """[m] along a vehicle-frame track (oldest first) from the robot to its oldest point."""
    w = np.asarray(track, dtype=float).reshape(-1, 2)
    if len(w) == 0:
        return 0.0
    return float(np.hypot(*w[-1]) + np.sum(np.hypot(*np.diff(w, axis=0).T)))


def critical_behind(p: Perception, vehicle: Any, half_width: float, gap: float) -> bool:
    """True if a critical obstacle stands behind the footprint, within half_width [m] of the
    centre line and closer than gap [m] to the rear (backing into it is blocked)."""
    pts = p.points(True, vehicle)
    rear_x = vehicle.front_x - vehicle.length
    behind = pts[(pts[:, 0] < rear_x) & (np.abs(pts[:, 1]) < half_width)]
    return bool(len(behind) and float(rear_x - behind[:, 0].max()) < gap)


def swept_side_clearance(
    points: np.ndarray, curvature: np.ndarray, crab: np.ndarray, body: Any, half_width: float,
    front_x: float, horizon: float, step: float = 0.1, reverse: bool = False,
) -> np.ndarray:  # fmt: skip
    """[m] how far each motion runs before the footprint's sides sweep into an obstacle point:
    before a point beside the body (x within [rear x, front_x]) comes closer than half_width
    to the centre line, and closer than it already was (a point already that close blocks only
    the motions that bring it closer still). The motions: an arc at curvature [1/m] about the
    ICR of RAVON's counter-phase steering (x = body's pivot, y = 1 / curvature), or, where
    crab [rad] is not 0, straight at that crab angle; sampled every step [m] of travel up to
    horizon [m]; inf where nothing is met. body: as for :func:`clearance`. A point ahead of
    the bumper is the corridor's (:func:`clearance`) until the motion brings it beside the
    body, so this adds what the corridor does not see: the sides and the swinging rear. (A
    point within a step of the body's end can slip past it between samples; the margin in
    half_width absorbs that.) reverse: the same motions driven backwards (a point behind the
    rear is then met as it comes beside the body)."""
    k = np.asarray(curvature, dtype=float)
    c = np.asarray(crab, dtype=float)
    out = np.full(len(k), np.inf)
    if len(points) == 0 or len(k) == 0:
        return out
    rear_x, pivot = body[0], body[3]
    x0, y0 = points[None, :, 0], points[None, :, 1]
    beside = (x0 >= rear_x) & (x0 <= front_x)
    limit = np.where(beside, np.minimum(np.abs(y0), half_width), half_width) - 1e-3
    crabbing = (c != 0.0)[:, None]
    no_turn = np.abs(k) < 1e-6
    straight = no_turn[:, None] & ~crabbing
    radius = 1.0 / np.where(no_turn, 1e-6, k)[:, None]  # the ICR's y
    dx, dy = x0 - pivot, y0 - radius
    tan_c = np.tan(c)[:, None]
    for travel in np.arange(step, horizon + 0.5 * step, step):
        s = -travel if reverse else travel  # along x
        a = k[:, None] * s  # the yaw after s: the point turns by -a about the ICR
        ca, sa = np.cos(a), np.sin(a)
        xs = np.where(straight | crabbing, x0 - s, ca * dx + sa * dy + pivot)
        ys = np.where(crabbing, y0 - s * tan_c, np.where(straight, y0, -sa * dx + ca * dy + radius))
        hit = ((xs >= rear_x) & (xs <= front_x) & (np.abs(ys) < limit)).any(axis=1)
        out = np.where(hit & np.isinf(out), travel - step, out)
        if np.all(np.isfinite(out)):
            break
    return out


def path_clearance(points: np.ndarray, curvature: float, crab: float, hw: float, fx: float):
    """Clearance along the motion: an arc at `curvature`, or straight at `crab` if crabbing."""
    if abs(crab) > 1e-3:
        return crab_clearance(points, crab, hw, fx)
    return clearance(points, curvature, hw, fx)


class Behaviour(ABC):
    """Base: override ``stimulation``, ``output`` and optionally ``target_rating``."""

    name = "behaviour"
    limits_speed = False  # True: its output speed is a limit for the safety fusion

    def __init__(self, vehicle: Any, params: ControlParams | None = None) -> None:
        self.vehicle = vehicle  # ug.Config().vehicle: sizes and speeds
        self.p = params if params is not None else ControlParams()

    @property
    def body(self) -> tuple[float, float, float, float]:
        """(rear x, half width, side margin, pivot x) [m] of the footprint for turning checks;
        the pivot: midway between the axles (``vehicle.wheelbase``), about which the body
        turns with counter-phase steering."""
        v = self.vehicle
        pivot = -0.5 * (v.length - v.wheel_diameter)
        return v.front_x - v.length, 0.5 * v.width, self.p.side_margin, pivot

    @property
    def max_curvature(self) -> float:
        """[1/m] the tightest turn in normal steering (``vehicle.tightest_curvature``)."""
        return tightest_curvature(self.vehicle, self.p.max_steer_deg)

    @property
    def half_width(self) -> float:
        return 0.5 * self.vehicle.width + self.p.corridor_margin

    @property
    def narrow(self) -> float:
        """[m] the narrow half width: critical field centres kept squeeze_margin (half a
        field) off the footprint, so the field stays outside it."""
        return 0.5 * self.vehicle.width + self.p.squeeze_margin

    def reverse_sweep(self, p: Perception, curvatures: np.ndarray, horizon: float) -> np.ndarray:
        """[m] how far reversing at each curvature runs, up to horizon, before the body (its
        sides, its rear) sweeps into a critical field within ``narrow``
        (``swept_side_clearance`` reversing)."""
        k = np.asarray(curvatures, dtype=float)
        return swept_side_clearance(p.points(True, self.vehicle), k, np.zeros(len(k)), self.body,
                                    self.narrow, self.vehicle.front_x, horizon,
                                    reverse=True)  # fmt: skip

    @abstractmethod
    def stimulation(self, p: Perception) -> float: ...

    @abstractmethod
    def output(self, p: Perception) -> Command: ...

    def target_rating(self, p: Perception) -> float:
        return self.stimulation(p)

    def evaluate(self, p: Perception, inhibition: float = 0.0) -> State:
        s = clamp(self.stimulation(p), 0.0, 1.0)
        i = clamp(inhibition, 0.0, 1.0)
        a = s * (1.0 - i)
        u = self.output(p) if a > 0.0 else Command()
        return State(self.name, s, i, a, clamp(self.target_rating(p), 0.0, 1.0), u)


class FollowPath(Behaviour):
    """Pure pursuit of the path's look-ahead point at top speed until the goal is reached."""

    name = "follow_path"

    def stimulation(self, p: Perception) -> float:
        return 0.0 if p.goal_distance <= self.p.goal_tolerance else 1.0

    def output(self, p: Perception) -> Command:
        b = p.path_bearing
        # Pure pursuit's 2 sin(b) / d while the point lies ahead. Once it lies behind, the
        # tightest turn towards it: sin(b) falls back to 0 there (a point straight behind
        # would be driven away from), and 2 / d for a far point (the trail 12 m off after a
        # detour) is a circle of d across, which drives on away from it for as long again.
        d = max(p.path_distance, 1e-3)
        if abs(b) <= 0.5 * math.pi:
            k = 2.0 * math.sin(b) / d
        else:
            k = math.copysign(max(2.0 / d, self.max_curvature), b)
        turn = max(0.2, math.cos(b))  # slower while facing away from the path
        return Command(self.vehicle.max_speed * turn, k)

    def target_rating(self, p: Perception) -> float:
        return abs(p.path_bearing) / math.pi


class SlowDown(Behaviour):
    """Any obstacle in the corridor ahead within slow_distance: at most slow_speed (paper:
    obstacles rated < 0.5 are traversable at reduced speed)."""

    name = "slow_down"
    limits_speed = True

    def _nearest(self, p: Perception) -> float:
        pts = p.points(False, self.vehicle)
        return clearance(pts, p.curvature, self.half_width, self.vehicle.front_x)

    def stimulation(self, p: Perception) -> float:
        d = self._nearest(p)
        return clamp((self.p.slow_distance - d) / (0.5 * self.p.slow_distance), 0, 1)

    def output(self, p: Perception) -> Command:
        return Command(self.p.slow_speed, 0.0)


class TactileCreep(Behaviour):
    """A solid or dense obstacle rated >= 0.5 (not critical) within creep_distance ahead:
    creep so the bumper can test it (paper Sec. III). The bumper meets it at
    vehicle.creep_speed; farther off the speed is that from which braking at creep_decel
    reaches creep_speed at the bumper (its spring travel ahead of the footprint, less a
    field's half width, 0.1 m, for where in its field the obstacle stands). The test has
    answered, and the robot pushes on at probe_speed, while the bumper is pushed only by
    yielding vegetation (deflected, not rigid), or once it has crept through the whole field
    of the obstacle in its reach (its travel and the field, probe_after [m]) and felt nothing
    rigid: there was nothing solid where the map put it (grass too soft to deflect the spring,
    or no obstacle at all); a passed test holds through the patch (see ``observe``). A rigid
    contact, reversing, or leaving the patch starts over."""

    name = "tactile_creep"
    limits_speed = True
    FIELD_HALF = 0.1  # [m] half a map field: the obstacle may stand anywhere in its field

    def __init__(self, vehicle: Any, params: ControlParams | None = None) -> None:
        super().__init__(vehicle, params)
        self.probed = 0.0  # [m] crept with a tactile obstacle in the bumper's reach, no rigid
        self._last_t: float | None = None
        self._memo: tuple[Perception, float] | None = None

    @property
    def probe_after(self) -> float:
        return self.p.bumper_travel + 2.0 * self.FIELD_HALF

    def observe(self, p: Perception) -> None:
        """Counts the distance crept with a tactile obstacle in the bumper's reach (once per
        cycle, before ``evaluate``). The count, and a passed test, hold while the robot stays
        in the patch (a tactile obstacle within creep_distance): the bumper has shown that
        where the map puts solid structure the robot meets none, and the rest of the patch is
        met at probe_speed, where a rigid contact still stops the robot (its spring travel is
        longer than the stop from probe_speed). The nearest tactile field along the motion
        may leave the bumper's reach for a cycle (the evasion bends the path, a field is
        cleared) without the test starting over. Leaving the patch, reversing or a rigid
        contact starts over."""
        dt = 0.0 if self._last_t is None else max(p.t - self._last_t, 0.0)
        self._last_t = p.t
        reach = self.p.bumper_travel + self.FIELD_HALF
        rigid = p.bumper is not None and p.bumper.rigid
        d = self._distance(p)
        if rigid or p.speed < 0.0 or d > self.p.creep_distance:
            self.probed = 0.0
        elif d <= reach:
            self.probed += p.speed * dt

    def _distance(self, p: Perception) -> float:
        """[m] to the nearest tactile obstacle along the motion; once per perception (observe,
        stimulation and output all ask)."""
        if self._memo is not None and self._memo[0] is p:
            return self._memo[1]
        pts = p.points(False, self.vehicle)
        pts = pts[(pts[:, 2] >= 0.5) & (pts[:, 2] < 1.0)] if len(pts) else pts
        hw = 0.5 * self.vehicle.width
        if p.swept is not None and len(pts):  # fields the footprint covered: nothing rigid
            rear = self.body[0]
            pts = pts[~driven_over(pts, p.swept, self.vehicle.front_x, rear, hw, self.FIELD_HALF)]
        d = path_clearance(pts, p.curvature, p.crab, hw, self.vehicle.front_x)
        self._memo = (p, d)
        return d

    def stimulation(self, p: Perception) -> float:
        return 1.0 if self._distance(p) <= self.p.creep_distance else 0.0

    def output(self, p: Perception) -> Command:
        creep = self.vehicle.creep_speed
        b = p.bumper
        if b is not None and not b.rigid and getattr(b, "deflection", 0.0) > 0.0:
            return Command(max(creep, self.p.probe_speed), 0.0)
        if self.probed >= self.probe_after and not (b is not None and b.rigid):
            return Command(max(creep, self.p.probe_speed), 0.0)
        gap = max(self._distance(p) - self.p.bumper_travel - self.FIELD_HALF, 0.0)
        return Command(math.sqrt(creep * creep + 2.0 * self.p.creep_decel * gap), 0.0)


class StopCritical(Behaviour):
    """A critical obstacle in the corridor too close to evade (within the braking distance
    plus stop_margin): stop."""

    name = "stop_critical"
    limits_speed = True

    def stimulation(self, p: Perception) -> float:
        pts = p.points(True, self.vehicle)
        d = path_clearance(pts, p.curvature, p.crab, self.narrow, self.vehicle.front_x)
        brake = max(p.speed, 0.0) ** 2 / (2.0 * self.p.max_decel)
        return 1.0 if d <= self.p.stop_margin + brake else 0.0

    def output(self, p: Perception) -> Command:
        return Command(0.0, 0.0)


class EvadeCritical(Behaviour):
    """A critical obstacle in the corridor within evade_distance: steer to the free bearing
    (by the critical sector maps) closest to the path's, left or right; keeps its side."""

    name = "evade_critical"

    def __init__(self, vehicle: Any, params: ControlParams | None = None) -> None:
        super().__init__(vehicle, params)
        self.bearings = np.radians(np.arange(-50.0, 50.1, 2.5))
        self.crabs = np.radians([-20.0, -12.0, -6.0, 6.0, 12.0, 20.0])  # parallel steering
        self.side = 0  # +1 left, -1 right, 0 undecided
        self.avoid_side = 0  # a side that failed (set by BackOff): try the other one first

    def _blocked(self, p: Perception) -> float:
        pts = p.points(True, self.vehicle)
        k = 2.0 * math.sin(p.path_bearing) / max(p.path_distance, 1e-3)
        return min(
            clearance(pts, k, self.half_width, self.vehicle.front_x, self.body),
            path_clearance(pts, p.curvature, p.crab, self.half_width, self.vehicle.front_x),
        )

    def stimulation(self, p: Perception) -> float:
        d = self._blocked(p)
        lo = self.p.stop_margin
        return clamp((self.p.evade_distance - d) / (self.p.evade_distance - lo), 0, 1)

    def best_bearing(self, p: Perception) -> tuple[float, float, bool]:
        """(curvature [1/m], crab [rad], squeezing) to steer for: the candidate (an arc to a
        bearing, or a parallel-steering sideways move) free for evade_free if any is, nearest
        the path's bearing, preferring the side already chosen and arcs over crabbing.
        Three widths in turn, the first that leaves a candidate free: the footprint plus
        corridor_margin, with the turning rule beside the body (``clearance``'s body); the
        footprint plus squeeze_margin, with the turning rule; the same width with the body's
        sides swept along each motion instead of the turning rule (squeezing, at
        squeeze_speed). Obstacle field centres stay squeeze_margin (half a field) off the
        footprint at every width, so the field does too."""
        pts = p.points(True, self.vehicle)
        look, need, fx = self.p.lookahead, self.p.evade_free, self.vehicle.front_x
        arcs, bearings = 2.0 * np.sin(self.bearings) / look, self.bearings
        if abs(p.path_bearing) > self.bearings[-1] or self.p.evade_tightest > 0.0:
            # the path lies beyond the widest arc (the route leads back round what blocks the
            # way), or evade_tightest: the tightest turns the steering allows are candidates
            # too (ranked as the arcs are: with the path 40 degrees off and every arc to it
            # blocked, the tightest turn may still pass what blocks them)
            kmax = self.max_curvature
            if kmax > arcs[-1]:
                arcs = np.concatenate([arcs, [kmax, -kmax]])
                bearings = np.concatenate([bearings, [0.5 * math.pi, -0.5 * math.pi]])
        nb = len(arcs)
        curv = np.concatenate([arcs, np.zeros(len(self.crabs))])
        crab = np.concatenate([np.zeros(nb), self.crabs])
        heading = np.concatenate([bearings, self.crabs])
        hws = (self.half_width, self.narrow, self.narrow)
        wider = np.full(len(curv), need)
        squeeze = False
        for level, hw in enumerate(hws):
            squeeze = level == len(hws) - 1
            # squeezing: the turning rule (nothing beside the body within side_margin) would
            # close every gap narrower than the body plus twice that; the sides are swept
            # along each motion instead, so they keep squeeze_margin too
            body = None if squeeze else self.body
            free = np.concatenate([clearance(pts, curv[:nb], hw, fx, body),
                                   crab_clearance(pts, self.crabs, hw, fx, body)])  # fmt: skip
            if squeeze:
                free = np.minimum(
                    free, swept_side_clearance(pts, curv, crab, self.body, hw, fx, need)
                )
            if np.any(free >= need):
                break
            wider = free
        # progress: how near the end of each candidate's free stretch comes to the path's
        # look-ahead point (so it rounds an obstacle's end and comes back to the path)
        run = np.minimum(free, 2.0 * need)
        ex, ey = _arc_end(curv, crab, run)
        tx = p.path_distance * math.cos(p.path_bearing)
        ty = p.path_distance * math.sin(p.path_bearing)
        cost = np.hypot(ex - tx, ey - ty) / look + 0.3 * np.abs(heading - p.path_bearing)
        cost = cost + 0.15 * (crab != 0.0)
        cost = cost + 0.5 * (need - np.minimum(wider, need)) / need  # keep clear where it can
        side = np.sign(heading)
        if p.routed and self.avoid_side != 0:  # the route was replanned round the mark:
            self.side = self.avoid_side = 0  # it, not the side that failed, says where to go
        if self.side != 0:
            cost = cost + 0.35 * (side == -self.side)
        if self.avoid_side != 0:
            cost = cost + 0.6 * (side == self.avoid_side)
        cost = cost + 3.0 * (need - np.minimum(free, need)) / need + 10.0 * (free < need)
        k = int(np.argmin(cost))
        return float(curv[k]), float(crab[k]), squeeze

    def output(self, p: Perception) -> Command:
        k, crab, squeeze = self.best_bearing(p)
        turn = k if crab == 0.0 else crab
        if abs(turn) > 0.03:
            self.side = int(np.sign(turn))
        speed = self.p.squeeze_speed if squeeze else self.p.slow_speed
        return Command(speed, k, crab)

    def evaluate(self, p: Perception, inhibition: float = 0.0) -> State:
        st = super().evaluate(p, inhibition)
        if st.s == 0.0:
            self.side = 0
        return st


class BackOff(Behaviour):
    """The bumper reports a rigid contact, or a critical obstacle has kept the robot stopped
    for stall_time: back off backoff_distance (unless the rear map is blocked) along the way
    the robot came (``Perception.track``), ask for the contact to be marked critical in the
    map (``mark``), and make the evasion try the other side next time.

    No further back than the track reaches (backoff_track_only): beyond it lies ground the
    forward sensor never saw (at the start, a trunk behind the robot). And the body's sides
    stay clear as it reverses (backoff_sides): where the retrace's turn would swing a side
    into a critical field (``swept_side_clearance``, the footprint plus squeeze_margin), it
    backs straight; where that would too, the back-off ends. Backing off, the rear corner had
    swung over the holes and past the rocks beside it."""

    name = "back_off"

    def __init__(self, vehicle: Any, params: ControlParams | None = None, evade=None) -> None:
        super().__init__(vehicle, params)
        self.remaining = 0.0  # [m] still to back off
        self.evade = evade
        self.mark: tuple[float, float] | None = None  # world (x, y) to mark, once
        self.contacts = 0
        self.backoffs = 0
        self._stopped_since: float | None = None
        self._last_t: float | None = None
        self._was_rigid = False
        self._started = False  # the back-off's first cycle is over (its length capped)
        self._curvature = 0.0  # [1/m] this cycle's: the retrace's, or straight back
        self._arc: float | None = None  # [1/m] the reversing turn taken where both were blocked

    def observe(self, p: Perception, stopped_by_critical: bool) -> None:
        """Updates the trigger from the bumper and the stall timer (once per cycle)."""
        dt = 0.0 if self._last_t is None else p.t - self._last_t
        self._last_t = p.t
        if self.remaining > 0.0:
            self.remaining -= abs(p.speed) * dt
            if self.remaining <= 0.0:
                self.remaining = 0.0
        rigid = bool(p.bumper is not None and p.bumper.rigid)
        if rigid and not self._was_rigid:
            self.contacts += 1
            self.mark = tuple(p.bumper.point)
            self._trigger()
        self._was_rigid = rigid
        if stopped_by_critical and abs(p.speed) < 0.02 and self.remaining == 0.0:
            self._stopped_since = p.t if self._stopped_since is None else self._stopped_since
            if p.t - self._stopped_since >= self.p.stall_time:
                self._trigger()
        else:
            self._stopped_since = None

    def _trigger(self) -> None:
        if self.remaining == 0.0:
            self.backoffs += 1
        self.remaining = self.p.backoff_distance
        self._stopped_since = None
        self._started = False
        self._arc = None
        if self.evade is not None:
            self.evade.avoid_side = self.evade.side if self.evade.side != 0 else 1
            self.evade.side = -self.evade.avoid_side

    def stimulation(self, p: Perception) -> float:
        if self.remaining <= 0.0:
            return 0.0
        if not self._started:
            self._started = True
            if self.p.backoff_track_only > 0.0 and p.track is not None:
                self.remaining = min(self.remaining, _track_reach(p.track))
                if self.remaining <= 0.0:
                    self.remaining = 0.0
                    return 0.0
        if self._arc is not None:  # reversing on a turn: on while its sweep stays free
            if self.reverse_sweep(p, [self._arc], 0.3)[0] < 0.2:
                self.remaining = 0.0
                return 0.0
            return 1.0
        blocked = critical_behind(p, self.vehicle, 0.5 * self.vehicle.width, 0.3)
        if not blocked:
            self._curvature = self._retrace(p)
            if self.p.backoff_sides > 0.0:
                free = self.reverse_sweep(p, [self._curvature, 0.0], 0.3)
                blocked = not np.any(free >= 0.2)
                if free[0] < 0.2:
                    self._curvature = 0.0
        if blocked:
            arc = self._free_arc(p) if self.p.backoff_arcs > 0.0 else None
            if arc is None:
                self.remaining = 0.0
                return 0.0
            self._arc = self._curvature = arc[0]
            self.remaining = min(self.remaining, arc[1])
        return 1.0

    def _free_arc(self, p: Perception) -> tuple[float, float] | None:
        """(curvature [1/m], free [m]) of the tightest reversing turn free for
        backoff_arc_free, the one that swings the heading towards the path's point first
        (reversing turns the yaw against the curvature's sign), or None."""
        toward = -1.0 if p.path_bearing >= 0.0 else 1.0
        ks = np.array([toward, -toward]) * self.max_curvature
        free = self.reverse_sweep(p, ks, self.p.backoff_distance)
        for k, d in zip(ks, free, strict=True):
            if d >= self.p.backoff_arc_free:
                return float(k), float(d)
        return None

    def output(self, p: Perception) -> Command:
        return Command(-self.p.reverse_speed, self._curvature)

    def _retrace(self, p: Perception) -> float:
        """[1/m] the curvature that backs along the way the robot came: pure pursuit of the
        track point retrace_lookahead behind (the ground the body has just crossed, which the
        forward-looking sensor may never have seen beside it), straight without a track."""
        look = self.p.retrace_lookahead
        if look <= 0.0 or p.track is None or len(p.track) == 0:
            return 0.0
        w = np.asarray(p.track, dtype=float).reshape(-1, 2)
        behind = w[w[:, 0] < 0.0]
        if len(behind) == 0:
            return 0.0
        d = np.hypot(behind[:, 0], behind[:, 1])
        far = np.nonzero(d >= look)[0]
        x, y = behind[far[-1]] if len(far) else behind[int(np.argmax(d))]
        k = 2.0 * y / max(x * x + y * y, 1e-6)
        return clamp(k, -self.p.retrace_max_curvature, self.p.retrace_max_curvature)


class TurnAround(Behaviour):
    """The path's look-ahead point lies behind (more than turn_behind_deg off the heading, the
    route replanned the other way round what blocks it) and the tightest forward turn towards
    it is blocked within turn_blocked [m] (the turning rule beside the body included): reverse
    at reverse_speed on the tightest turn the other way, which swings the heading towards the
    point, as a driver's three-point turn, until the point lies within turn_done_deg of ahead
    with that forward turn free for turn_blocked, turn_reverse [m] are reversed, or a critical
    obstacle stands within 0.4 m behind or the body's sides would sweep into one
    (``swept_side_clearance`` reversing). Without it the evasion, active before the obstacles
    ahead, picked a new forward arc every cycle and drove the robot on away from the route
    (held-out courses 9005, 10008, 12006).

    A K-turn with turn_legs > 1: a reverse leg stopped by what stands behind hands over to a
    forward leg on the tightest turn towards the point (which turns the heading the same way)
    if that turn is free for turn_leg_free, and a forward leg stopped within 0.2 m (STOP_FREE)
    to a reverse leg again, up to turn_legs legs; a forward leg of FORWARD_LEG ends the turn,
    and so does a back-off. Reversing alone, the evasion drove the forward legs and chose the
    arc that was free for evade_free, away from the point: the robot rocked between two
    branches 2.5 m apart (47006)."""

    name = "turn_around"
    REAR_GAP = 0.4  # [m] a critical obstacle this close behind the footprint ends the turn
    START_FREE = 1.0  # [m] the reversing turn's body sweep must be free this far to start
    STOP_FREE = 0.2  # [m] and ends the turn once free less than this
    FORWARD_LEG = 2.0  # [m] a K-turn's forward leg this long ends the turn

    def __init__(self, vehicle: Any, params: ControlParams | None = None) -> None:
        super().__init__(vehicle, params)
        self.active = False
        self.side = 0  # +1: the point lies to the left
        self.reversed = 0.0  # [m] in this turn
        self.forward = False  # on a forward leg of a K-turn (turn_legs > 1)
        self.legs = 0  # legs driven in this turn
        self.leg = 0.0  # [m] driven in this leg
        self.turns = 0
        self._last_t: float | None = None

    def _rear_blocked(self, p: Perception) -> bool:
        return critical_behind(p, self.vehicle, self.narrow, self.REAR_GAP)

    def _forward_free(self, p: Perception, side: int) -> float:
        """[m] the tightest forward turn to the side runs before a critical field (the
        turning rule beside the body included)."""
        return clearance(p.points(True, self.vehicle), side * self.max_curvature, self.narrow,
                         self.vehicle.front_x, self.body)  # fmt: skip

    def _reverse_free(self, p: Perception, side: int) -> float:
        """[m] the reversing turn runs before the body's sides sweep into a critical field
        (counter-phase steering swings the front out as the rear turns in)."""
        return float(self.reverse_sweep(p, [-side * self.max_curvature], self.START_FREE)[0])

    def observe(self, p: Perception) -> None:
        """Starts and ends the turn (once per cycle, before ``evaluate``)."""
        dt = 0.0 if self._last_t is None else max(p.t - self._last_t, 0.0)
        self._last_t = p.t
        b = p.path_bearing
        if self.active:
            self.reversed += max(-p.speed, 0.0) * dt
            self.leg += abs(p.speed) * dt
            # done once the point lies within turn_done_deg and the tightest forward turn
            # towards it is free for turn_blocked: with that turn still blocked the evasion
            # turned the other way, the point fell behind again, and the robot rocked to and
            # fro in place (held-out 18009: 60 s creeping before a ditch's end)
            ahead = self._forward_free(p, self.side)
            done = abs(b) < math.radians(self.p.turn_done_deg) and ahead >= self.p.turn_blocked
            if done or self.reversed >= self.p.turn_reverse:
                self.active = False
            elif self.forward:  # a K-turn's forward leg: on until its turn is blocked
                if self.leg >= self.FORWARD_LEG:
                    self.active = False
                elif ahead < self.STOP_FREE:
                    self._next_leg(p, ahead, reverse=True)
            elif self._rear_blocked(p) or self._reverse_free(p, self.side) < self.STOP_FREE:
                self._next_leg(p, ahead, reverse=False)
            return
        if abs(b) < math.radians(self.p.turn_behind_deg) or p.speed > self.p.turn_max_speed:
            return
        side = 1 if b > 0.0 else -1
        if self._forward_free(p, side) >= self.p.turn_blocked or self._rear_blocked(p):
            return
        if self._reverse_free(p, side) >= self.START_FREE:
            self.active, self.side, self.reversed = True, side, 0.0
            self.forward, self.legs, self.leg = False, 1, 0.0
            self.turns += 1

    def _next_leg(self, p: Perception, ahead: float, reverse: bool) -> None:
        """The leg is blocked: the next one of the K-turn if turn_legs allows it and it has
        room (forward: the tightest turn towards the point free for turn_leg_free; reverse: as
        a turn-around starts), else the turn ends."""
        if self.legs >= self.p.turn_legs:
            room = False
        elif reverse:
            room = not self._rear_blocked(p) and self._reverse_free(p, self.side) >= self.START_FREE
        else:
            room = ahead >= self.p.turn_leg_free
        if room:
            self.forward, self.leg = not reverse, 0.0
            self.legs += 1
        else:
            self.active = False

    def stimulation(self, p: Perception) -> float:
        return 1.0 if self.active else 0.0

    def output(self, p: Perception) -> Command:
        if self.forward:
            return Command(self.p.reverse_speed, self.side * self.max_curvature)
        # reversing, the yaw turns opposite to the curvature's sign
        return Command(-self.p.reverse_speed, -self.side * self.max_curvature)


def weighted_fusion(states: list[State]) -> tuple[float, Command]:
    """Activity-weighted average of the outputs; activity: the largest input activity."""
    w = sum(s.a for s in states)
    if w <= 0.0:
        return 0.0, Command()
    return max(s.a for s in states), Command(
        sum(s.a * s.u.speed for s in states) / w,
        sum(s.a * s.u.curvature for s in states) / w,
        sum(s.a * s.u.crab for s in states) / w,
    )


def maximum_fusion(states: list[State]) -> tuple[float, Command]:
    """The output of the most active behaviour."""
    best = max(states, key=lambda s: s.a, default=None)
    return (0.0, Command()) if best is None or best.a <= 0.0 else (best.a, best.u)


def min_speed_fusion(states: list[State], v_max: float) -> float:
    """[m/s] the allowed speed: each limit behaviour allows v_max - a (v_max - v); the smallest
    allowed speed wins (safety first)."""
    allowed = [v_max - s.a * (v_max - s.u.speed) for s in states if s.a > 0.0]
    return min(allowed, default=v_max)

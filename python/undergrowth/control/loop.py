"""The closed loop: world -> sensor -> perception (Pipeline) -> virtual sensors -> behaviours ->
vehicle, once per vertical scan (the panned LMS291, 75 scans/s) or per frame (spinning LiDARs).

    res = undergrowth.control.drive("forest_trail", cfg, sensor="ravon_lms291_pan")
    res.summary()   # time, mean speed, creep time, contacts, back-offs, collisions, reached

A collision is the footprint overlapping a critical truth cell (``ug.CRITICAL_OBSTACLES``:
trunks, rocks higher than the robot, low branches, ditches, steps) of the simulator's truth
map at 0.1 m.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from undergrowth.config import Config
from undergrowth.control.behaviours import Perception, Swept, Track, fence_points
from undergrowth.control.network import Network
from undergrowth.control.perception import make_perception
from undergrowth.control.vehicle import (
    ControlParams,
    Vehicle,
    VehicleState,
    clamp,
    control_config,
)

__all__ = ["DriveResult", "PathSensor", "Router", "drive"]

log = logging.getLogger("undergrowth.control")


@dataclass
class DriveResult:
    """A closed-loop drive. Arrays per control cycle: t [s], path (x, y [m]), yaw [rad],
    speed [m/s], mode (the network's); events: (t, kind, x, y) for contact, back_off,
    collision, mark."""

    scenario: str
    system: str
    sensor: str
    reached: bool = False
    t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    path: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    yaw: np.ndarray = field(default_factory=lambda: np.zeros(0))
    speed: np.ndarray = field(default_factory=lambda: np.zeros(0))
    mode: list[str] = field(default_factory=list)
    events: list[tuple[float, str, float, float]] = field(default_factory=list)
    contacts: int = 0
    back_offs: int = 0
    collisions: int = 0
    stuck: str = ""  # why the drive ended early ("" if it reached the goal or timed out)
    wall_s: float = 0.0
    goal: tuple[float, float] = (math.nan, math.nan)

    @property
    def time(self) -> float:
        return float(self.t[-1]) if len(self.t) else 0.0

    @property
    def distance(self) -> float:
        return float(np.sum(np.hypot(*np.diff(self.path, axis=0).T))) if len(self.path) > 1 else 0.0

    def time_in(self, mode: str) -> float:
        if len(self.t) < 2:
            return 0.0
        dt = np.diff(self.t, prepend=self.t[0])
        return float(dt[np.array(self.mode) == mode].sum())

    @property
    def success(self) -> bool:
        """Reached the goal without a collision."""
        return self.reached and self.collisions == 0

    def summary(self) -> dict[str, Any]:
        return {
            "scenario": self.scenario,
            "system": self.system,
            "sensor": self.sensor,
            "reached": self.reached,
            "success": self.success,
            "time_s": round(self.time, 2),
            "distance_m": round(self.distance, 2),
            "mean_speed_mps": round(self.distance / self.time, 3) if self.time > 0 else 0.0,
            "creep_time_s": round(self.time_in("creep"), 2),
            "tactile_contacts": self.contacts,
            "back_offs": self.back_offs,
            "collisions": self.collisions,
            "ended": self.stuck or ("reached" if self.reached else "timeout"),
            "wall_time_s": round(self.wall_s, 1),
        }


class PathSensor:
    """The path ahead: the look-ahead point of a polyline (the trail, else start -> goal) in
    the vehicle frame; progress only moves forward."""

    def __init__(self, waypoints: np.ndarray, lookahead: float) -> None:
        w = np.asarray(waypoints, dtype=float).reshape(-1, 2)
        seg = np.diff(w, axis=0)
        self.w, self.seg, self.len = w, seg, np.hypot(seg[:, 0], seg[:, 1])
        self.cum = np.concatenate([[0.0], np.cumsum(self.len)])
        self.lookahead, self.s = float(lookahead), 0.0

    @property
    def length(self) -> float:
        return float(self.cum[-1])

    def point(self, s: float) -> np.ndarray:
        s = clamp(s, 0.0, self.length)
        k = min(int(np.searchsorted(self.cum, s, side="right")) - 1, len(self.len) - 1)
        f = (s - self.cum[k]) / max(self.len[k], 1e-9)
        return self.w[k] + f * self.seg[k]

    def project(self, xy: np.ndarray) -> float:
        """Arc length of the point nearest xy on the stretch of the polyline from 1 m behind
        the last progress to 6 m ahead of it (a trail that passes near itself does not jump).
        Each segment's foot is clamped to that stretch, not dropped when it falls outside:
        after a detour wide of the trail the nearest point lies beyond the stretch, and the
        progress must still move on (its far end), else it stays behind for good."""
        a, n = self.w[:-1], np.maximum(self.len, 1e-9)
        lo = np.clip((self.s - 1.0 - self.cum[:-1]) / n, 0.0, 1.0)
        hi = np.clip((self.s + 6.0 - self.cum[:-1]) / n, 0.0, 1.0)
        t = np.einsum("ij,ij->i", xy - a, self.seg) / n**2
        t = np.minimum(np.maximum(t, lo), hi)
        d = np.hypot(*(a + t[:, None] * self.seg - xy).T)
        d = np.where(hi > lo, d, np.inf)  # segments wholly outside the stretch
        k = int(np.argmin(d))
        if np.isfinite(d[k]):
            self.s = max(self.s, float(self.cum[k] + t[k] * self.len[k]))
        return self.s

    def read(self, x: float, y: float, yaw: float) -> tuple[float, float, float]:
        """(bearing [rad], distance [m]) of the look-ahead point and the goal's distance."""
        s = self.project(np.array([x, y]))
        target = self.point(s + self.lookahead)
        dx, dy = target[0] - x, target[1] - y
        bearing = (math.atan2(dy, dx) - yaw + math.pi) % (2 * math.pi) - math.pi
        goal = self.w[-1]
        return bearing, max(math.hypot(dx, dy), 0.5), math.hypot(goal[0] - x, goal[1] - y)


class Router:
    """The navigation layer: every replan_period [s] a route (``planner.plan``) from the robot
    to the trail point route_horizon [m] ahead over the perception's ``route_cells()``,
    keeping route_clearance off the critical ones; reads like a PathSensor (bearing, distance
    of the route's look-ahead point). Without a route that reaches the target (boxed in, or
    the way ahead closed by critical cells, which in bushes may be false), the trail's: the
    behaviours then feel their way along it. fence: (x0, x1, y0, y1) [m] of the operating
    area (a geofence; the simulator's terrain): the route stays inside."""

    def __init__(self, params: ControlParams, trail: PathSensor,
                 fence: tuple[float, float, float, float] | None = None) -> None:  # fmt: skip
        self.p, self.trail, self.fence = params, trail, fence
        self.route: PathSensor | None = None
        self.last = -math.inf
        self.failures: list[tuple[float, float]] = []

    def note_failure(self, x: float, y: float) -> None:
        """A back-off began with the robot's front at world (x, y): the way there failed.
        A second failure within fail_radius of an earlier one makes the route pay fail_cost
        more per metre near it (``_failure_cost``), and the route is replanned at once."""
        self.failures.append((float(x), float(y)))
        self.last = -math.inf

    def replan(self, perception: Any, x: float, y: float, yaw: float | None = None) -> None:
        from undergrowth.control.planner import Grid, distance_to_polyline, plan

        p = self.p
        target = self.trail.point(self.trail.s + p.route_horizon)
        half = p.route_horizon + 5.0
        critical, tactile = perception.route_cells()
        grid = Grid.from_points(critical, (x, y), half, p.route_resolution, tactile, self.fence)
        off = distance_to_polyline(grid, self.trail.w) - p.route_corridor
        extra = p.off_trail_cost * np.clip(off / max(p.route_corridor, 1e-3), 0.0, 1.0)
        if self.route is not None and p.route_keep > 0.0:
            # hysteresis: the way already taken costs less, so two ways of about the same cost
            # round an obstacle do not take turns (the robot stopped and backed off between them)
            extra = extra - p.route_keep * _near_cells(grid, self.route.w)
        if yaw is not None and p.route_turn_cost > 0.0 and p.route_turn_radius > 0.0:
            # a way that leaves backwards or sideways asks the vehicle to turn: it pays for it
            extra = extra + p.route_turn_cost * _turn_weight(grid, x, y, yaw, p.route_turn_radius)
        if p.route_slow_cost > 0.0 and hasattr(perception, "slow_cells"):
            # through grass at slow speed (and past what it hides): round it where that is short
            extra = extra + p.route_slow_cost * grid.mask(perception.slow_cells())
        if self.failures and p.fail_cost > 0.0 and p.fail_radius > 0.0:
            # where the robot got stuck more than once: the route tries another way
            extra = extra + p.fail_cost * _failure_cost(grid, self.failures, p.fail_radius)
        way = plan(grid, (x, y), (float(target[0]), float(target[1])), p.route_clearance,
                   tactile_cost=p.route_tactile_cost, extra=extra, comfort=p.route_comfort,
                   squeeze_cost=p.route_squeeze_cost)  # fmt: skip
        reach = p.route_clearance + 2.0 * p.route_resolution
        if way is None or len(way) < 2 or np.hypot(*(way[-1] - target)) > reach:
            self.route = None  # no way to the target: the behaviours feel it out
            return
        way[0] = (x, y)
        self.route = PathSensor(way, p.lookahead)

    def read(self, perception: Any, st: Any, t: float) -> tuple[float, float]:
        if t - self.last >= self.p.replan_period:
            self.replan(perception, st.x, st.y, st.yaw)
            self.last = t
        sensor = self.route if self.route is not None else self.trail
        bearing, dist, _ = sensor.read(st.x, st.y, st.yaw)
        return bearing, dist


def _failure_cost(grid: Any, failures: list[tuple[float, float]], radius: float) -> np.ndarray:
    """Per cell of the grid: the sum of max(0, 1 - d / radius) over the failures (world
    (x, y), in the order they happened) that lie within radius [m] of an earlier one, d the
    distance of the cell's centre to that failure. A first failure at a place adds nothing:
    its contact, marked critical, is what the route goes round; the same place again means
    that was not enough."""
    cx, cy = grid.axes()
    out = np.zeros(grid.critical.shape)
    f = np.asarray(failures, dtype=float).reshape(-1, 2)
    for i in range(1, len(f)):
        fx, fy = f[i]
        if np.min(np.hypot(f[:i, 0] - fx, f[:i, 1] - fy)) > radius:
            continue
        out += np.clip(1.0 - np.hypot(cx[None, :] - fx, cy[:, None] - fy) / radius, 0.0, 1.0)
    return out


def _turn_weight(grid: Any, x: float, y: float, yaw: float, radius: float) -> np.ndarray:
    """Per cell of the grid within radius [m] of world (x, y): (1 - cos a) / 2, a the angle
    between the heading yaw [rad] and the way to the cell's centre (0 ahead, 0.5 beside, 1
    behind); 0.0 farther away."""
    cx, cy = grid.axes()
    dx, dy = cx - x, cy - y
    d = np.hypot(dx[None, :], dy[:, None])
    along = (math.cos(yaw) * dx[None, :] + math.sin(yaw) * dy[:, None]) / np.maximum(d, 1e-9)
    return np.where(d <= radius, 0.5 * (1.0 - along), 0.0)


def _near_cells(grid: Any, way: np.ndarray) -> np.ndarray:
    """1.0 on the grid's cells a route (world points) runs through and on their 8 neighbours,
    else 0.0."""
    from undergrowth.control.planner import distance_cells

    return (distance_cells(grid.mask(way), 2) < 1.5).astype(float)


class _Collisions:
    """Footprint against the critical cells of the truth map."""

    def __init__(self, world: Any, vehicle: Any) -> None:
        from undergrowth import CRITICAL_OBSTACLES

        self.truth = world.truth_map(resolution=0.1)
        self.critical = np.isin(self.truth.layers["obstacle"], [int(o) for o in CRITICAL_OBSTACLES])
        xs = np.arange(vehicle.front_x - vehicle.length, vehicle.front_x + 1e-9, 0.1)
        ys = np.linspace(-0.5 * vehicle.width, 0.5 * vehicle.width, 15)
        gx, gy = np.meshgrid(xs, ys)
        self.local = np.column_stack([gx.ravel(), gy.ravel()])

    def hit(self, x: float, y: float, yaw: float) -> bool:
        c, s = math.cos(yaw), math.sin(yaw)
        px = x + c * self.local[:, 0] - s * self.local[:, 1]
        py = y + s * self.local[:, 0] + c * self.local[:, 1]
        row, col = self.truth.index(px, py)
        inside = row >= 0
        return bool(np.any(self.critical[row[inside], col[inside]]))


def _world(scenario: Any, config: Config | None, seed: int):
    from undergrowth import sim

    if hasattr(scenario, "scan") and hasattr(scenario, "truth_map"):
        return scenario
    return sim.load_scenario(scenario, seed=seed, config=config)


def drive(
    scenario: Any,
    config: Config | None = None,
    sensor: str = "ravon_lms291_pan",
    max_time: float = 300.0,
    system: str = "ours",
    seed: int = 0,
    params: ControlParams | None = None,
    checkpoints: list[float] | None = None,
    on_checkpoint: Callable[[int, Any, np.ndarray], None] | None = None,
    stall_after: float = 45.0,
) -> DriveResult:
    """Drives the scenario (a name, YAML path, mapping or ``sim.World``) from its start to its
    goal along its trail, closed loop, until reached or max_time [s] of simulated time.

    system: "ours" (ug.Pipeline), "naive" or "ground_only" (baselines, same behaviours).
    checkpoints: distances along the path [m] at which on_checkpoint(k, perception, pose) is
    called (the demo draws the map there). stall_after [s]: the drive ends ("stalled") when
    the robot has not come 0.5 m further along the path for this long."""
    from undergrowth import sim
    from undergrowth.sim.contact import Bumper

    wall = time.perf_counter()
    world = _world(scenario, config, seed)
    p = params if params is not None else ControlParams()
    cfg = control_config(config if config is not None else world.config, p)
    s = sim.sensor(sensor)
    perception = make_perception(system, cfg, world)
    network = Network(cfg.vehicle, p)
    vehicle = Vehicle(cfg, p)
    start = world.start
    yaw0 = math.atan2(start[1, 0], start[0, 0])
    vehicle.state = VehicleState(float(start[0, 3]), float(start[1, 3]), yaw0)
    goal = world.goal if world.goal is not None else world.path[-1]
    waypoints = world.path if world.path is not None else np.array([start[:2, 3], goal])
    waypoints = (
        np.vstack([waypoints, goal]) if np.hypot(*(waypoints[-1] - goal)) > 0.1 else waypoints
    )
    path = PathSensor(waypoints, p.lookahead)
    fence = tuple(world.extent) if hasattr(world, "extent") else None
    router = Router(p, path, fence) if p.replan_period > 0.0 else None
    bumper = Bumper(world, p.bumper_travel, p.bumper_threshold)
    collide = _Collisions(world, cfg.vehicle)
    res = DriveResult(world.name, system, s.name, goal=(float(goal[0]), float(goal[1])))
    ts, xy, yaws, speeds = [], [], [], []
    pending = sorted(checkpoints or [])
    in_collision = False
    track = Track()
    swept = Swept(length=p.swept_length) if p.swept_length > 0.0 else None
    best_s, best_t = 0.0, 0.0
    dt = s.period
    pose = world.vehicle_pose(vehicle.state.x, vehicle.state.y, math.degrees(yaw0))
    for k in range(int(max_time / dt) + 1):
        t = k * dt
        st = vehicle.state
        mount = world.sensor_pose(pose)
        scan = world.scan(s, mount, t)
        column = np.zeros(len(scan.points), np.int32) if s.panned else scan.column
        perception.update(scan, pose, mount, column, t)
        reading = bumper.query(pose)
        bearing, dist, to_goal = path.read(st.x, st.y, st.yaw)
        if router is not None:
            bearing, dist = router.read(perception, st, t)
        routed = router is not None and router.route is not None
        track.update(st.x, st.y, st.u)
        if swept is not None and not reading.rigid:
            swept.update(st.x, st.y, st.yaw, st.u)
        border = (
            None if fence is None or not p.geofence else fence_points(fence, st.x, st.y, st.yaw)
        )
        per = Perception(perception.sensors, reading, bearing, dist, to_goal, st.u,
                         vehicle.curvature(), t, vehicle.crab(), routed, border,
                         track.local(st.x, st.y, st.yaw),
                         None if swept is None else swept.local(st.x, st.y, st.yaw))  # fmt: skip
        backs = network.back.backoffs
        decision = network.step(per)
        if router is not None and network.back.backoffs > backs:
            front = cfg.vehicle.front_x
            router.note_failure(st.x + front * math.cos(st.yaw), st.y + front * math.sin(st.yaw))
        ts.append(t), xy.append((st.x, st.y)), yaws.append(st.yaw), speeds.append(st.u)
        res.mode.append(decision.mode)
        if decision.mark is not None and np.all(np.isfinite(decision.mark)):
            perception.mark_critical(decision.mark[0], decision.mark[1], p.mark_radius, t)
            if router is not None:
                router.last = -math.inf  # replan round the mark at once
            res.events.append((t, "contact", *decision.mark))
        if pending and path.s >= pending[0] and on_checkpoint is not None:
            on_checkpoint(len(checkpoints or []) - len(pending), perception, pose)
            pending.pop(0)
        if decision.mode == "done" or to_goal <= p.goal_tolerance:
            res.reached = True
            break
        if path.s > best_s + 0.5:
            best_s, best_t = path.s, t
        elif t - best_t > stall_after:
            res.stuck = "stalled"
            break
        vehicle.command(decision.command.speed, decision.command.curvature, decision.command.crab)
        if reading.rigid:
            vehicle.emergency_stop()
        nxt = vehicle.advance(dt)
        if reading.deflection >= bumper.travel - 1e-9 and nxt.u > 0.0:
            nxt = VehicleState(st.x, st.y, st.yaw, 0.0, nxt.df, nxt.dr)  # pressed to the stop
        try:
            new_pose = world.vehicle_pose(nxt.x, nxt.y, math.degrees(nxt.yaw))
        except ValueError:
            res.stuck = "left the terrain"
            break
        if not vehicle.slope_ok(new_pose, nxt.u >= 0.0):
            nxt = VehicleState(st.x, st.y, st.yaw, 0.0, nxt.df, nxt.dr)
            new_pose = pose
        vehicle.state, pose = nxt, new_pose
        hit = collide.hit(nxt.x, nxt.y, nxt.yaw)
        if hit and not in_collision:
            res.collisions += 1
            res.events.append((t, "collision", nxt.x, nxt.y))
        in_collision = hit
    if pending and on_checkpoint is not None:  # the last checkpoint: the end of the run
        for _ in list(pending):
            on_checkpoint(len(checkpoints or []) - len(pending), perception, pose)
            pending.pop(0)
    res.t, res.path = np.array(ts), np.array(xy).reshape(-1, 2)
    res.yaw, res.speed = np.array(yaws), np.array(speeds)
    res.contacts, res.back_offs = network.back.contacts, network.back.backoffs
    res.wall_s = time.perf_counter() - wall
    log.info("drive %s (%s): %s", world.name, system, res.summary())
    return res

"""RAVON's drive (paper Sec. III): four-wheel drive with independent front and rear steering.

Kinematics of the equivalent bicycle, rigid body, no slip. The reference point is the vehicle
frame's origin, midway between the front wheels; the rear axle lies ``wheelbase`` behind it.
Both axles share the longitudinal speed ``u`` [m/s] (vehicle x); the front axle moves at the
front steering angle df, the rear at dr, so

    lateral speed at the front axle   v_y = u tan(df)
    yaw rate                          w   = u (tan(df) - tan(dr)) / L
    turning radius (to the ICR)       R   = L / (tan(df) - tan(dr))

Normal (double-Ackermann) steering turns both axles opposite ways (dr = -df: the smallest
radius, the rear wheels on the front wheels' track); parallel (crab) steering turns them the
same way (dr = df): the robot moves sideways at angle df without turning. A command is a
curvature k [1/m] (yaw per metre driven along x) and a crab angle b [rad]:

    tan(df) = tan(b) + k L / 2,   tan(dr) = tan(b) - k L / 2.

Speed, size and slope limits come from ``ug.Config``'s vehicle section; acceleration and
steering limits, which the configuration does not hold, from :class:`ControlParams`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from undergrowth.config import Config

__all__ = [
    "ControlParams",
    "Vehicle",
    "VehicleState",
    "control_config",
    "tightest_curvature",
    "wheelbase",
]


def clamp(x: float, lo: float, hi: float) -> float:
    """float(np.clip(x, lo, hi)) for one number (NaN stays NaN), without numpy's overhead: the
    behaviours clamp a few dozen numbers per scan."""
    return float(min(max(x, lo), hi))


@dataclass
class ControlParams:
    """Parameters of the drive and the behaviours that ``ug.Config`` does not hold (every
    size, speed and slope limit of the robot comes from ``Config.vehicle``)."""

    max_accel: float = 1.0  # [m/s^2] speeding up
    max_decel: float = 2.0  # [m/s^2] ordinary braking
    emergency_decel: float = 8.0  # [m/s^2] the bumper's safety stop (paper Sec. III)
    max_steer_deg: float = 35.0  # [deg] largest wheel angle, front and rear
    steer_rate_deg: float = 90.0  # [deg/s] how fast a wheel turns
    # behaviours
    slow_speed: float = 1.0  # [m/s] near obstacles rated < 0.5 (traversable at reduced speed)
    slow_distance: float = 4.0  # [m] obstacles this close to the footprint slow the robot
    creep_distance: float = 0.7  # [m] tactile obstacles (rating >= 0.5) this close: creep
    # [m/s^2] creeping up to a tactile obstacle: at most the speed from which this braking
    # reaches vehicle.creep_speed where the bumper meets it (creeping all of creep_distance at
    # 0.05 m/s took 12 s per obstacle, most of a drive through tactile grass)
    creep_decel: float = 0.5
    probe_speed: float = 0.3  # [m/s] pushing on while the bumper meets only yielding vegetation
    evade_distance: float = 6.0  # [m] critical obstacles this close in the corridor: evade
    evade_free: float = 2.5  # [m] an arc free this far is a way out
    # 1: the tightest turns the steering allows are evasion candidates whatever the path's
    # bearing (EvadeCritical.best_bearing); 0: only where the path lies beyond the widest arc
    # (50 degrees at the look-ahead), so with the path 40-60 degrees off and those arcs
    # blocked the robot squeezed towards what blocked them, stopped and backed off
    evade_tightest: float = 1.0
    stop_margin: float = 0.35  # [m] stop this far before a critical obstacle (plus braking)
    corridor_margin: float = 0.2  # [m] lateral margin of the swept corridor on each side
    side_margin: float = 0.25  # [m] no turning towards a critical obstacle this close beside
    # [m] the evasion's narrower widths (EvadeCritical.best_bearing), the last of them
    # squeezing at squeeze_speed: the centre of an obstacle field (0.2 m) at least this far
    # beyond the footprint's edge, so the field stays outside it, along the sides too while
    # squeezing (-0.2, accepting fields a field deep inside, let true branch tips touch;
    # docs/control.md measures both)
    squeeze_margin: float = 0.1
    squeeze_speed: float = 0.8  # [m/s] through such a gap (not creeping: a slow pass lets
    # the map pile up false critical fields in bushes, see docs/control.md)
    lookahead: float = 3.0  # [m] pure-pursuit look-ahead along the path
    goal_tolerance: float = 1.5  # [m] goal reached within this distance
    reverse_speed: float = 0.4  # [m/s] backing off
    backoff_distance: float = 2.5  # [m] how far to back off after a contact or a stall
    # [m] backing off follows the way the robot came, aiming at the track point this far
    # behind (0: straight back), turning at most retrace_max_curvature [1/m]: straight back
    # after a turn swung the rear onto ground the forward sensor had never seen
    retrace_lookahead: float = 1.5
    retrace_max_curvature: float = 0.6
    # 1: backing off, the body's sides may not sweep into a critical field (the retrace, else
    # straight back, else the back-off ends; ``swept_side_clearance``); 0: the rear gap only
    backoff_sides: float = 1.0
    # 1: where straight back and the retrace are blocked, the back-off reverses on the
    # tightest turn either way whose body sweep (``swept_side_clearance``) is free for
    # backoff_arc_free [m], the one that swings the heading towards the path first; 0: the
    # back-off ends. Without it a robot stopped with a critical field 0.3 m behind its rear
    # stood still until the drive stalled, though a reversing turn was free (45007, 45009)
    backoff_arcs: float = 1.0
    backoff_arc_free: float = 0.5
    # 1: a back-off reverses no further than the track (``Perception.track``) reaches: the
    # ground driven over; 0: backoff_distance whatever
    backoff_track_only: float = 1.0
    # [m] forward driving remembered as driven over (behaviours.Swept): tactile obstacles in
    # fields the footprint covered are not crept up to again (after a back-off, a loop); 0: off
    swept_length: float = 30.0
    # the turn-around (behaviours.TurnAround): the path's look-ahead point more than
    # turn_behind_deg off the heading, the tightest forward turn towards it blocked within
    # turn_blocked [m], at most turn_max_speed [m/s]: reverse on the tightest turn the other way
    # until the point lies within turn_done_deg with that forward turn free for turn_blocked,
    # or turn_reverse [m] are reversed
    # turn_legs: a reverse leg that is blocked hands over to a forward leg on the tightest turn
    # towards the point (free at least turn_leg_free [m]), and that one, blocked, to a reverse
    # leg again: a K-turn of at most turn_legs legs (1: reversing alone)
    turn_behind_deg: float = 120.0
    turn_blocked: float = 1.5
    turn_max_speed: float = 1.2
    turn_done_deg: float = 90.0
    turn_reverse: float = 3.0
    turn_legs: int = 6
    turn_leg_free: float = 0.3
    stall_time: float = 2.0  # [s] stopped this long by a critical obstacle: back off
    # route (navigation layer above the behaviours, python/undergrowth/control/planner.py)
    # [s] between routes over the map's critical cells; 0: no route, the behaviours follow
    # the trail alone (the paper's reactive layer; docs/control.md measures both)
    replan_period: float = 1.0
    route_horizon: float = 15.0  # [m] the route leads to the trail point this far ahead
    route_clearance: float = 0.9  # [m] the route's centre line keeps this far off critical cells
    # [m] closer than this to a critical cell the route costs route_squeeze_cost more per
    # metre: the evasion's corridor (half width + corridor_margin, 0.9 m, on field centres)
    # calls a gap blocked that the route's 0.9 m still passes, and the two fought (the route
    # led into the gap, the evasion turned away, stopped and backed off: docs/control.md)
    route_comfort: float = 1.2
    route_squeeze_cost: float = 10.0
    # [per m] less on the cells of the route taken (and beside it): two ways of about the same
    # cost round an obstacle took turns each replan, the robot stopping and backing off between
    route_keep: float = 0.5
    # [per m] more on the cells within fail_radius [m] of where a back-off began (the robot's
    # front then), falling linearly to 0 at the edge, for each back-off there after the first
    # (``loop.Router.note_failure``): the route took the robot back to the same stuck place,
    # where the mark alone did not say the way was closed (a gap the turn could not make)
    fail_cost: float = 8.0
    fail_radius: float = 1.5
    # [per m] more, times (1 - cos a) / 2, on the cells within route_turn_radius [m] of the
    # robot, a their bearing off its heading (``loop._turn_weight``): the grid route knows no
    # heading, and where two ways round an obstacle cost about the same it flipped to the one
    # behind the robot, which the vehicle could reach only by turning round. Off: at 3 the
    # truth map's drives gained 3 of 100 fresh courses, ours lost 7 (docs/control.md,
    # nineteenth part)
    route_turn_cost: float = 0.0
    route_turn_radius: float = 2.0
    # [per m] more on the cells that hold an obstacle rated below 0.5 (``slow_cells``: grass,
    # which the robot crosses at slow_speed, and which hides rocks and steps). Off: at 1,
    # ours scored 35 against 37 on 50 fresh courses (docs/control.md, twentieth part)
    route_slow_cost: float = 0.0
    # [per m] more within route_clearance of a field to test with the bumper (rating >= 0.5,
    # not critical): a test is slow, so the route goes round where there is room
    route_tactile_cost: float = 8.0
    # the operating area's border (the simulator's terrain) as a virtual critical wall the
    # behaviours read (``behaviours.fence_points``): evasions and back-offs drove robots off
    # the terrain, the baselines' most of all; False: only the route keeps inside
    geofence: bool = True
    route_resolution: float = 0.2  # [m] cells of the route's grid (the map's: 0.4 m cells
    # round the clearance up by up to a cell, which closed the forest trail's bush squeeze)
    route_corridor: float = 2.0  # [m] from the trail, free; beyond it the cost grows
    off_trail_cost: float = 2.0  # [per m] extra, reached route_corridor beyond the corridor
    # the behaviours' virtual sensors: Config.sensors refined for control (``control_config``)
    # [m] lane width of the front lanes and cell length of the side maps (the map's fields;
    # the default 0.6 m lanes place a field 0.89 m beside the centre line at 0.6 m, in the
    # corridor: the robot stopped before branches it would pass); 0 keeps Config.sensors
    sensor_cell: float = 0.2
    # [deg] front polar sectors; 0 keeps Config.sensors' 10 deg (0.26 m wide at 3 m). 2.5 deg
    # stalled the forest trail before its bush squeeze: each finer sector reports its own
    # nearest field, so the fringes behind the nearest ones close the way (docs/control.md)
    sensor_sector_deg: float = 0.0
    # bumper (python/undergrowth/sim/contact.py)
    bumper_travel: float = 0.10  # [m] spring travel of the bumper ahead of the footprint
    bumper_threshold: float = 0.04  # [m] deflection that reports a rigid contact
    mark_radius: float = 0.35  # [m] disc marked critical where the bumper met a rigid object


def control_config(config: Config, params: ControlParams) -> Config:
    """A copy of config whose virtual sensors (``Config.sensors``) have the resolution the
    behaviours need (params.sensor_cell, params.sensor_sector_deg), over the same regions:
    ``obstacle_points`` puts a sector's obstacle on its centre line, so a sector's width is
    the error of every clearance the behaviours compute."""
    cfg = config.copy()
    s, v = cfg.sensors, cfg.vehicle
    if params.sensor_cell > 0.0:
        lanes = max(1, round(s.lanes * s.lane_width / params.sensor_cell))
        s.lanes = min(63, lanes + (1 - lanes % 2))  # odd: a lane straight ahead (at most 64)
        s.lane_width = config.sensors.lanes * config.sensors.lane_width / s.lanes
        s.side_cells = min(64, max(1, math.ceil(v.length / params.sensor_cell - 1e-9)))
        # the rear map spans the width and 0.5 m beyond each side: lanes of sensor_cell too
        # (its 0.6 m lanes put a hole beside the rear corner 0.15 m further out than it lies,
        # and backing off swung the corner over it)
        s.rear_lanes = min(64, max(1, math.ceil((v.width + 1.0) / params.sensor_cell - 1e-9)))
    if params.sensor_sector_deg > 0.0:
        n = max(1, round(s.polar_fov_deg / params.sensor_sector_deg))
        s.polar_sector_deg = s.polar_fov_deg / n
    return cfg


def wheelbase(config: Config) -> float:
    """[m] front to rear axle, as the simulator places the wheels (length - wheel diameter)."""
    v = config.vehicle
    return float(v.length - v.wheel_diameter)


def tightest_curvature(vehicle: Any, max_steer_deg: float) -> float:
    """[1/m] the tightest normal-steering curvature of a ``ug.Config().vehicle`` whose wheels
    turn at most max_steer_deg, front and rear in counter-phase: 2 tan(max steer) / wheelbase."""
    return (
        2.0 * math.tan(math.radians(max_steer_deg)) / float(vehicle.length - vehicle.wheel_diameter)
    )


@dataclass
class VehicleState:
    """Pose of the vehicle frame in the world (x, y [m], yaw [rad]), longitudinal speed u
    [m/s], wheel angles df, dr [rad]."""

    x: float = 0.0
    y: float = 0.0
    yaw: float = 0.0
    u: float = 0.0
    df: float = 0.0
    dr: float = 0.0


@dataclass
class Vehicle:
    """The kinematic vehicle: ``command`` sets targets, ``step`` integrates dt [s] exactly
    (a rotation about the instantaneous centre of rotation)."""

    config: Config
    params: ControlParams = field(default_factory=ControlParams)
    state: VehicleState = field(default_factory=VehicleState)

    def __post_init__(self) -> None:
        self.L = wheelbase(self.config)
        self._u_target = 0.0
        self._df_target = 0.0
        self._dr_target = 0.0
        self.emergency = False

    @property
    def max_steer(self) -> float:
        return math.radians(self.params.max_steer_deg)

    @property
    def max_curvature(self) -> float:
        """[1/m] tightest normal-steering curvature: 2 tan(max steer) / L."""
        return tightest_curvature(self.config.vehicle, self.params.max_steer_deg)

    def curvature(self) -> float:
        """[1/m] yaw per metre along x at the current wheel angles."""
        s = self.state
        return (math.tan(s.df) - math.tan(s.dr)) / self.L

    def crab(self) -> float:
        """[rad] crab angle at the current wheel angles: atan of the mean of their tangents."""
        s = self.state
        return math.atan(0.5 * (math.tan(s.df) + math.tan(s.dr)))

    def turning_radius(self) -> float:
        """[m] signed distance of the ICR from the vehicle's x axis (inf: straight)."""
        d = math.tan(self.state.df) - math.tan(self.state.dr)
        return math.inf if abs(d) < 1e-12 else self.L / d

    def wheel_angles(self, curvature: float, crab: float = 0.0) -> tuple[float, float]:
        """(df, dr) [rad] for a curvature [1/m] and crab angle [rad], within the steering limit
        (the curvature gives way first)."""
        tb = math.tan(clamp(crab, -self.max_steer, self.max_steer))
        room = max(0.0, math.tan(self.max_steer) - abs(tb))
        half = clamp(0.5 * curvature * self.L, -room, room)
        return math.atan(tb + half), math.atan(tb - half)

    def command(self, speed: float, curvature: float, crab: float = 0.0) -> None:
        """Targets: longitudinal speed [m/s] (within +-vehicle.max_speed), curvature, crab."""
        v = self.config.vehicle.max_speed
        self._u_target = clamp(speed, -v, v)
        self._df_target, self._dr_target = self.wheel_angles(curvature, crab)

    def emergency_stop(self) -> None:
        """The bumper's safety system: brake at emergency_decel until stopped."""
        self.emergency = True
        self._u_target = min(self._u_target, 0.0)

    def _ramp(self, now: float, target: float, up: float, down: float) -> float:
        if target > now:
            return min(target, now + up) if now >= 0 else min(target, now + down)
        return max(target, now - down) if now > 0 else max(target, now - up)

    def advance(self, dt: float) -> VehicleState:
        """The state after dt [s] (the vehicle's own state is not changed)."""
        s, p = self.state, self.params
        decel = p.emergency_decel if self.emergency else p.max_decel
        u = self._ramp(s.u, self._u_target, p.max_accel * dt, decel * dt)
        rate = math.radians(p.steer_rate_deg) * dt
        df = s.df + clamp(self._df_target - s.df, -rate, rate)
        dr = s.dr + clamp(self._dr_target - s.dr, -rate, rate)
        um = 0.5 * (s.u + u)  # speed over the step
        vy = um * math.tan(df)
        w = um * (math.tan(df) - math.tan(dr)) / self.L
        c, sn = math.cos(s.yaw), math.sin(s.yaw)
        if abs(w) < 1e-9:
            dx, dy = um * dt, vy * dt
        else:  # rotate about the ICR at (-vy / w, um / w) in the vehicle frame
            a = w * dt
            dx = (um * math.sin(a) - vy * (1.0 - math.cos(a))) / w
            dy = (um * (1.0 - math.cos(a)) + vy * math.sin(a)) / w
        x, y = s.x + c * dx - sn * dy, s.y + sn * dx + c * dy
        if self.emergency and u == 0.0:
            self.emergency = False
        return VehicleState(x, y, s.yaw + w * dt, u, df, dr)

    def step(self, dt: float) -> VehicleState:
        self.state = self.advance(dt)
        return self.state

    def slope_ok(self, pose: np.ndarray, forward: bool) -> bool:
        """True if the pose's pitch is within the climbing / descending limits for the
        direction of travel (config vehicle.climb_limit_deg, descent_limit_deg)."""
        v = self.config.vehicle
        nose_up = math.asin(clamp(pose[2, 0], -1.0, 1.0))  # R[2, 0] = -sin(pitch)
        climb = nose_up if forward else -nose_up
        return v.descent_limit_deg >= math.degrees(-climb) and math.degrees(climb) <= (
            v.climb_limit_deg
        )

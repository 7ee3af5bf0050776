"""Behaviour semantics: activity, inhibition, fusion, and each behaviour on sector maps made in
code (no simulator)."""

import math

import numpy as np
import pytest

import undergrowth as ug
from undergrowth.control.behaviours import (
    BackOff,
    Command,
    EvadeCritical,
    FollowPath,
    Perception,
    SlowDown,
    State,
    StopCritical,
    Swept,
    TactileCreep,
    Track,
    TurnAround,
    driven_over,
    fence_points,
    maximum_fusion,
    min_speed_fusion,
    obstacle_points,
    weighted_fusion,
)
from undergrowth.control.network import Network
from undergrowth.control.perception import fill_sectors
from undergrowth.control.vehicle import ControlParams, wheelbase
from undergrowth.pipeline import Pipeline

CFG = ug.Config()
V = CFG.vehicle
REGIONS = Pipeline(CFG).regions


def sensors(*obstacles):
    """Sector maps for obstacles (x, y [m] vehicle frame = world, Obstacle type, rating)."""
    if not obstacles:
        xy, types, ratings = np.zeros((0, 2)), np.zeros(0, np.uint8), np.zeros(0, np.float32)
    else:
        a = np.array(obstacles, dtype=float)
        xy, types, ratings = a[:, :2], a[:, 2].astype(np.uint8), a[:, 3].astype(np.float32)
    return fill_sectors(REGIONS, xy, types, ratings, np.eye(4), V)


def perceive(*obstacles, **kw):
    defaults = {"path_bearing": 0.0, "path_distance": 3.0, "goal_distance": 20.0}
    return Perception(sensors(*obstacles), **{**defaults, **kw})


def state(name, a, speed=0.0, k=0.0):
    return State(name, a, 0.0, a, 0.0, Command(speed, k))


def test_activity_is_stimulation_times_one_minus_inhibition():
    follow = FollowPath(V)
    p = perceive()
    assert follow.evaluate(p, 0.0).a == 1.0
    half = follow.evaluate(p, 0.5)
    assert half.s == 1.0 and half.i == 0.5 and half.a == 0.5
    silent = follow.evaluate(p, 1.0)
    assert silent.a == 0.0 and silent.u == Command()  # inhibition silences the output


def test_weighted_fusion_averages_by_activity():
    a, u = weighted_fusion([state("a", 0.25, 2.0, 0.4), state("b", 0.75, 1.0, 0.0)])
    assert a == 0.75
    assert u.speed == pytest.approx(1.25) and u.curvature == pytest.approx(0.1)
    assert weighted_fusion([state("a", 0.0, 2.0)]) == (0.0, Command())


def test_maximum_fusion_takes_the_most_active():
    a, u = maximum_fusion([state("a", 0.3, 2.0), state("b", 0.6, 0.5, 0.2)])
    assert a == 0.6 and u == Command(0.5, 0.2)


def test_safety_fusion_lets_the_smallest_allowed_speed_win():
    v = V.max_speed
    limits = [state("slow", 1.0, 1.0), state("creep", 1.0, V.creep_speed), state("off", 0.0, 0.0)]
    assert min_speed_fusion(limits, v) == pytest.approx(V.creep_speed)
    assert min_speed_fusion([state("slow", 0.5, 1.0)], v) == pytest.approx(v - 0.5 * (v - 1.0))
    assert min_speed_fusion([], v) == v


def test_obstacle_points_come_back_where_they_were():
    pts = obstacle_points(sensors((4.0, 0.0, 3, 1.0)), True, V)
    assert len(pts) and np.min(np.hypot(pts[:, 0] - 4.1, pts[:, 1])) < 0.25


def test_follow_path_steers_towards_the_path_and_stops_at_the_goal():
    follow = FollowPath(V)
    left = follow.evaluate(perceive(path_bearing=0.3))
    assert left.u.curvature > 0 and left.u.speed <= V.max_speed
    assert follow.evaluate(perceive(goal_distance=1.0)).a == 0.0


def test_follow_path_turns_hardest_towards_a_point_behind():
    # Pure pursuit's sin(bearing) vanishes for a point behind: held at its largest instead, so
    # a robot that has passed its goal turns back rather than driving away.
    follow = FollowPath(V)
    k = [follow.evaluate(perceive(path_bearing=b)).u.curvature for b in (1.0, 2.0, 3.1, -3.1)]
    assert 0 < k[0] < k[1] == k[2] and k[3] == -k[2]


def test_follow_path_turns_tightest_for_a_far_point_behind():
    # The trail 12 m off behind after a detour: 2 / d would be a circle 12 m across, driven on
    # away from the trail; the tightest turn the steering allows is taken instead.
    follow = FollowPath(V)
    kmax = 2.0 * math.tan(math.radians(ControlParams().max_steer_deg)) / wheelbase(ug.Config())
    assert follow.max_curvature == pytest.approx(kmax)
    far = follow.evaluate(perceive(path_bearing=2.6, path_distance=12.0)).u.curvature
    near = follow.evaluate(perceive(path_bearing=-2.6, path_distance=1.0)).u.curvature
    assert far == pytest.approx(kmax) and near == pytest.approx(-2.0)  # 2 / d is tighter
    ahead = follow.evaluate(perceive(path_bearing=1.0, path_distance=12.0)).u.curvature
    assert ahead == pytest.approx(2.0 * math.sin(1.0) / 12.0)  # ahead: pure pursuit as is


def test_slow_down_for_vegetation_ahead_only():
    slow = SlowDown(V)
    near = slow.evaluate(perceive((1.5, 0.0, 1, 0.3)))
    assert near.a == 1.0 and near.u.speed == ControlParams().slow_speed
    assert slow.evaluate(perceive((2.5, 4.0, 1, 0.3))).a == 0.0  # off the corridor
    assert slow.evaluate(perceive()).a == 0.0


def test_tactile_creep_for_a_solid_rated_half_or_more_close_ahead():
    creep = TactileCreep(V)
    assert creep.evaluate(perceive((1.0, 0.0, 2, 0.7))).a == 1.0
    # at the bumper: creep speed; farther: braking at creep_decel reaches it at the bumper
    p = creep.p
    at_bumper = V.front_x + p.bumper_travel + creep.FIELD_HALF
    assert creep.evaluate(perceive((at_bumper, 0.0, 2, 0.7))).u.speed == pytest.approx(
        V.creep_speed, abs=1e-3
    )
    far = creep.evaluate(perceive((1.0, 0.0, 2, 0.7))).u.speed
    gap = 1.0 - at_bumper
    assert far == pytest.approx(math.sqrt(V.creep_speed**2 + 2 * p.creep_decel * gap), abs=1e-3)
    assert V.creep_speed < far < 1.0
    assert creep.evaluate(perceive((1.0, 0.0, 1, 0.3))).a == 0.0  # rated < 0.5: slow only
    assert creep.evaluate(perceive((5.0, 0.0, 2, 0.7))).a == 0.0  # still far


def test_evade_turns_away_from_a_critical_obstacle_and_stop_holds_when_too_close():
    evade, stop = EvadeCritical(V), StopCritical(V)
    ahead = perceive((2.8, 0.2, 3, 1.0))  # blocked within evade_free: steer around it
    st = evade.evaluate(ahead)
    assert st.a > 0.5 and abs(st.u.curvature) + abs(st.u.crab) > 0.0
    assert stop.evaluate(ahead).a == 0.0
    assert 0.0 < evade.evaluate(perceive((5.5, 0.0, 3, 1.0))).a < st.a  # farther: less active
    evade = EvadeCritical(V)
    right = evade.evaluate(perceive((2.8, 0.6, 3, 1.0), (2.8, 1.0, 3, 1.0)))
    assert right.u.curvature < 0 or right.u.crab < 0  # the obstacle is on the left: go right
    assert stop.evaluate(perceive((0.6, 0.0, 3, 1.0))).a == 1.0
    assert evade.evaluate(perceive()).a == 0.0


def test_evade_turns_tightest_when_the_path_leads_back():
    # A wall ahead, the route's look-ahead point 150 degrees to the left (it leads back round
    # the wall): the widest arc (50 degrees at the look-ahead, 0.51 1/m) would run along the
    # wall; the tightest turn the steering allows is a candidate and comes nearest the point.
    wall = [(2.8, y, 3, 1.0) for y in np.arange(-2.0, 2.01, 0.2)]
    evade = EvadeCritical(V)
    back = evade.evaluate(perceive(*wall, path_bearing=math.radians(150), path_distance=3.0))
    assert back.a > 0.5 and back.u.crab == 0.0
    assert back.u.curvature == pytest.approx(evade.max_curvature)
    widest = 2.0 * math.sin(math.radians(50.0)) / ControlParams().lookahead
    assert evade.max_curvature > widest
    # with the point within the arcs' reach and evade_tightest off, the candidates are the
    # arcs and crabs alone
    arcs_only = EvadeCritical(V, ControlParams(evade_tightest=0))
    ahead = arcs_only.evaluate(perceive(*wall, path_bearing=math.radians(40)))
    assert ahead.u.curvature <= widest + 1e-9


def test_evade_tightest_makes_the_tightest_turns_candidates_with_the_path_ahead_too():
    """A wall 2.4 m ahead, the route's look-ahead point 40 degrees to the right: every arc to a
    bearing within 50 degrees runs into the wall within evade_free, so without the tightest
    turns the evasion squeezes towards the wall (and stops before it); with evade_tightest
    the tightest right turn, which keeps clear of it, is the way (at the normal width)."""
    wall = [(2.4, y, 3, 1.0) for y in np.arange(-4.0, 3.01, 0.2)]
    p = perceive(*wall, path_bearing=math.radians(-40), path_distance=3.0)
    k, _, squeeze = EvadeCritical(V, ControlParams(evade_tightest=0)).best_bearing(p)
    widest = 2.0 * math.sin(math.radians(50.0)) / ControlParams().lookahead
    assert squeeze and abs(k) <= widest + 1e-9
    evade = EvadeCritical(V, ControlParams(evade_tightest=1))
    k, crab, squeeze = evade.best_bearing(p)
    assert not squeeze and crab == 0.0 and k == pytest.approx(-evade.max_curvature)
    # nothing in the way: the arc towards the point, not the tightest turn
    k, _, _ = evade.best_bearing(perceive(path_bearing=math.radians(-40), path_distance=3.0))
    assert -widest <= k < 0.0


class _Bumper:
    def __init__(self, rigid):
        self.rigid, self.deflection, self.point = rigid, 0.08 if rigid else 0.0, (1.0, 0.0)


def test_creep_pushes_on_at_probe_speed_while_the_bumper_meets_only_vegetation():
    from undergrowth.sim.contact import BumperReading

    creep = TactileCreep(V)
    at_bumper = V.front_x + creep.p.bumper_travel
    soft = BumperReading(0.01, False, (at_bumper, 0.0), "bush", True)
    hard = BumperReading(0.06, True, (at_bumper, 0.0), "rock", False)
    obstacle = (at_bumper, 0.0, 2, 0.75)
    assert creep.evaluate(perceive(obstacle, bumper=soft)).u.speed == creep.p.probe_speed
    assert creep.evaluate(perceive(obstacle, bumper=hard)).u.speed == pytest.approx(
        V.creep_speed, abs=1e-3
    )
    assert creep.evaluate(perceive(obstacle)).u.speed == pytest.approx(V.creep_speed, abs=1e-3)


def test_creep_pushes_on_once_the_bumper_crept_through_the_field_and_felt_nothing_rigid():
    from undergrowth.control.network import Network as Net
    from undergrowth.sim.contact import BumperReading

    net = Net(V)
    creep = net.creep
    at_bumper = V.front_x + creep.p.bumper_travel
    obstacle = (at_bumper, 0.0, 2, 0.75)  # tactile, in the bumper's reach
    free = BumperReading(0.0, False, (at_bumper, 0.0), "", False)
    t, speeds = 0.0, []
    while t < 10.0:  # creeping at creep speed, nothing touches the bumper
        d = net.step(perceive(obstacle, bumper=free, speed=V.creep_speed, t=t))
        speeds.append(d.allowed)
        t += 0.1
    probe_at = creep.probe_after / V.creep_speed  # [s] to creep through the field
    assert speeds[0] == pytest.approx(V.creep_speed, abs=1e-3)
    assert speeds[int(0.8 * probe_at / 0.1)] == pytest.approx(V.creep_speed, abs=1e-3)
    assert speeds[-1] == pytest.approx(creep.p.probe_speed)
    # a rigid contact starts the test over (and the back-off takes the robot)
    hard = BumperReading(0.06, True, (at_bumper, 0.0), "rock", False)
    net.step(perceive(obstacle, bumper=hard, speed=0.0, t=t))
    assert creep.probed == 0.0
    # no tactile obstacle in reach: nothing was tested
    fresh = TactileCreep(V)
    fresh.observe(perceive((3.0, 0.0, 2, 0.75), speed=1.0, t=0.0))
    fresh.observe(perceive((3.0, 0.0, 2, 0.75), speed=1.0, t=1.0))
    assert fresh.probed == 0.0


def test_a_passed_bumper_test_holds_through_the_patch_and_ends_where_it_ends():
    from undergrowth.sim.contact import BumperReading

    creep = TactileCreep(V)
    at_bumper = V.front_x + creep.p.bumper_travel
    free = BumperReading(0.0, False, (at_bumper, 0.0), "", False)
    t = 0.0
    while creep.probed < creep.probe_after:  # the first field, crept through: nothing rigid
        creep.observe(perceive((at_bumper, 0.0, 2, 0.75), bumper=free, speed=V.creep_speed, t=t))
        t += 0.1
    # the next tactile field of the patch lies beyond the bumper's reach, within creep_distance
    nxt = (V.front_x + 0.5 * (creep.p.bumper_travel + creep.p.creep_distance), 0.0, 2, 0.75)
    for _ in range(5):
        creep.observe(perceive(nxt, bumper=free, speed=creep.p.probe_speed, t=t))
        t += 0.1
    assert creep.probed >= creep.probe_after
    assert creep.evaluate(perceive(nxt, bumper=free)).u.speed == creep.p.probe_speed
    # out of the patch (nothing tactile within creep_distance): the next patch is tested anew
    creep.observe(perceive((3.0, 0.0, 2, 0.75), bumper=free, speed=1.0, t=t))
    assert creep.probed == 0.0
    # a rigid contact inside a patch ends the passed test at once
    creep.probed = creep.probe_after
    hard = BumperReading(0.06, True, (at_bumper, 0.0), "rock", False)
    creep.observe(perceive(nxt, bumper=hard, speed=0.0, t=t + 0.1))
    assert creep.probed == 0.0


def test_the_probe_count_holds_while_the_nearest_field_leaves_the_bumpers_reach_in_the_patch():
    # course 5008: the evasion bent the path for a cycle, the nearest tactile field along it
    # lay beyond the bumper's reach, and 4 s of creeping at 0.05 m/s were counted anew
    from undergrowth.sim.contact import BumperReading

    creep = TactileCreep(V)
    at_bumper = V.front_x + creep.p.bumper_travel
    free = BumperReading(0.0, False, (at_bumper, 0.0), "", False)
    near = (at_bumper, 0.0, 2, 0.75)
    beyond = (V.front_x + 0.5 * (creep.p.bumper_travel + creep.p.creep_distance), 0.0, 2, 0.75)
    t = 0.0
    for _ in range(20):  # half the test: 20 cycles of 0.1 s at creep speed
        creep.observe(perceive(near, bumper=free, speed=V.creep_speed, t=t))
        t += 0.1
    half = creep.probed
    assert 0.0 < half < creep.probe_after
    creep.observe(perceive(beyond, bumper=free, speed=V.creep_speed, t=t))  # out of reach
    t += 0.1
    assert creep.probed == pytest.approx(half)  # neither counted nor started over
    while creep.probed < creep.probe_after and t < 30.0:
        creep.observe(perceive(near, bumper=free, speed=V.creep_speed, t=t))
        t += 0.1
    # the whole test took probe_after at creep speed, plus the cycle out of reach and the
    # first (no time before it); starting over would have cost the 2 s crept before
    assert t == pytest.approx(creep.probe_after / V.creep_speed + 0.2, abs=0.15)
    creep.observe(perceive((3.0, 0.0, 2, 0.75), bumper=free, speed=1.0, t=t))  # patch left
    assert creep.probed == 0.0


def test_back_off_on_a_rigid_contact_inhibits_the_rest_and_asks_for_a_mark():
    net = Network(V)
    d = net.step(perceive(bumper=_Bumper(True), speed=0.05, t=0.0))
    assert d.mode == "back_off" and d.command.speed < 0
    assert d.mark == (1.0, 0.0)
    assert d.states["follow_path"].a == 0.0 and d.states["evade_critical"].a == 0.0
    assert net.back.contacts == 1 and net.back.backoffs == 1
    d = net.step(perceive(bumper=_Bumper(True), speed=-0.4, t=0.1))
    assert d.mark is None and net.back.contacts == 1  # one contact, one mark
    # backs off backoff_distance, then follows again
    t, speed = 0.1, -0.4
    while net.back.remaining > 0 and t < 20:
        t += 0.1
        d = net.step(perceive(bumper=_Bumper(False), speed=speed, t=t))
    assert net.back.remaining == 0
    assert t == pytest.approx(0.1 + ControlParams().backoff_distance / 0.4, abs=0.25)
    assert net.step(perceive(speed=0.0, t=t + 0.1)).mode in ("follow", "slow")


def test_back_off_after_a_stall_before_a_critical_obstacle():
    net = Network(V)
    blocked = [(0.6, 0.0, 3, 1.0)]
    t = 0.0
    modes = []
    while t < ControlParams().stall_time + 0.5:
        modes.append(net.step(perceive(*blocked, t=t)).mode)
        t += 0.1
    assert modes[0] == "stop" and modes[-1] == "back_off"


def test_after_a_back_off_a_route_not_the_failed_side_chooses_the_way():
    # an obstacle straight ahead, the path 10 deg to the left: the evasion goes left
    ahead = ((2.8, 0.0, 3, 1.0),)
    bearing = math.radians(10.0)
    fresh = EvadeCritical(V).evaluate(perceive(*ahead, path_bearing=bearing)).u
    assert fresh.curvature > 0 or fresh.crab > 0
    # a back-off on the left side: the bare trail tries the right side first
    evade = EvadeCritical(V)
    evade.avoid_side, evade.side = 1, -1
    trail = evade.evaluate(perceive(*ahead, path_bearing=bearing)).u
    assert trail.curvature < 0 or trail.crab < 0
    assert evade.avoid_side == 1
    # a route replanned round the mark: its bearing decides, the side memory is dropped
    evade.side = -1
    routed = evade.evaluate(perceive(*ahead, path_bearing=bearing, routed=True)).u
    assert routed.curvature > 0 or routed.crab > 0
    assert evade.avoid_side == 0


def test_back_off_does_not_reverse_into_a_critical_obstacle():
    back = BackOff(V)
    back.remaining = 1.0
    behind = perceive((V.front_x - V.length - 0.2, 0.0, 3, 1.0))
    assert back.evaluate(behind).a == 0.0


def test_an_empty_world_drives_at_top_speed():
    d = Network(V).step(perceive())
    assert d.mode == "follow" and d.command.speed == pytest.approx(V.max_speed)
    assert math.isclose(d.allowed, V.max_speed)


def test_the_rear_swings_out_of_a_turn_so_an_obstacle_beside_it_blocks_turning_away():
    """Counter-phase steering turns the body about the middle between the axles: beside the
    front, a turn towards an obstacle is blocked; beside the rear, a turn away from it."""
    from undergrowth.control.behaviours import clearance

    evade = EvadeCritical(V)
    rear_x, hw, margin, pivot = evade.body
    assert rear_x < pivot < 0.0 < V.front_x
    ks = np.array([0.3, 0.0, -0.3])  # left, straight, right
    fx = V.front_x
    front_left = np.array([[0.0, hw + 0.5 * margin]])
    rear_left = np.array([[0.5 * (rear_x + pivot), hw + 0.5 * margin]])
    far_left = np.array([[0.5 * (rear_x + pivot), hw + 2.0 * margin]])
    free = clearance(front_left, ks, hw, fx, evade.body)
    assert free[0] == 0.0 and free[1] > 0.0 and free[2] > 0.0
    free = clearance(rear_left, ks, hw, fx, evade.body)
    assert free[2] == 0.0 and free[1] > 0.0 and free[0] > 0.0
    assert np.all(clearance(far_left, ks, hw, fx, evade.body) > 0.0)


def test_a_crab_towards_an_obstacle_beside_the_body_is_blocked():
    from undergrowth.control.behaviours import crab_clearance

    evade = EvadeCritical(V)
    rear_x, hw, margin, _ = evade.body
    crabs = np.radians([20.0, -20.0])
    beside_right = np.array([[rear_x + 0.3, -(hw + 0.5 * margin)]])
    without = crab_clearance(beside_right, crabs, hw, V.front_x)
    assert np.all(without > 0.0)  # the plain corridor ahead does not see it
    free = crab_clearance(beside_right, crabs, hw, V.front_x, evade.body)
    assert free[1] == 0.0 and free[0] > 0.0


def test_fence_points_lie_on_the_inset_border_within_reach_in_the_vehicle_frame():
    fence = (-10.0, 50.0, -20.0, 20.0)
    # heading north 0.8 m above the inset southern border: the wall lies behind, across
    f = fence_points(fence, 29.5, -19.0, 0.5 * math.pi, reach=8.0, step=0.2, inset=0.2)
    assert len(f) == 81
    np.testing.assert_allclose(f[:, 0], -0.8, atol=1e-9)
    assert f[:, 1].min() == pytest.approx(-8.0, abs=0.2) and f[:, 1].max() == pytest.approx(
        8.0, abs=0.2
    )
    # a corner: two walls, every point within reach
    c = fence_points(fence, 48.0, 18.0, 0.0, reach=5.0)
    assert np.all(np.hypot(c[:, 0], c[:, 1]) <= 5.0 + 1e-9)
    assert np.any(np.abs(c[:, 0] - 1.8) < 1e-9) and np.any(np.abs(c[:, 1] - 1.8) < 1e-9)
    assert len(fence_points(fence, 20.0, 0.0, 0.0)) == 0  # far from every wall: none
    with pytest.raises(ValueError, match="inset"):
        fence_points((0.0, 0.3, 0.0, 5.0), 0.1, 1.0, 0.0)


def test_the_fence_is_a_critical_wall_the_behaviours_stop_and_back_off_before():
    front = fence_points((-10.0, 50.0, -20.0, 20.0), 0.0, 19.0, 0.5 * math.pi)  # heading at it
    p = perceive(fence=front, speed=0.5)
    assert len(p.points(True, V)) == len(front) and np.all(p.points(True, V)[:, 2] == 1.0)
    assert StopCritical(V).evaluate(p).a == 1.0  # the wall 0.4 m ahead of the bumper
    assert StopCritical(V).evaluate(perceive(speed=0.5)).a == 0.0  # without it: nothing
    # backing off towards the wall behind: the rear check ends the back-off at once
    behind = fence_points(
        (-10.0, 50.0, -20.0, 20.0), 0.0, -17.6, 0.5 * math.pi
    )  # rear 0.2 m off it
    back = BackOff(V)
    back.remaining = 2.5
    assert back.evaluate(perceive(fence=behind)).a == 0.0 and back.remaining == 0.0
    back.remaining = 2.5
    assert back.evaluate(perceive()).a == 1.0


def test_the_track_keeps_the_way_driven_forward_and_backing_along_it_uses_it_up():
    tr = Track(step=0.2, length=2.0)
    for k in range(40):  # 4 m straight along +x, in 0.1 m steps
        tr.update(0.1 * k, 0.0, 1.0)
    xs = np.array([x for x, _ in tr.points])
    assert len(xs) == 11  # 2 m kept, one point per 0.2 m or a little more
    assert np.all((np.diff(xs) >= 0.2 - 1e-9) & (np.diff(xs) <= 0.3 + 1e-9))
    assert 3.9 - xs[-1] < 0.2
    local = tr.local(3.9, 0.0, 0.0)
    np.testing.assert_allclose(local[:, 1], 0.0, atol=1e-12)
    assert np.all(local[:, 0] <= 1e-9)  # behind the robot (the newest where it stands)
    for k in range(5):  # back 0.5 m: the points passed are gone
        tr.update(3.9 - 0.1 * (k + 1), 0.0, -0.4)
    assert max(x for x, _ in tr.points) < 3.4 + 0.2
    with pytest.raises(ValueError, match="track"):
        Track(step=0.0)


def test_swept_keeps_the_forward_poses_and_backing_off_does_not_use_them_up():
    sw = Swept(step=0.2, length=2.0)
    for k in range(40):  # 4 m straight along +x at heading 0.3 rad, 0.1 m steps
        sw.update(0.1 * k, 0.0, 0.3, 1.0)
    assert len(sw.poses) == 11 and all(p[2] == 0.3 for p in sw.poses)
    n = len(sw.poses)
    for k in range(5):  # backing off: nothing recorded, nothing dropped
        sw.update(3.9 - 0.1 * (k + 1), 0.0, 0.3, -0.4)
    assert len(sw.poses) == n
    local = sw.local(3.9, 0.0, 0.3)
    assert local.shape == (n, 3)
    np.testing.assert_allclose(local[:, 2], 0.0, atol=1e-12)  # headings relative to now
    with pytest.raises(ValueError, match="swept"):
        Swept(step=0.0)


def test_driven_over_is_the_union_of_past_footprints_shrunk_by_the_inset():
    front, rear, hw = V.front_x, V.front_x - V.length, 0.5 * V.width
    # the robot drove 3 m straight to where it stands (poses every 0.2 m, vehicle frame)
    poses = np.column_stack([np.linspace(-3.0, 0.0, 16), np.zeros(16), np.zeros(16)])
    pts = np.array([
        (front - 0.15, 0.0),      # inside the current footprint, 0.15 m behind its front
        (front - 0.05, 0.0),      # within the inset of the front edge: not counted
        (front + 0.3, 0.0),       # ahead: never covered
        (-2.0, hw - 0.15),        # covered near the side
        (-2.0, hw - 0.05),        # within the inset of the side
        (-2.0, hw + 0.3),         # beside the way
    ])  # fmt: skip
    got = driven_over(pts, poses, front, rear, hw, 0.1)
    assert got.tolist() == [True, False, False, True, False, False]
    assert not driven_over(pts, None, front, rear, hw, 0.1).any()
    # a turned pose: the footprint rotates with it
    turned = np.array([[0.0, 0.0, math.pi / 2]])
    side = np.array([[0.0, front - 0.15], [-1.0, 0.0]])
    assert driven_over(side, turned, front, rear, hw, 0.1).tolist() == [True, False]
    assert driven_over(side, turned * 0.0, front, rear, hw, 0.1).tolist() == [True, True]


def test_tactile_fields_the_robot_drove_over_are_not_crept_up_to_again():
    # after a back-off the robot comes forward again over a patch it drove through before:
    # a tactile field its footprint covered holds nothing rigid
    creep = TactileCreep(V)
    field = (V.front_x + 0.3, 0.0, 2, 0.75)
    assert creep.evaluate(perceive(field)).a == 1.0  # never driven over: creep
    # it stood 1 m farther on before it backed off: the field lay under its footprint
    before = np.array([[1.0, 0.0, 0.0], [0.8, 0.0, 0.0]])
    assert creep.evaluate(perceive(field, swept=before)).a == 0.0
    # beside the way it drove: still tested
    beside = before + (0.0, 0.5 * V.width + 0.3, 0.0)
    assert creep.evaluate(perceive(field, swept=beside)).a == 1.0


def test_back_off_retraces_the_way_the_robot_came():
    back = BackOff(V)
    back.remaining = 2.5
    # the robot came round a left turn (radius r): the way behind it lies on the circle
    # behind-left (vehicle frame: x < 0, y > 0), and backing along it keeps the curvature
    th = np.linspace(0.0, 1.2, 25)
    r = 4.0
    came = np.column_stack([-r * np.sin(th), r - r * np.cos(th)])  # arc, newest first
    st = back.evaluate(perceive(track=came[::-1]))
    assert st.a == 1.0 and st.u.speed < 0.0
    assert st.u.curvature == pytest.approx(1.0 / r, rel=0.1)  # the arc it came along
    mirrored = back.evaluate(perceive(track=(came * (1.0, -1.0))[::-1]))
    assert mirrored.u.curvature == pytest.approx(-st.u.curvature)
    assert back.evaluate(perceive()).u.curvature == 0.0  # no track: straight back
    straight = back.evaluate(
        perceive(track=np.column_stack([-np.arange(0.2, 3.0, 0.2), 0 * np.arange(0.2, 3.0, 0.2)]))
    )
    assert straight.u.curvature == pytest.approx(0.0, abs=1e-9)


def _sides_met(point, curvature, crab, half_width, horizon=2.5, dt=0.002, speed=1.0):
    """Travel [m] of the vehicle model (``control.vehicle.Vehicle``, wheels set) at which a
    world point beside the body first comes closer than half_width to the centre line and
    closer than it was; inf if not within horizon. The reference for the swept check."""
    from undergrowth.control.vehicle import Vehicle, VehicleState

    rear_x, front_x = V.front_x - V.length, V.front_x
    car = Vehicle(CFG)
    df, dr = car.wheel_angles(curvature, crab)
    car.state = VehicleState(0.0, 0.0, 0.0, speed, df, dr)
    car.command(speed, curvature, crab)
    px, py = point

    def local(st):
        c, s = math.cos(st.yaw), math.sin(st.yaw)
        wx, wy = px - st.x, py - st.y
        return c * wx + s * wy, -s * wx + c * wy

    x, y = local(car.state)
    limit = (min(abs(y), half_width) if rear_x <= x <= front_x else half_width) - 1e-3
    travelled = 0.0
    while travelled < horizon:
        car.step(dt)
        travelled += abs(speed) * dt  # along x
        x, y = local(car.state)
        if rear_x <= x <= front_x and abs(y) < limit:
            return travelled
    return math.inf


def test_the_swept_sides_meet_what_the_vehicle_model_drives_into():
    """The squeeze's side check against the vehicle model itself: for points beside and ahead
    of the body, arcs both ways, straight and crabbing, the travel before a side meets the
    point agrees with driving the kinematic vehicle to within one sampling step (0.1 m; a
    point within a step of the body's end may slip past it between samples, which the
    margin absorbs)."""
    from undergrowth.control.behaviours import swept_side_clearance

    evade = EvadeCritical(V)
    rear_x, hw, _, pivot = evade.body
    narrow = hw + 0.1
    points = [
        (0.5 * (rear_x + pivot), hw + 0.05),  # beside the rear, left
        (0.0, -(hw + 0.05)),  # beside the front, right
        (1.5, 0.6),  # ahead, inside the width: met once it comes beside
        (1.5, -1.2),  # ahead, well outside
        (rear_x + 0.25, -(hw + 0.08)),  # beside the rear corner, right
    ]
    ks = np.array([0.6, 0.3, 0.0, -0.3, -0.6, 0.0, 0.0])
    crabs = np.array([0.0, 0.0, 0.0, 0.0, 0.0, math.radians(12.0), math.radians(-12.0)])
    checked = 0
    for point in points:
        got = swept_side_clearance(
            np.array([[point[0], point[1], 1.0]]), ks, crabs, evade.body, narrow, V.front_x, 2.5
        )
        for k, c, g in zip(ks, crabs, got, strict=True):
            want = _sides_met(point, k, c, narrow)
            if math.isinf(want):
                assert math.isinf(g) or g > 2.3, (point, k, c, g)
            else:
                assert g <= want + 1e-6 and want - g <= 0.1 + 0.02, (point, k, c, g, want)
                checked += 1
    assert checked >= 8  # several motions do sweep into their point
    # and backwards: the same motions reversed
    checked = 0
    for point in [*points, (rear_x - 0.3, 0.3)]:  # the last behind the rear
        got = swept_side_clearance(np.array([[point[0], point[1], 1.0]]), ks, crabs, evade.body,
                                   narrow, V.front_x, 2.5, reverse=True)  # fmt: skip
        for k, c, g in zip(ks, crabs, got, strict=True):
            want = _sides_met(point, k, c, narrow, speed=-1.0)
            if math.isinf(want):
                assert math.isinf(g) or g > 2.3, (point, k, c, g)
            else:
                assert g <= want + 1e-6 and want - g <= 0.1 + 0.02, (point, k, c, g, want)
                checked += 1
    assert checked >= 8
    # known answers: beside the rear on the left, a right turn swings the rear into it at
    # once, straight ahead and a left turn do not
    rear_left = np.array([[points[0][0], points[0][1], 1.0]])
    free = swept_side_clearance(rear_left, np.array([-0.3, 0.0, 0.3]), np.zeros(3), evade.body,
                                narrow, V.front_x, 2.5)  # fmt: skip
    assert free[0] <= 0.2 and math.isinf(free[1]) and math.isinf(free[2])


def test_a_squeeze_never_sweeps_the_body_into_what_stands_beside_it():
    """Critical fields beside the body on both sides (0.06 m off on the right, 0.18 m on the
    left), one 2.9 m ahead, the path 16 degrees to the right: every width but the squeeze is
    closed. A turn towards the path would swing the front's right side into the right row
    (the squeeze saw only the corridor ahead before it swept the sides); the squeeze's
    motion, driven by the vehicle model for the evasion's evade_free, meets no field."""
    evade = EvadeCritical(V)
    rear_x, hw, _, _ = evade.body
    left = [(x, hw + 0.18, 3, 1.0) for x in np.arange(-0.65, 0.4, 0.2)]
    right = [(x, -(hw + 0.06), 3, 1.0) for x in np.arange(-1.18, -0.1, 0.2)]
    ahead = [(2.87, 0.32, 3, 1.0)]
    p = perceive(*left, *right, *ahead, path_bearing=-0.28, path_distance=3.0)
    k, crab, squeeze = evade.best_bearing(p)
    assert squeeze
    narrow = hw + ControlParams().squeeze_margin
    need = ControlParams().evade_free
    fields = [(x, y) for x, y, _, _ in left + right + ahead]
    assert min(_sides_met(f, k, crab, narrow, horizon=need, dt=0.01) for f in fields) > need - 0.1
    # the turn towards the path sweeps into the right row at once
    assert min(_sides_met(f, -0.17, 0.0, narrow, horizon=need, dt=0.01) for f in fields) < 0.1


def test_a_route_behind_with_the_forward_turn_blocked_is_turned_to_by_reversing():
    """The look-ahead point 150 degrees to the left, a wall ahead and to the left within the
    tightest left turn's first metre: the network reverses on the tightest turn to the
    right, which the vehicle model shows turning the heading left, towards the point; the
    evasion and the path are silenced meanwhile. It ends once the point lies within
    turn_done_deg of ahead and the forward turn towards it is free."""
    from undergrowth.control.vehicle import Vehicle, VehicleState

    wall = [(1.0, y, 3, 1.0) for y in np.arange(-1.0, 2.01, 0.2)]
    wall += [(x, 1.6, 3, 1.0) for x in np.arange(-0.4, 1.0, 0.2)]
    net = Network(V)
    behind = math.radians(150.0)
    d = net.step(perceive(*wall, path_bearing=behind, speed=0.0, t=0.0))
    assert d.mode == "turn_around" and d.command.speed < 0.0
    assert d.command.curvature == pytest.approx(-net.turn.max_curvature)
    assert d.states["evade_critical"].a == 0.0 and d.states["follow_path"].a == 0.0
    car = Vehicle(CFG)
    car.state = VehicleState(0.0, 0.0, 0.0, 0.0, *car.wheel_angles(d.command.curvature))
    car.command(d.command.speed, d.command.curvature)
    for _ in range(100):
        car.step(0.02)
    assert car.state.x < 0.0 and car.state.yaw > 0.2  # backed up, heading swung left
    # still behind: it goes on; within turn_done_deg of ahead, backed clear of the wall: it ends
    assert net.step(perceive(*wall, path_bearing=math.radians(120.0), speed=-0.4, t=0.1)).mode == (
        "turn_around"
    )
    d = net.step(perceive(path_bearing=math.radians(60.0), speed=-0.4, t=0.2))
    assert d.mode != "turn_around" and net.turn.turns == 1


def test_no_turn_around_when_the_forward_turn_is_free_or_the_rear_is_blocked():
    behind = math.radians(150.0)
    # nothing in the way: the tightest forward turn does it (FollowPath)
    d = Network(V).step(perceive(path_bearing=behind, speed=0.0))
    assert d.mode != "turn_around" and d.command.speed > 0.0
    # the way forward blocked, but a critical field right behind the rear
    wall = [(1.0, y, 3, 1.0) for y in np.arange(-1.0, 2.01, 0.2)]
    rear_x = V.front_x - V.length
    d = Network(V).step(perceive(*wall, (rear_x - 0.2, 0.0, 3, 1.0), path_bearing=behind))
    assert d.mode != "turn_around"
    # ahead, not behind: no turn either
    d = Network(V).step(perceive(*wall, path_bearing=math.radians(60.0)))
    assert d.mode != "turn_around"


def test_the_turn_around_ends_after_turn_reverse_metres():
    wall = [(1.0, y, 3, 1.0) for y in np.arange(-1.0, 2.01, 0.2)]
    net = Network(V)
    behind = math.radians(150.0)
    t, steps = 0.0, 0
    d = net.step(perceive(*wall, path_bearing=behind, speed=0.0, t=t))
    assert d.mode == "turn_around"
    while d.mode == "turn_around" and steps < 1000:
        t += 0.1
        steps += 1
        d = net.step(perceive(*wall, path_bearing=behind, speed=-0.4, t=t))
    assert t == pytest.approx(ControlParams().turn_reverse / 0.4, abs=0.15)


def test_a_k_turn_alternates_reverse_and_forward_legs_towards_the_point():
    """turn_legs > 1: a reverse leg stopped by what stands behind hands over to a forward leg
    on the tightest turn towards the point (which swings the heading the same way as the
    reverse leg did), and that one, stopped by the wall ahead, to a reverse leg again, until
    turn_legs legs are driven. turn_legs = 1 (reversing alone) ends at the first block, as
    it does where the forward turn has less than turn_leg_free [m] of room."""
    from undergrowth.control.vehicle import Vehicle, VehicleState

    rear_x = V.front_x - V.length
    behind = math.radians(150.0)

    def wall(x):  # ahead and to the left: the tightest left turn runs into it
        return [(x, y, 3, 1.0) for y in np.arange(-1.0, 2.01, 0.2)]

    rear = [(rear_x - 0.1, y, 3, 1.0) for y in (-0.4, 0.0, 0.4)]
    roomy, close, tight = wall(1.2), wall(0.8), wall(1.0)  # forward turn free 0.37, 0.09, 0.25 m
    assert TurnAround(V)._forward_free(perceive(*roomy), 1) >= ControlParams().turn_leg_free
    assert TurnAround(V)._forward_free(perceive(*tight), 1) < ControlParams().turn_leg_free

    def drive(net, scenes):
        out = []
        for i, scene in enumerate(scenes):
            d = net.step(perceive(*scene, path_bearing=behind, speed=-0.4, t=0.1 * i))
            out.append((d.mode, math.copysign(1.0, d.command.speed), d.command.curvature))
        return out

    kmax = TurnAround(V).max_curvature
    net = Network(V, ControlParams(turn_legs=4))
    got = drive(net, [roomy, roomy + rear, close, roomy + rear, close])
    rev = ("turn_around", -1.0, pytest.approx(-kmax))
    fwd = ("turn_around", 1.0, pytest.approx(kmax))
    assert got[:4] == [rev, fwd, rev, fwd]  # four legs
    assert got[4][0] != "turn_around" and net.turn.turns == 1  # and no fifth
    # the forward leg swings the heading towards the point, as the reverse leg does
    for speed, k in ((-0.4, -kmax), (0.4, kmax)):
        car = Vehicle(CFG)
        car.state = VehicleState(0.0, 0.0, 0.0, 0.0, *car.wheel_angles(k))
        car.command(speed, k)
        for _ in range(50):
            car.step(0.02)
        assert car.state.yaw > 0.15
    # reversing alone: the first block ends the turn
    got = drive(Network(V, ControlParams(turn_legs=1)), [roomy, roomy + rear])
    assert got[0] == rev and got[1][0] != "turn_around"
    # no room for a forward leg: the turn ends too
    got = drive(Network(V, ControlParams(turn_legs=4)), [tight, tight + rear])
    assert got[0] == rev and got[1][0] != "turn_around"
    # the bumper meets a rock on a forward leg: the back-off ends the turn, which does not
    # come back when the back-off is over
    from undergrowth.sim.contact import BumperReading

    net = Network(V, ControlParams(turn_legs=4))
    assert drive(net, [roomy, roomy + rear]) == [rev, fwd]
    hard = BumperReading(0.06, True, (V.front_x + 0.05, 0.0), "rock", False)
    d = net.step(perceive(*roomy, path_bearing=behind, speed=0.4, t=0.3, bumper=hard))
    assert d.mode == "back_off" and not net.turn.active


def test_the_turn_around_goes_on_while_the_forward_turn_is_still_blocked():
    """The point within turn_done_deg ends the turn only once the tightest forward turn
    towards it is free: else the evasion turns the other way and the point falls behind
    again (the robot rocked to and fro before a ditch's end)."""
    wall = [(1.0, y, 3, 1.0) for y in np.arange(-1.0, 2.01, 0.2)]
    net = Network(V)
    assert net.step(perceive(*wall, path_bearing=math.radians(150.0), speed=0.0)).mode == (
        "turn_around"
    )
    ahead = math.radians(ControlParams().turn_done_deg - 30.0)
    d = net.step(perceive(*wall, path_bearing=ahead, speed=-0.4, t=0.1))
    assert d.mode == "turn_around"  # within turn_done_deg, the forward turn still blocked
    d = net.step(perceive(path_bearing=ahead, speed=-0.4, t=0.2))
    assert d.mode != "turn_around"  # and free


def test_no_turn_around_that_would_swing_the_front_into_a_trunk():
    """Reversing on the tightest turn swings the front out: a trunk beside the front-left
    corner, which the forward turn leaves alone, stops the turn-around from starting."""
    wall = [(1.0, y, 3, 1.0) for y in np.arange(-1.0, 2.01, 0.2)]
    hw = 0.5 * V.width
    trunk = [(0.2, hw + 0.15, 3, 1.0), (0.4, hw + 0.15, 3, 1.0)]
    behind = math.radians(150.0)
    assert Network(V).step(perceive(*wall, path_bearing=behind)).mode == "turn_around"
    d = Network(V).step(perceive(*wall, *trunk, path_bearing=behind))
    assert d.mode != "turn_around"


def test_backing_off_never_swings_a_side_into_what_stands_beside_it():
    """A retrace that turns (the way came round a bend) swings the rear to one side: with a
    field close beside the rear on that side, the back-off goes straight back instead; with
    a field behind the rear's other corner too, which backing straight brings beside the
    body, it ends. Without backoff_sides it retraces. (The control's virtual sensors: rear
    lanes of 0.2 m, as ``control_config`` makes them.)"""
    from undergrowth.control.vehicle import control_config

    regions = Pipeline(control_config(CFG, ControlParams())).regions

    def seen(*obstacles, track):
        a = np.array(obstacles, dtype=float).reshape(-1, 4)
        maps = fill_sectors(regions, a[:, :2], a[:, 2].astype(np.uint8),
                            a[:, 3].astype(np.float32), np.eye(4), V)  # fmt: skip
        return Perception(maps, path_distance=3.0, goal_distance=20.0, track=track)

    th = np.linspace(0.0, 1.2, 25)
    came = np.column_stack([-4.0 * np.sin(th), 4.0 - 4.0 * np.cos(th)])[::-1]  # bend left
    back = BackOff(V)
    back.remaining = 2.5
    k = back.evaluate(seen(track=came)).u.curvature
    assert k > 0.1  # retracing the bend: reversing at k > 0 swings the rear left
    hw, rear = 0.5 * V.width, V.front_x - V.length
    left_rear = (rear + 0.1, hw + 0.03, 3, 1.0)
    st = back.evaluate(seen(left_rear, track=came))
    assert st.a == 1.0 and st.u.curvature == 0.0  # straight back
    behind_right = (rear - 0.1, -(hw + 0.05), 3, 1.0)
    assert back.evaluate(seen(left_rear, behind_right, track=came)).a == 0.0
    off = BackOff(V, ControlParams(backoff_sides=0.0))
    off.remaining = 2.5
    assert off.evaluate(seen(left_rear, track=came)).u.curvature == pytest.approx(k)


def test_a_back_off_blocked_straight_back_reverses_on_the_turn_that_stays_free():
    """A field just behind the rear's left corner blocks backing straight (and the retrace of
    a straight track): the back-off reverses on the tightest turn that swings the rear away
    from it, for as far as that turn's body sweep is free, holds that turn, and the body,
    driven along it in the vehicle model, never covers the field. With the field behind the
    rear's middle, which every turn's rear meets, or with backoff_arcs=0, it ends at once.
    Both turns free, it takes the one that swings the heading towards the path. (A robot
    stopped with a field 0.3 m behind its rear stood still until the drive stalled.)"""
    from undergrowth.control.vehicle import Vehicle, VehicleState, control_config

    regions = Pipeline(control_config(CFG, ControlParams())).regions

    def seen(*obstacles, path_bearing=0.0):
        a = np.array(obstacles, dtype=float).reshape(-1, 4)
        maps = fill_sectors(regions, a[:, :2], a[:, 2].astype(np.uint8),
                            a[:, 3].astype(np.float32), np.eye(4), V)  # fmt: skip
        return Perception(maps, path_bearing=path_bearing, path_distance=3.0,
                          goal_distance=20.0, track=came)  # fmt: skip

    came = np.column_stack([-np.arange(3.0, -0.01, -0.2), np.zeros(16)])  # straight, oldest first
    hw, rear, kmax = 0.5 * V.width, V.front_x - V.length, BackOff(V).max_curvature
    corner = (rear - 0.2, hw - 0.1, 3, 1.0)
    for bearing in (1.0, -1.0):  # the field decides, whatever the path's side
        back = BackOff(V)
        back.remaining = 2.5
        st = back.evaluate(seen(corner, path_bearing=bearing))
        assert st.a == 1.0 and st.u.speed < 0.0 and st.u.curvature == pytest.approx(-kmax)
        assert back.evaluate(seen(corner, path_bearing=-bearing)).u == st.u  # held
    car = Vehicle(CFG)
    car.state = VehicleState(0.0, 0.0, 0.0, 0.0, *car.wheel_angles(st.u.curvature))
    car.command(st.u.speed, st.u.curvature)
    for _ in range(150):  # 1.2 m
        car.step(0.02)
        c, s = math.cos(car.state.yaw), math.sin(car.state.yaw)
        dx, dy = corner[0] - car.state.x, corner[1] - car.state.y
        x, y = c * dx + s * dy, -s * dx + c * dy  # the field in the vehicle frame
        assert not (rear <= x <= V.front_x and abs(y) <= hw), (car.state, x, y)
    assert car.state.yaw > 0.5  # reversing at k < 0 swung the heading left a good way
    middle = BackOff(V)
    middle.remaining = 2.5
    assert middle.evaluate(seen((rear - 0.2, 0.0, 3, 1.0))).a == 0.0
    assert middle.remaining == 0.0
    off = BackOff(V, ControlParams(backoff_arcs=0.0))
    off.remaining = 2.5
    assert off.evaluate(seen(corner)).a == 0.0
    for bearing in (1.0, -1.0):  # nothing behind: the turn towards the path comes first
        k, _ = BackOff(V)._free_arc(seen(path_bearing=bearing))
        car = Vehicle(CFG)
        car.state = VehicleState(0.0, 0.0, 0.0, 0.0, *car.wheel_angles(k))
        car.command(-0.4, k)
        for _ in range(50):
            car.step(0.02)
        assert car.state.yaw * bearing > 0.15


def test_a_back_off_reverses_no_further_than_the_way_the_robot_came():
    """1.2 m of track behind the robot: the back-off ends after 1.2 m, not backoff_distance;
    no track at all (at the start): it does not reverse into the ground nobody saw."""
    net = Network(V)
    track = np.column_stack([-np.arange(1.2, -0.01, -0.2), np.zeros(7)])  # oldest first
    net.step(perceive(bumper=_Bumper(True), speed=0.05, t=0.0, track=track))
    assert net.back.remaining == pytest.approx(1.2, abs=1e-6)
    net = Network(V)
    net.step(perceive(bumper=_Bumper(True), speed=0.05, t=0.0, track=np.zeros((0, 2))))
    d = net.step(perceive(bumper=_Bumper(False), speed=0.0, t=0.1, track=np.zeros((0, 2))))
    assert net.back.remaining == 0.0 and d.mode != "back_off"

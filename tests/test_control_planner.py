"""The navigation layer's route planner (control/planner.py) on grids made in code."""

import math

import numpy as np
import pytest

from undergrowth.control.planner import Grid, distance_cells, plan


def _wall(x: float, y0: float, y1: float, step: float = 0.1) -> np.ndarray:
    ys = np.arange(y0, y1 + 1e-9, step)
    return np.column_stack([np.full(len(ys), x), ys])


def _min_distance(route: np.ndarray, pts: np.ndarray) -> float:
    d = np.hypot(route[:, None, 0] - pts[None, :, 0], route[:, None, 1] - pts[None, :, 1])
    return float(d.min())


def test_distance_cells_counts_chamfer_steps_to_the_nearest_critical_cell():
    g = np.zeros((9, 9), bool)
    g[4, 4] = True
    d = distance_cells(g, 10)
    assert d[4, 4] == 0 and d[4, 7] == 3 and d[0, 4] == 4
    assert d[5, 5] == pytest.approx(math.sqrt(2))
    assert distance_cells(g, 2)[0, 0] == 2  # capped at the limit


def test_the_route_goes_through_the_gap_in_a_wall_and_keeps_its_clearance():
    wall = np.vstack([_wall(5.0, -10.0, 1.0), _wall(5.0, 3.5, 10.0)])  # gap y in (1, 3.5)
    grid = Grid.from_points(wall, (5.0, 0.0), 10.0, 0.2)
    route = plan(grid, (0.0, 0.0), (10.0, 0.0), clearance=0.9)
    assert route is not None
    assert np.hypot(*(route[-1] - (10.0, 0.0))) < 0.2
    crossing = route[np.argmin(np.abs(route[:, 0] - 5.0))]
    assert 1.0 + 0.9 <= crossing[1] <= 3.5 - 0.9 + 0.2
    assert _min_distance(route, wall) >= 0.9 - 0.15  # cell centres: within half a cell


def test_an_unreachable_target_gives_the_reachable_cell_nearest_it():
    ring = np.array([(10 + 1.5 * math.cos(a), 1.5 * math.sin(a))
                     for a in np.linspace(0, 2 * math.pi, 200)])  # fmt: skip
    grid = Grid.from_points(ring, (5.0, 0.0), 10.0, 0.2)
    route = plan(grid, (0.0, 0.0), (10.0, 0.0), clearance=0.9)
    assert route is not None
    end = np.hypot(*(route[-1] - (10.0, 0.0)))
    assert 1.5 + 0.9 - 0.2 <= end <= 1.5 + 0.9 + 0.4  # at the edge of the ring's blocked zone


def test_a_boxed_in_start_leaves_through_the_cheapest_way_out():
    grid = Grid.from_points([(0.5, 0.0)], (0.0, 0.0), 5.0, 0.2)
    route = plan(grid, (0.0, 0.0), (-4.0, 0.0), clearance=0.9)
    assert route is not None and route[-1][0] < -3.5


def test_the_fence_keeps_the_route_inside_the_operating_area():
    wall = _wall(5.0, -2.0, 10.0)  # only a way round below, and the fence cuts it at y = -1
    grid = Grid.from_points(wall, (5.0, 0.0), 10.0, 0.2, fence=(-10.0, 20.0, -1.0, 20.0))
    route = plan(grid, (0.0, 0.0), (10.0, 0.0), clearance=0.9)
    assert route is not None
    assert route[:, 1].min() >= -1.0 + 0.9 - 0.15
    assert route[-1][0] < 5.0  # no way past the wall inside the fence: it ends before it
    free = Grid.from_points(wall, (5.0, 0.0), 10.0, 0.2)
    round_it = plan(free, (0.0, 0.0), (10.0, 0.0), clearance=0.9)
    assert round_it[:, 1].min() < -2.0 and round_it[-1][0] > 9.5


def test_tactile_cells_are_gone_round_where_there_is_room_and_crossed_where_not():
    rock = np.array([(5.0 + dx, dy) for dx in (-0.1, 0.1) for dy in (-0.1, 0.1)])
    grid = Grid.from_points(np.zeros((0, 2)), (5.0, 0.0), 10.0, 0.2, tactile_xy=rock)
    route = plan(grid, (0.0, 0.0), (10.0, 0.0), clearance=0.9)
    assert _min_distance(route, rock) >= 0.9 - 0.15  # round the rock, not over it
    hedge = _wall(5.0, -10.0, 10.0)  # tactile all the way across: test it with the bumper
    grid = Grid.from_points(np.zeros((0, 2)), (5.0, 0.0), 10.0, 0.2, tactile_xy=hedge)
    route = plan(grid, (0.0, 0.0), (10.0, 0.0), clearance=0.9)
    assert np.hypot(*(route[-1] - (10.0, 0.0))) < 0.2
    assert np.abs(route[:, 1]).max() < 1.0  # straight through, no pointless detour


def test_a_tight_gap_is_taken_only_when_going_round_is_far_longer():
    # a wall across y in [-8, 8] with a 2.0 m gap at y = 0: 0.9 m clearance passes it (the
    # centre line 0.1 m clear), the comfort zone (1.2 m) does not
    wall = np.vstack([_wall(5.0, -8.0, -1.0), _wall(5.0, 1.0, 8.0)])
    grid = Grid.from_points(wall, (5.0, 0.0), 10.0, 0.2)
    tight = plan(grid, (0.0, 0.0), (10.0, 0.0), clearance=0.9)
    assert np.abs(tight[np.argmin(np.abs(tight[:, 0] - 5.0))][1]) < 0.3  # through the gap
    roomy = plan(grid, (0.0, 0.0), (10.0, 0.0), clearance=0.9, comfort=1.2)
    assert np.abs(roomy[:, 1]).max() > 8.0 + 1.2 - 0.2  # round the wall's end instead
    assert _min_distance(roomy, wall) >= 1.2 - 0.15
    long_wall = np.vstack([_wall(5.0, -9.8, -1.0), _wall(5.0, 1.0, 9.8)])
    grid = Grid.from_points(long_wall, (5.0, 0.0), 10.0, 0.2)
    squeeze = plan(grid, (0.0, 0.0), (10.0, 0.0), clearance=0.9, comfort=1.2)
    assert np.hypot(*(squeeze[-1] - (10.0, 0.0))) < 0.2  # no way round: the gap after all
    assert np.abs(squeeze[:, 1]).max() < 0.5


def test_routes_are_made_of_neighbouring_cells():
    wall = _wall(5.0, -3.0, 3.0)
    grid = Grid.from_points(wall, (5.0, 0.0), 10.0, 0.2)
    route = plan(grid, (0.0, 0.0), (10.0, 0.0), clearance=0.9)
    steps = np.hypot(*np.diff(route, axis=0).T)
    assert np.all(steps <= 0.2 * math.sqrt(2) + 1e-6) and np.all(steps > 0)


def test_the_truth_system_sees_what_no_sensor_sees():
    from undergrowth import Config, sim
    from undergrowth.control.perception import make_perception

    world = sim.load_scenario({
        "name": "rock_behind_trunk", "extent": [-5, 20, -8, 8],
        "objects": [{"type": "trunk", "center": [5.0, 0.0], "radius": 0.3, "height": 3.0},
                    {"type": "rock", "center": [7.0, 0.0], "size": [0.5, 0.5, 0.4]}],
        "start": {"position": [0, 0], "yaw_deg": 0}, "goal": [15, 0],
    })  # fmt: skip
    truth = make_perception("truth", Config(), world)
    truth.update(None, np.eye(4), np.eye(4), None, 0.0)  # no scan needed
    crit, tact = truth.route_cells()
    assert len(crit) and np.all(np.hypot(crit[:, 0] - 5.0, crit[:, 1]) < 0.5)  # the trunk
    assert len(tact) and np.all(np.hypot(tact[:, 0] - 7.0, tact[:, 1]) < 0.5)  # the rock behind
    front = truth.sensors["front/critical"]
    k = int(np.argmin(np.abs(front.angles)))
    assert front.distance[k] == pytest.approx(5.0 - 0.3 - 0.4, abs=0.25)  # footprint to bark


def test_the_slow_cells_are_the_grass_for_truth_and_ours():
    """``slow_cells`` (what route_slow_cost charges for): the truth system's are the grass
    patch's cells and nothing else; ours, after a scan of the patch from its edge, lie in
    the patch."""
    from undergrowth import Config, sim
    from undergrowth.control.perception import make_perception

    world = sim.load_scenario({
        "name": "grass_patch", "extent": [-5, 20, -8, 8],
        "objects": [{"type": "grass", "area": {"center": [6.0, 0.0], "radius": 1.5},
                     "height": 0.5}],
        "start": {"position": [0, 0], "yaw_deg": 0}, "goal": [15, 0],
    })  # fmt: skip
    truth = make_perception("truth", Config(), world)
    truth.update(None, np.eye(4), np.eye(4), None, 0.0)
    slow = truth.slow_cells()
    assert len(slow) > 100 and np.all(np.hypot(slow[:, 0] - 6.0, slow[:, 1]) < 1.6)
    ours = make_perception("ours", world.config, world)
    pose = world.vehicle_pose(3.0, 0.0, 0.0)
    mount = world.sensor_pose(pose)
    s = sim.sensor("hdl64")
    scan = world.scan(s, mount, 0.0)
    ours.update(scan, pose, mount, scan.column, 0.0)
    mine = ours.slow_cells()
    assert len(mine) > 5 and np.mean(np.hypot(mine[:, 0] - 6.0, mine[:, 1]) < 1.8) > 0.9


class _Cells:
    """A perception for the Router: fixed critical cells, and optionally fields to test with
    the bumper (tactile) and grass (slow); none by default."""

    def __init__(self, critical=(), tactile=(), slow=()):
        def xy(cells):
            return np.asarray(cells, dtype=float).reshape(-1, 2)

        self.critical, self.tactile, self.slow = xy(critical), xy(tactile), xy(slow)

    def route_cells(self):
        return self.critical, self.tactile

    def slow_cells(self):
        return self.slow


def test_the_route_keeps_its_side_of_an_obstacle_when_both_sides_cost_about_the_same():
    from undergrowth.control.loop import PathSensor, Router
    from undergrowth.control.vehicle import ControlParams

    disc = np.array([(8.0 + 0.8 * math.cos(a), 0.8 * math.sin(a))
                     for a in np.linspace(0, 2 * math.pi, 60)])  # fmt: skip
    world = _Cells(disc)

    def side(router):
        way = router.route.w
        return np.sign(way[np.argmin(np.abs(way[:, 0] - 8.0))][1])

    for keep, expect in ((0.5, 1.0), (0.0, -1.0)):
        trail = PathSensor(np.array([(0.0, 0.0), (40.0, 0.0)]), 3.0)
        router = Router(ControlParams(route_keep=keep), trail)
        router.replan(world, 1.0, 0.5)  # left of the trail: round the left side
        assert router.route is not None and side(router) == 1.0
        router.replan(world, 1.0, -0.5)  # now right of it
        assert side(router) == expect  # kept (hysteresis), or flipped without it


def test_route_tactile_cost_sets_how_far_the_route_goes_round_what_it_would_test():
    """A stand of tall grass 6 m deep and 10 m wide across the trail, which the map holds as
    fields to test every metre (what tall grass seen from afar gives). Going round it leaves
    the trail's corridor; crossing it costs route_tactile_cost per metre more. At 8 the route
    goes round; at 2 it crosses, and a single rock beside the way is still gone round."""
    from undergrowth.control.loop import PathSensor, Router
    from undergrowth.control.vehicle import ControlParams

    xs, ys = np.meshgrid(np.arange(7.0, 13.01, 1.0), np.arange(-5.0, 5.01, 1.0))
    stand = np.column_stack([xs.ravel(), ys.ravel()])

    def route(cost, tactile):
        trail = PathSensor(np.array([(0.0, 0.0), (40.0, 0.0)]), 3.0)
        router = Router(ControlParams(route_tactile_cost=cost), trail)
        router.replan(_Cells(tactile=tactile), 0.0, 0.0, 0.0)
        assert router.route is not None
        return router.route.w

    def off_trail(way):  # [m] the least, crossing the stand's depth
        return float(np.abs(way[(way[:, 0] > 7.0) & (way[:, 0] < 13.0), 1]).min())

    assert off_trail(route(8.0, stand)) > 5.0  # round the stand
    assert off_trail(route(2.0, stand)) < 1.0  # through it
    rock = np.array([(10.0, 0.0)])
    assert _min_distance(route(2.0, rock), rock) >= 0.9 - 0.15  # but round a lone rock


def test_the_route_pays_for_leaving_behind_the_robot():
    """A wall across the trail, 1.5 m ahead of the robot's track, with a way round each end.
    The robot stands a little north of the trail but drives south along the wall: the northern
    way is shorter on the grid, the southern one needs no turning round. With route_turn_cost
    the route goes on the way the robot faces; without it, it turns back north."""
    from undergrowth.control.loop import PathSensor, Router, _turn_weight
    from undergrowth.control.planner import Grid
    from undergrowth.control.vehicle import ControlParams

    world = _Cells(np.array([(5.0, y) for y in np.linspace(-3.0, 3.0, 61)]))

    def end_passed(cost, y0, yaw):
        trail = PathSensor(np.array([(0.0, 0.0), (40.0, 0.0)]), 3.0)
        router = Router(ControlParams(route_keep=0.0, route_turn_cost=cost), trail)
        router.replan(world, 3.5, y0, yaw)
        way = router.route.w
        return np.sign(way[np.argmin(np.abs(way[:, 0] - 5.0))][1])

    south = -math.pi / 2
    for y0 in (0.3, 0.6, 1.0, 1.5):
        assert end_passed(0.0, y0, south) == 1.0  # the shorter way, behind the robot
        assert end_passed(3.0, y0, south) == -1.0  # on the way it faces
        assert end_passed(3.0, y0, None) == 1.0  # no heading, no cost
        assert end_passed(3.0, y0, math.pi / 2) == 1.0  # facing north: north it is
    # the weight: 0 ahead, 1/2 beside, 1 behind, nothing beyond the radius
    grid = Grid.from_points(np.zeros((0, 2)), (0.0, 0.0), 5.0)
    w = _turn_weight(grid, 0.1, 0.1, 0.0, 2.0)
    for (x, y), expect in (((1.1, 0.1), 0.0), ((0.1, 1.1), 0.5), ((-0.9, 0.1), 1.0),
                           ((-2.5, 0.1), 0.0), ((0.1, -1.9), 0.5)):  # fmt: skip
        assert w[grid.cell(x, y)] == pytest.approx(expect, abs=0.02)


def test_the_route_goes_round_grass_when_that_is_short_and_through_it_when_not():
    """A grass patch on the trail 6 m ahead: 4 m long, 3 m wide to the north of the trail's
    line but 1 m to the south. With route_slow_cost the route goes round its southern edge (a
    short way round); without it, straight through. A patch 20 m wide both ways is crossed
    either way: round it is far longer than its extra cost."""
    from undergrowth.control.loop import PathSensor, Router
    from undergrowth.control.vehicle import ControlParams

    def cells(x0, x1, y0, y1):
        g = np.mgrid[x0:x1:0.2, y0:y1:0.2].reshape(2, -1).T
        return g + 0.1

    def route(slow, cost):
        trail = PathSensor(np.array([(0.0, 0.0), (40.0, 0.0)]), 3.0)
        router = Router(ControlParams(route_keep=0.0, route_slow_cost=cost), trail)
        router.replan(_Cells(slow=slow), 0.0, 0.0, 0.0)
        w = router.route.w
        return w[(w[:, 0] > 6.5) & (w[:, 0] < 9.5)]

    narrow = cells(6.0, 10.0, -1.0, 3.0)
    through = route(narrow, 0.0)
    assert np.all(np.abs(through[:, 1]) < 0.3)
    round_it = route(narrow, 1.0)
    assert np.all(round_it[:, 1] < -1.0)  # south of the patch
    wide = cells(6.0, 10.0, -10.0, 10.0)
    assert np.all(np.abs(route(wide, 1.0)[:, 1]) < 0.3)


def test_a_place_the_robot_backed_off_from_twice_moves_the_route_away_from_it():
    """One back-off leaves the route where it was (the contact's mark is the answer); a second
    at the same place makes the route pay for passing it, and it takes another line."""
    from undergrowth.control.loop import PathSensor, Router, _failure_cost
    from undergrowth.control.planner import Grid
    from undergrowth.control.vehicle import ControlParams

    disc = np.array([(8.0 + 0.8 * math.cos(a), 0.8 * math.sin(a))
                     for a in np.linspace(0, 2 * math.pi, 60)])  # fmt: skip
    world = _Cells(disc)

    def passing(router, x, y):  # [m] the route's nearest approach to (x, y)
        return float(np.min(np.hypot(router.route.w[:, 0] - x, router.route.w[:, 1] - y)))

    trail = PathSensor(np.array([(0.0, 0.0), (40.0, 0.0)]), 3.0)
    router = Router(ControlParams(), trail)
    router.replan(world, 1.0, 0.5)
    way = router.route.w
    y = float(way[np.argmin(np.abs(way[:, 0] - 8.0))][1])  # where it passes the disc
    assert y > 1.0  # round the left side
    router.note_failure(8.0, y)  # stuck there
    router.replan(world, 1.0, 0.5)
    assert passing(router, 8.0, y) < 0.2  # the same line
    router.note_failure(8.0, y + 0.1)  # and again
    router.replan(world, 1.0, 0.5)
    assert passing(router, 8.0, y) > 0.9  # another line
    unpaid = Router(ControlParams(fail_cost=0.0), trail)
    unpaid.failures = list(router.failures)
    unpaid.replan(world, 1.0, 0.5)
    assert passing(unpaid, 8.0, y) < 0.2
    # the cost: 1 at the repeated failure, falling to 0 at fail_radius, nothing far away
    grid = Grid.from_points(disc, (8.0, 0.0), 5.0)
    cost = _failure_cost(grid, router.failures, 1.5)
    assert cost[grid.cell(8.0, y + 0.1)] == pytest.approx(1.0, abs=0.1)
    assert cost[grid.cell(8.0, -y)] == 0.0
    assert _failure_cost(grid, [(7.0, 1.3), (12.0, 1.3)], 1.5).max() == 0.0  # two places


def test_trail_progress_moves_on_after_a_detour_wide_of_the_trail():
    """A robot that left the trail for a wide detour and rejoins it near its end: progress
    must reach the end, not stay at the corner where the detour began (the nearest point
    then lies beyond the 6 m search stretch of every segment)."""
    from undergrowth.control.loop import PathSensor

    trail = PathSensor(np.array([(0.0, 0.0), (24.0, 0.0), (32.0, 3.0), (40.0, 0.0)]), 3.0)
    for x in np.arange(0.0, 24.1, 0.5):
        trail.project(np.array([x, 0.0]))
    assert trail.s == pytest.approx(24.0)
    trail.project(np.array([28.0, 12.0]))  # far off the trail
    for _ in range(10):  # back at the trail, 2 m before its end
        trail.project(np.array([38.0, 0.75]))
    assert trail.s == pytest.approx(trail.length - math.hypot(2.0, 0.75), abs=0.05)


def test_trail_progress_does_not_jump_to_a_later_pass_near_the_robot():
    """A trail that comes back past its start (a loop): progress stays on the first pass."""
    from undergrowth.control.loop import PathSensor

    trail = PathSensor(np.array([(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.5, 10.0),
                                 (0.5, 0.5)]), 3.0)  # fmt: skip
    for x in np.arange(0.0, 3.1, 0.25):
        trail.project(np.array([x, 0.3]))
    assert trail.s == pytest.approx(3.0)
    assert list(np.diff([trail.project(np.array([x, 0.3])) for x in (3.5, 4.0)])) == [0.5]


# The sweeps the planner used before the C++ wavefront: the reference it must equal exactly.
_STEPS = [(dr, dc, math.sqrt(2.0) if dr and dc else 1.0)
          for dr in (-1, 0, 1) for dc in (-1, 0, 1) if dr or dc]  # fmt: skip


def _sweep_reference(d: np.ndarray, cost: np.ndarray) -> np.ndarray:
    ny, nx = d.shape
    while True:
        best = d
        for dr, dc, step in _STEPS:
            shifted = np.full_like(d, np.inf)
            rs, re, cs, ce = max(0, -dr), min(ny, ny - dr), max(0, -dc), min(nx, nx - dc)
            shifted[rs:re, cs:ce] = d[rs + dr : re + dr, cs + dc : ce + dc]
            best = np.minimum(best, shifted + step * cost)
        if np.array_equal(best, d):
            return d
        d = best


@pytest.mark.parametrize("seed", range(6))
def test_the_wavefront_equals_sweeping_until_nothing_changes(seed):
    from undergrowth import _core

    rng = np.random.default_rng(seed)
    ny, nx = rng.integers(1, 40, size=2)
    cost = rng.uniform(0.0, 3.0, (ny, nx)).round(int(rng.integers(0, 4)))  # ties too
    cost[rng.random((ny, nx)) < 0.25] = np.inf  # blocked cells
    d = np.full((ny, nx), np.inf)
    for _ in range(int(rng.integers(1, 4))):  # one or more sources, with their own start costs
        d[rng.integers(ny), rng.integers(nx)] = float(rng.integers(0, 3))
    got = _core.relax_wavefront(d, cost)
    want = _sweep_reference(d, cost)
    assert np.array_equal(got, want)  # bit for bit, inf where unreachable
    assert np.array_equal(d[np.isfinite(d)], np.minimum(d, got)[np.isfinite(d)])  # d untouched
    # stopped at a limit: exact below it, at least the limit elsewhere
    limit = float(np.median(want[np.isfinite(want)]))
    capped = _core.relax_wavefront(d, cost, limit)
    below = want < limit
    assert np.array_equal(capped[below], want[below])
    assert np.all(capped[~below] >= limit)
    assert np.array_equal(np.minimum(capped, limit), np.minimum(want, limit))


def test_the_wavefront_names_bad_input():
    from undergrowth import _core

    d = np.zeros((3, 4))
    with pytest.raises(ValueError, match="shape"):
        _core.relax_wavefront(d, np.ones((4, 3)))
    with pytest.raises(ValueError, match=r"cost: must be >= 0 or inf, got -1 at row 1, column 2"):
        cost = np.ones((3, 4))
        cost[1, 2] = -1.0
        _core.relax_wavefront(d, cost)
    with pytest.raises(ValueError, match="cost.*nan"):
        _core.relax_wavefront(d, np.full((3, 4), np.nan))
    with pytest.raises(ValueError, match="d: must be a number or"):
        _core.relax_wavefront(np.full((3, 4), -np.inf), np.ones((3, 4)))
    with pytest.raises(ValueError, match="limit: must be a number or"):
        _core.relax_wavefront(d, np.ones((3, 4)), np.nan)


def test_the_widest_passage_through_a_gap_is_half_the_gap():
    from undergrowth.control.planner import widest_passage

    res = 0.1
    blocked = np.zeros((101, 101), bool)  # y = row * 0.1, x = column * 0.1
    blocked[:40, 50] = True  # a wall at x = 5 with a gap of cells 40..59 (rows)
    blocked[60:, 50] = True
    got = widest_passage(blocked, res, (50, 5), (50, 95))
    # the gap's middle row is 1.0 m (10 cells) from both ends of the wall
    assert got == pytest.approx(1.0, abs=1e-6)
    narrower = blocked.copy()
    narrower[40:45, 50] = True  # the gap shrinks from below: 15 cells, a row 0.7-0.8 m off
    assert 0.7 <= widest_passage(narrower, res, (50, 5), (50, 95)) < got
    closed = blocked.copy()
    closed[:, 50] = True
    assert widest_passage(closed, res, (50, 5), (50, 95)) == 0.0
    open_grid = np.zeros((101, 101), bool)
    assert widest_passage(open_grid, res, (50, 5), (50, 95), limit=2.0) == pytest.approx(2.0)
    # a start already close to the wall caps the passage at its own clearance
    assert widest_passage(blocked, res, (20, 47), (50, 95)) == pytest.approx(0.3, abs=1e-6)


def test_the_widest_passage_names_bad_input():
    from undergrowth.control.planner import widest_passage

    grid = np.zeros((10, 10), bool)
    with pytest.raises(ValueError, match="outside the grid"):
        widest_passage(grid, 0.1, (0, 0), (10, 3))
    with pytest.raises(ValueError, match="resolution"):
        widest_passage(grid, 0.0, (0, 0), (5, 5))
    with pytest.raises(ValueError, match="2-D"):
        widest_passage(np.zeros(5, bool), 0.1, (0, 0), (1, 1))


def _ditch_world(gap: float, log: bool = False):
    from undergrowth import sim

    # a ditch across the world at x = 10 but for a gap of `gap` [m] (its ends) about y = 0
    spec = {
        "name": "ditch_gap", "extent": [-5, 25, -10, 10],
        "features": [
            {"type": "ditch", "points": [[10, -11], [10, -0.5 * gap]], "width": 1.0, "depth": 1.0},
            {"type": "ditch", "points": [[10, 0.5 * gap], [10, 11]], "width": 1.0, "depth": 1.0},
        ],
        "objects": [{"type": "log", "start": [15, -10], "end": [15, 10], "radius": 0.2}]
        if log else [],
        "start": {"position": [0, 0], "yaw_deg": 0}, "goal": [20, 0],
    }  # fmt: skip
    return sim.load_scenario(spec)


def test_a_course_passage_is_measured_on_the_truth_map():
    from undergrowth.control.evaluate import course_passage

    wide, narrow = course_passage(_ditch_world(4.0)), course_passage(_ditch_world(1.0))
    # the way between the ditch's ends: half the gap less the ends' rounding (half the width)
    assert wide["passage_m"] == pytest.approx(0.5 * (4.0 - 1.0), abs=0.1)
    assert narrow["passage_m"] < 0.7 < wide["passage_m"]  # RAVON's half width: 0.7 m
    assert wide["passage_tactile_m"] == wide["passage_m"]  # nothing tactile on the way
    # a log across the whole world is tactile, not critical: it closes only the second
    logged = course_passage(_ditch_world(4.0, log=True))
    assert logged["passage_m"] == wide["passage_m"] and logged["passage_tactile_m"] == 0.0
    closed = course_passage(_ditch_world(0.0))
    assert closed["passage_m"] == 0.0

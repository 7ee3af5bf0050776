"""RAVON's kinematics against the analytic turning radius, parallel steering, limits; the
bumper against rigid and flexible objects."""

import math

import numpy as np
import pytest

import undergrowth as ug
from undergrowth.control.vehicle import ControlParams, Vehicle, VehicleState, wheelbase

CFG = ug.Config()


def circle_through(points):
    """Centre and radius of the circle through three points."""
    (ax, ay), (bx, by), (cx, cy) = points
    d = 2 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by))
    ux = (
        (ax**2 + ay**2) * (by - cy) + (bx**2 + by**2) * (cy - ay) + (cx**2 + cy**2) * (ay - by)
    ) / d
    uy = (
        (ax**2 + ay**2) * (cx - bx) + (bx**2 + by**2) * (ax - cx) + (cx**2 + cy**2) * (bx - ax)
    ) / d
    return np.array([ux, uy]), math.hypot(ax - ux, ay - uy)


def settled(vehicle, speed, curvature, crab=0.0, seconds=4.0, dt=0.01):
    vehicle.command(speed, curvature, crab)
    for _ in range(int(seconds / dt)):
        vehicle.step(dt)
    return vehicle


@pytest.mark.parametrize("df_deg, dr_deg", [(20.0, -20.0), (15.0, -5.0), (-25.0, 10.0)])
def test_turning_radius_is_l_over_tan_df_minus_tan_dr(df_deg, dr_deg):
    v = Vehicle(CFG)
    L = wheelbase(CFG)  # noqa: N806 (the paper's symbols)
    df, dr = math.radians(df_deg), math.radians(dr_deg)
    v.state = VehicleState(u=1.0, df=df, dr=dr)
    v._u_target, v._df_target, v._dr_target = 1.0, df, dr
    R = L / (math.tan(df) - math.tan(dr))  # noqa: N806
    assert v.turning_radius() == pytest.approx(R)
    xs = []
    for _ in range(300):
        xs.append((v.state.x, v.state.y))
        v.step(0.01)
    # the front axle's middle runs on a circle about the ICR at (-L tan df / (tan df - tan dr), R)
    centre, radius = circle_through([xs[0], xs[150], xs[299]])
    icr = np.array([-L * math.tan(df) / (math.tan(df) - math.tan(dr)), R])
    assert centre == pytest.approx(icr, abs=1e-6)
    assert radius == pytest.approx(math.hypot(*icr), rel=1e-6)
    # yaw rate u (tan df - tan dr) / L
    assert v.state.yaw == pytest.approx(3.0 * (math.tan(df) - math.tan(dr)) / L, rel=1e-9)


def test_normal_steering_turns_both_axles_oppositely_and_follows_the_curvature():
    v = settled(Vehicle(CFG), 1.0, 0.3)
    assert v.state.df == pytest.approx(-v.state.dr)
    assert v.curvature() == pytest.approx(0.3)
    assert v.turning_radius() == pytest.approx(1 / 0.3)


def test_parallel_steering_moves_sideways_without_turning():
    v = settled(Vehicle(CFG), 1.0, 0.0, crab=math.radians(15.0))
    assert v.state.df == pytest.approx(v.state.dr)
    y0, x0 = v.state.y, v.state.x
    for _ in range(100):
        v.step(0.01)
    assert v.state.yaw == pytest.approx(0.0, abs=1e-12)
    assert math.atan2(v.state.y - y0, v.state.x - x0) == pytest.approx(math.radians(15.0))


def test_speed_acceleration_and_steering_limits():
    p = ControlParams()
    v = Vehicle(CFG, p)
    v.command(10.0, 0.0)
    v.step(0.5)
    assert v.state.u == pytest.approx(p.max_accel * 0.5)
    settled(v, 10.0, 0.0, seconds=5.0)
    assert v.state.u == pytest.approx(CFG.vehicle.max_speed)  # config's top speed
    v.command(2.0, 100.0)
    assert abs(v._df_target) == pytest.approx(math.radians(p.max_steer_deg))
    v.command(0.0, 0.0)
    v.step(0.1)
    assert v.state.u == pytest.approx(2.0 - p.max_decel * 0.1)
    v.emergency_stop()
    v.step(0.1)
    assert v.state.u == pytest.approx(max(0.0, 2.0 - p.max_decel * 0.1 - p.emergency_decel * 0.1))


def test_slope_limits_come_from_the_config():
    from undergrowth.sim.poses import pose_from_rpy

    v = Vehicle(CFG)
    steep_up = pose_from_rpy(0, 0, 0, pitch=-math.radians(CFG.vehicle.climb_limit_deg + 5))
    mild = pose_from_rpy(0, 0, 0, pitch=-math.radians(CFG.vehicle.climb_limit_deg - 5))
    assert not v.slope_ok(steep_up, forward=True)
    assert v.slope_ok(mild, forward=True)
    assert not v.slope_ok(steep_up, forward=False)  # backwards down it: beyond the descent limit


def _world():
    from undergrowth import sim

    return sim.load_scenario(
        {
            "name": "bumper",
            "extent": [-5, 15, -6, 6],
            "terrain": {"noise": {"amplitude": 0.0, "wavelength": 5}},
            "objects": [
                {"type": "rock", "center": [6.0, 0.0], "size": [0.6, 0.6, 0.5], "height": 0.4},
                {"type": "bush", "center": [6.0, 4.0], "radii": [0.8, 0.8, 0.8]},
                {"type": "grass", "area": {"center": [6.0, -4.0], "radius": 1.5}, "height": 0.5},
            ],
        }
    )


def test_bumper_deflects_a_lot_against_rigid_objects_and_little_against_vegetation():
    from undergrowth.sim.contact import Bumper

    world = _world()
    p = ControlParams()
    bumper = Bumper(world, p.bumper_travel, p.bumper_threshold)
    front = CFG.vehicle.front_x
    free = bumper.query(world.vehicle_pose(2.0, 0.0, 0.0))
    assert free.deflection == 0.0 and not free.rigid and free.kind == ""
    # the rock's face is at x = 5.7: the plate at rest reaches front_x + travel
    readings = [bumper.query(world.vehicle_pose(x, 0.0, 0.0)) for x in np.arange(5.0, 5.4, 0.02)]
    deflections = [r.deflection for r in readings]
    assert deflections == sorted(deflections) and deflections[-1] == pytest.approx(p.bumper_travel)
    hit = next(r for r in readings if r.rigid)
    assert hit.kind == "rock" and hit.deflection >= p.bumper_threshold
    assert hit.point[0] == pytest.approx(5.7, abs=0.05) and abs(hit.point[1]) < 0.7
    for y in (4.0, -4.0):  # pushed deep into the bush, into the grass
        soft = bumper.query(world.vehicle_pose(6.0 - front, y, 0.0))
        assert soft.flexible and 0.0 < soft.deflection < p.bumper_threshold and not soft.rigid


def test_control_config_refines_the_virtual_sensors_over_the_same_regions():
    from undergrowth.control.vehicle import control_config
    from undergrowth.pipeline import Pipeline

    base = ug.Config()
    fine = control_config(base, ControlParams())
    s, b = fine.sensors, base.sensors
    assert s.lanes % 2 == 1 and s.lanes > b.lanes  # a lane straight ahead, finer
    assert s.lanes * s.lane_width == pytest.approx(b.lanes * b.lane_width)  # same width
    assert s.lane_width == pytest.approx(0.2, abs=0.02)
    assert base.vehicle.length / s.side_cells <= 0.2 + 1e-9
    assert s.polar_sector_deg == b.polar_sector_deg  # the default keeps the polar sectors
    assert b.lane_width == 0.6  # the caller's configuration is not touched
    lanes = {r.name: r for r in Pipeline(fine).regions}["lanes"]
    assert lanes.ny == s.lanes
    polar = control_config(base, ControlParams(sensor_sector_deg=2.5)).sensors
    assert polar.polar_sector_deg == pytest.approx(2.5)
    # the rear map too: lanes of at most 0.2 m across its width (the body's and 0.5 m a side)
    assert (base.vehicle.width + 1.0) / s.rear_lanes <= 0.2 + 1e-9 and s.rear_lanes > b.rear_lanes
    assert {r.name: r for r in Pipeline(fine).regions}["rear"].ny == s.rear_lanes
    kept = control_config(base, ControlParams(sensor_cell=0.0)).sensors
    assert (kept.lanes, kept.lane_width, kept.side_cells, kept.rear_lanes) == (
        b.lanes, b.lane_width, b.side_cells, b.rear_lanes)  # fmt: skip


def test_from_probe_speed_the_safety_stop_ends_within_the_bumpers_spring_travel():
    # the probe pushes on at probe_speed through a patch the bumper tested; a rock hidden
    # further on must still stop the robot before its footprint: the plate reports rigid at
    # bumper_threshold, the loop reads it one sensor cycle later, and the stop must end
    # within what is left of the travel (three quarters of it, and the stop from 0.3 m/s
    # takes 6 mm of the 60 mm)
    from undergrowth import sim

    p = ControlParams()
    dt = sim.sensor("ravon_lms291_pan").period
    v = Vehicle(ug.Config(), p, VehicleState(u=p.probe_speed))
    v.command(p.probe_speed, 0.0)
    x0 = v.state.x
    v.step(dt)  # the cycle in which the deflection crossed the threshold unseen
    v.emergency_stop()
    for _ in range(1000):
        if v.state.u <= 0.0:
            break
        v.step(dt)
    assert v.state.u == 0.0
    left = p.bumper_travel - p.bumper_threshold
    assert v.state.x - x0 <= 0.75 * left
    # from a tenth over the speed whose braking distance is the travel left, the stop would
    # not fit: the bound is a real one
    v = Vehicle(ug.Config(), p, VehicleState(u=1.1 * math.sqrt(2.0 * p.emergency_decel * left)))
    v.emergency_stop()
    while v.state.u > 0.0:
        v.step(dt)
    assert v.state.x > left

"""The closed loop on small worlds made in code: reached deterministically, and a rock hidden in
grass that the bumper finds (creep, contact, back-off, detour)."""

import numpy as np
import pytest

from undergrowth import control

MEADOW = {
    "name": "meadow",
    "extent": [-5, 16, -6, 6],
    "terrain": {"noise": {"amplitude": 0.05, "wavelength": 6}},
    "objects": [{"type": "trunk", "center": [6.0, 3.0], "radius": 0.3, "height": 3.0}],
    "start": {"position": [0, 0], "yaw_deg": 0},
    "goal": [10, 0],
}

HIDDEN_ROCK = {
    "name": "hidden_rock",
    "extent": [-6, 22, -8, 8],
    "terrain": {"noise": {"amplitude": 0.02, "wavelength": 8}},
    "objects": [
        {
            "type": "grass",
            "area": {"polygon": [[4, -3], [14, -3], [14, 3], [4, 3]]},
            "height": 0.35,
            "density": 1.2,
        },
        {"type": "rock", "center": [8.0, 0.1], "size": [0.5, 0.5, 0.45], "height": 0.4},
    ],  # fmt: skip
    "start": {"position": [2, 0], "yaw_deg": 0},
    "goal": [11.5, 0],
}


REACTIVE = control.ControlParams(replan_period=0.0)  # the behaviours alone, no route


def test_a_short_course_is_reached_the_same_way_twice():
    a = control.drive(MEADOW, max_time=30.0, seed=3)
    b = control.drive(MEADOW, max_time=30.0, seed=3)
    assert a.reached and a.success and a.collisions == 0
    assert np.array_equal(a.path, b.path) and a.mode == b.mode
    s = a.summary()
    assert s["time_s"] < 12.0 and s["mean_speed_mps"] > 0.8
    assert s["distance_m"] == pytest.approx(8.5, abs=1.0)  # goal reached within 1.5 m


def test_a_rock_hidden_in_grass_means_creep_contact_back_off_and_a_detour():
    # the behaviours alone (no route): they meet the rock
    res = control.drive(HIDDEN_ROCK, max_time=60.0, params=REACTIVE)
    s = res.summary()
    assert s["reached"] and s["collisions"] == 0, s
    assert s["creep_time_s"] > 0.5
    assert s["tactile_contacts"] == 1 and s["back_offs"] >= 1
    contact = next(e for e in res.events if e[1] == "contact")
    assert contact[2] == pytest.approx(7.75, abs=0.1)  # the rock's face
    modes = np.array(res.mode)
    first_back = int(np.argmax(modes == "back_off"))
    assert "creep" in modes[:first_back]  # crept up to it before the bumper found it
    assert res.speed[first_back + 30] < 0  # then backed off
    # the detour: past the rock with the footprint clear of it
    beside = res.path[(res.path[:, 0] > 7.5) & (res.path[:, 0] < 9.0)]
    assert len(beside) and np.min(np.abs(beside[:, 1] - 0.1)) > 0.6


def test_the_route_goes_round_a_rock_the_map_rates_tactile_where_there_is_room():
    res = control.drive(HIDDEN_ROCK, max_time=60.0)  # the route: the default
    s = res.summary()
    assert s["success"] and s["tactile_contacts"] == 0, s
    beside = res.path[(res.path[:, 0] > 7.5) & (res.path[:, 0] < 8.5)]
    assert len(beside) and np.min(np.abs(beside[:, 1] - 0.1)) > 0.7 + 0.25  # footprint clear


DITCH_ACROSS = {
    "name": "ditch_across",
    "extent": [-5, 24, -12, 12],
    "terrain": {"noise": {"amplitude": 0.02, "wavelength": 8}},
    "features": [
        {"type": "ditch", "points": [[9.0, -7.0], [9.0, 4.0]], "width": 1.2, "depth": 0.8}
    ],
    "start": {"position": [0, 0], "yaw_deg": 0},
    "goal": [18, 0],
}


def test_the_route_leads_round_a_ditch_wider_than_the_sector_maps_see():
    routed = control.drive(DITCH_ACROSS, max_time=30.0)
    assert routed.success, routed.summary()
    crossing = routed.path[np.argmin(np.abs(routed.path[:, 0] - 9.0))]
    assert crossing[1] > 4.6 + 0.7  # round the ditch's end (y = 4 + its half width)
    assert routed.summary()["mean_speed_mps"] > 1.2  # planned, not felt out
    reactive = control.drive(DITCH_ACROSS, max_time=30.0, params=REACTIVE)
    assert not reactive.success

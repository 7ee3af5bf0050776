"""Sensor models of the simulator against their data sheets, and changing their fields."""

from __future__ import annotations

import numpy as np
import pytest

import undergrowth as ug


def test_the_five_builtin_sensors():
    assert ug.sim.sensors() == ["ravon_lms291_pan", "vlp16", "hdl64", "os1_64", "os1_128"]


def test_vlp16_data_sheet():
    s = ug.sim.sensor("vlp16")
    np.testing.assert_allclose(s.elevation_deg, np.arange(15, -16, -2), atol=1e-9)
    assert s.azimuth_resolution_deg == pytest.approx(0.2)
    assert s.rate == pytest.approx(10.0)
    assert s.max_range == 100.0


def test_hdl64e_data_sheet():
    e = ug.sim.sensor("hdl64").elevation_deg
    assert len(e) == 64
    assert e[0] == pytest.approx(2.0) and e[-1] == pytest.approx(-24.8)  # 26.8 deg field
    np.testing.assert_allclose(-np.diff(e[:32]), 1.0 / 3.0, atol=0.005)  # upper block
    np.testing.assert_allclose(-np.diff(e[32:]), 0.5, atol=0.02)  # lower block
    assert e[31] == pytest.approx(-8.33) and e[32] == pytest.approx(-8.83)
    assert ug.sim.sensor("hdl64").azimuth_resolution_deg == pytest.approx(0.17, abs=0.005)


@pytest.mark.parametrize(("name", "rings", "field"), [("os1_64", 64, 33.2), ("os1_128", 128, 45.0)])
def test_ouster_os1_data_sheets(name, rings, field):
    s = ug.sim.sensor(name)
    e = s.elevation_deg
    assert len(e) == rings and s.columns == 2048 and s.rate == pytest.approx(10.0)
    assert e[0] - e[-1] == pytest.approx(field)
    np.testing.assert_allclose(-np.diff(e), field / (rings - 1), atol=1e-9)  # uniform
    assert e[0] == pytest.approx(-e[-1])


def test_ravon_lms291_of_the_paper():
    s = ug.sim.sensor("ravon_lms291_pan")
    assert s.rings == 361 and s.columns == 1
    np.testing.assert_allclose(s.elevation_deg, np.linspace(90.0, -90.0, 361), atol=1e-9)
    assert s.rate == pytest.approx(75.0)
    assert s.pan_amplitude_deg == pytest.approx(65.0) and s.pan_period == pytest.approx(1.0)
    assert np.degrees(s.pan(0.25)) == pytest.approx(65.0)
    assert np.degrees(s.pan(0.75)) == pytest.approx(-65.0)
    coarse = ug.sim.sensor("ravon_lms291_pan", resolution_deg=1.0)
    assert coarse.rings == 181


def test_fields_can_be_changed_and_are_checked():
    s = ug.sim.sensor("vlp16", dropout=0.25, range_noise=0.0, max_range=30.0)
    assert (s.dropout, s.range_noise, s.max_range) == (0.25, 0.0, 30.0)
    assert ug.sim.sensor("vlp16").dropout != 0.25  # the built-in stays as it was
    with pytest.raises(ValueError, match="dropout"):
        ug.sim.sensor("vlp16", dropout=1.5)
    with pytest.raises(ValueError, match="unknown field 'noise'"):
        ug.sim.sensor("vlp16", noise=0.1)
    with pytest.raises(ValueError, match="elevation"):
        ug.sim.sensor("vlp16", elevation_deg=[-5.0, 5.0])  # must descend
    with pytest.raises(ValueError, match="choose from"):
        ug.sim.sensor("hdl32")
    with pytest.raises(ValueError, match="ravon_lms291_pan only"):
        ug.sim.sensor("vlp16", resolution_deg=1.0)

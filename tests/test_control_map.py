"""Marking hidden critical obstacles in the map (what the bumper found) for the behaviours."""

import numpy as np

import undergrowth as ug


def test_grid_map_mark_critical_sets_an_insurmountable_disc():
    grid = ug.GridMap(ug.Config())
    grid.recentre(0.0, 0.0)
    marked = grid.mark_critical(3.0, 1.0, 0.3, stamp=2.0)
    assert 4 <= marked <= 9
    field = grid.query(3.0, 1.0)
    assert field is not None
    assert np.nan_to_num(grid.layers["critical"]).sum() == marked
    assert grid.mark_critical(500.0, 0.0, 0.3) == 0


def test_pipeline_mark_critical_shows_in_the_critical_sector_maps_at_once():
    pipe = ug.Pipeline(ug.Config())
    pose = np.eye(4)
    pipe.process(np.zeros((0, 3)), pose)
    assert np.isinf(pipe.sensors["lanes/critical"].distance).all()
    pipe.mark_critical(1.5, 0.0, 0.3)
    lanes = pipe.sensors["lanes/critical"]
    assert np.isfinite(lanes.distance[3])  # the middle lane, straight ahead
    assert abs(float(lanes.distance[3]) - (1.5 - 0.3 - 0.4)) < 0.25
    assert float(lanes.rating[3]) == 1.0

"""The Fig. 9 and Fig. 10 pictures are drawn from a real pipeline state."""

from __future__ import annotations

import numpy as np

import undergrowth as ug
from undergrowth.synthetic import synthetic_scan
from undergrowth.viz.map_figures import map_figure, sector_figure


def test_map_and_sector_figures(tmp_path):
    cfg = ug.Config()
    pipe = ug.Pipeline(cfg)
    for k, pan in enumerate(np.linspace(-60, 60, 9)):
        scan = synthetic_scan(["tree", "grass", "rock"][k % 3], seed=k)
        pts = scan.points - scan.sensor
        mount = np.eye(4)
        c, s = np.cos(np.radians(pan)), np.sin(np.radians(pan))
        mount[:2, :2] = [[c, -s], [s, c]]
        mount[:3, 3] = [cfg.mount.x, cfg.mount.y, cfg.mount.z]
        pipe.process(pts, np.eye(4), column=np.zeros(len(pts), np.int32), sensor_pose=mount)
    kinds = np.nan_to_num(pipe.map.layers["kinds"]).astype(np.uint32)
    assert np.any(kinds & (1 << int(ug.Obstacle.INSURMOUNTABLE)))
    assert np.any(kinds & (1 << int(ug.Obstacle.VEGETATION)))
    a = map_figure(tmp_path / "map.png", pipe.map, np.eye(4), path_xy=np.zeros((2, 2)))
    b = sector_figure(tmp_path / "sectors.png", pipe.sensors, pipe.regions)
    assert a.stat().st_size > 20000 and b.stat().st_size > 20000

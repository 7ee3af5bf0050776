# The autonomous drive of the paper (Sec. VIII-B, Fig. 11 and 12): a forest path about 36 m
# long and 3 m wide. Checkpoint 1 (start): critical obstacles ahead at the edge. Checkpoint 2
# (about 14 m): dense bushes squeeze the path to about 1.8 m (RAVON is 1.4 m wide) and a large
# critical area lies to the right (trees, trunks, low branches). Between checkpoints 2 and 3:
# tall grass on the path with a rock hidden in it ON the path (the bumper finds it). Checkpoint
# 3 at the end.
name: forest_trail
description: >-
  Forest path of the autonomous drive (paper Fig. 11-12): squeezed by bushes, a rock hidden in
  grass on the path, critical obstacles to the right.
extent: [-8, 44, -16, 16]
terrain:
  resolution: 0.1
  noise: {amplitude: 0.12, wavelength: 10, octaves: 4}
trail:
  points: [[0, 0], [6, 0.5], [12, -0.5], [18, 0.8], [24, 0.3], [30, -0.6], [36, 0]]
  width: 3.0
  flatten: 0.85
  sink: 0.05
objects:
  - {type: grass, area: {center: [4, 7], radius: 4}, height: 0.35}     # forest floor patches
  - {type: grass, area: {center: [27, -8], radius: 5}, height: 0.4}
  - {type: grass, area: {center: [34, 9], radius: 4}, height: 0.3}
  - type: grass                       # tall grass on the path between checkpoints 2 and 3
    area: {polygon: [[17, -1.2], [29, -2.2], [29, 2.0], [17, 2.6]]}
    height: 0.6
    density: 1.1
  - type: rock                        # hidden in the tall grass, on the path
    center: [23.0, 0.4]
    size: [0.5, 0.45, 0.4]
    height: 0.32
  # Checkpoint 1: critical obstacles ahead at the edge of the path.
  - {type: tree, center: [5.5, 3.0], trunk_radius: 0.3, height: 14, canopy: {radii: [3, 3, 2.5], base: 3.5}}
  - {type: tree, center: [7.5, -2.7], trunk_radius: 0.25, height: 12, canopy: {radii: [2.5, 2.5, 2], base: 2.5}}
  # Checkpoint 2: bushes squeeze the path.
  - {type: bush, center: [12.0, 1.75], radii: [1.2, 1.0, 0.9]}
  - {type: bush, center: [13.6, -1.75], radii: [1.1, 1.0, 1.0]}
  - {type: bush, center: [14.6, 2.0], radii: [1.0, 1.1, 0.8]}
  - {type: bush, center: [16.0, -1.3], radii: [1.0, 0.9, 0.9]}
  - {type: bush, center: [10.6, -2.1], radii: [1.0, 1.0, 0.8]}
  # The large critical area to the right (negative y) of checkpoint 2.
  - {type: tree, center: [12.5, -4.5], trunk_radius: 0.35, height: 16, canopy: {radii: [3.5, 3.5, 3], base: 2.2}}
  - {type: tree, center: [15.5, -5.5], trunk_radius: 0.3, height: 15, canopy: {radii: [3, 3, 2.5], base: 3.0}}
  - {type: tree, center: [18.5, -3.8], trunk_radius: 0.25, height: 13, canopy: {radii: [3, 3, 2.5], base: 2.0}}
  - {type: trunk, center: [14.0, -3.2], radius: 0.25, height: 3.5}
  - {type: trunk, center: [17.0, -2.9], radius: 0.2, height: 2.5}
  - {type: branch, start: [12.5, -4.5, 1.6], end: [14.5, -1.5, 1.3], radius: 0.07}
  - {type: branch, start: [18.5, -3.8, 1.2], end: [19.5, -1.2, 1.0], radius: 0.06}
  - {type: branch, start: [15.5, -5.5, 2.9], end: [16.5, -1.8, 2.6], radius: 0.08}
  - {type: log, start: [20.5, -3.5], end: [24.0, -5.0], radius: 0.25}
  # Checkpoint 3: the end of the run, critical and harmless areas well apart.
  - {type: tree, center: [34.0, -3.0], trunk_radius: 0.3, height: 14, canopy: {radii: [3, 3, 2.5], base: 3.0}}
  - {type: bush, center: [33.0, 2.8], radii: [1.2, 1.2, 1.0]}
  - type: scatter                     # the forest, keeping clear of the path
    kind: tree
    count: 55
    area: {center: [18, 0], size: [50, 30]}
    keep_clear: 2.0
    min_spacing: 3.0
    params:
      trunk_radius: [0.15, 0.4]
      height: [9, 17]
      canopy: {radii: [[2.0, 3.5], [2.0, 3.5], [1.5, 3.0]], base: [2.5, 5.0]}
  - type: scatter                     # undergrowth along the path
    kind: bush
    count: 40
    area: {center: [18, 0], size: [50, 30]}
    keep_clear: 0.6
    params: {radii: [[0.5, 1.2], [0.5, 1.2], [0.4, 1.0]]}
start: {position: [0, 0], yaw_deg: 4}
goal: [36, 0]

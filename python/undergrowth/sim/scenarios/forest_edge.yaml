# RAVON at the border of a forest (paper Sec. VIII-A, Fig. 8 and 9): a meadow of tall grass
# in front of the robot with a visible and a hidden rock, bushes along the forest edge 12 m
# ahead, then trees with canopies, undergrowth, low branches and a fallen log.
name: forest_edge
description: >-
  Border of a forest (paper Fig. 8-9): grass meadow, bushes along the edge, trees with
  canopies, low branches.
extent: [-10, 40, -25, 25]
terrain:
  resolution: 0.1
  slope_deg: 3            # rising gently into the forest
  slope_direction_deg: 0
  noise: {amplitude: 0.08, wavelength: 12, octaves: 4}
objects:
  - type: grass           # the meadow
    area: {polygon: [[1.5, -25], [12.5, -25], [12.5, 25], [1.5, 25]]}
    height: 0.45
    density: 1.0
  - {type: grass, area: {center: [18, 8], radius: 4}, height: 0.3}    # undergrowth patches
  - {type: grass, area: {center: [24, -12], radius: 5}, height: 0.35}
  - {type: grass, area: {center: [31, 14], radius: 4}, height: 0.3}
  - {type: grass, area: {center: [34, -3], radius: 3}, height: 0.25}
  - type: rock            # visible rock in the meadow
    center: [5.5, -3.0]
    size: [0.8, 0.6, 0.7]
  - type: rock            # a rock hidden in the grass
    center: [7.0, 2.0]
    size: [0.5, 0.4, 0.35]
    height: 0.3
  - type: scatter         # bushes along the forest edge
    kind: bush
    count: 18
    area: {center: [13.5, 0], size: [3, 48]}
    min_spacing: 1.8
    params: {radii: [[0.8, 1.5], [0.8, 1.5], [0.6, 1.2]]}
  - type: tree            # right at the edge ahead, its canopy hanging low
    center: [14.5, -1.0]
    trunk_radius: 0.3
    height: 12
    canopy: {radii: [3.5, 3.5, 3.0], base: 1.6}
  - type: branch          # low branch reaching out of the edge: critical
    start: [14.5, -1.0, 1.4]
    end: [11.5, 1.5, 1.1]
    radius: 0.06
  - type: branch          # high branch: harmless
    start: [16.0, 4.0, 2.8]
    end: [12.5, 5.0, 2.5]
    radius: 0.08
  - type: scatter         # the forest
    kind: tree
    count: 45
    area: {center: [27, 0], size: [24, 48]}
    min_spacing: 3.0
    params:
      trunk_radius: [0.15, 0.4]
      height: [10, 18]
      canopy: {radii: [[2.5, 4.0], [2.5, 4.0], [2.0, 3.5]], base: [2.5, 6.0]}
  - type: scatter         # shrubs between the trees
    kind: bush
    count: 25
    area: {center: [27, 0], size: [24, 48]}
    params: {radii: [[0.5, 1.0], [0.5, 1.0], [0.4, 0.9]]}
  - type: log
    start: [20, -6]
    end: [23, -8]
    radius: 0.25
start: {position: [0, 0], yaw_deg: 0}
goal: [30, 0]

# An 18 degree slope (within RAVON's 45) strewn with rocks from pebbles to boulders taller
# than the robot, two ledges, fallen logs and sparse grass: on a slope, a single stone may be
# a threat (paper Sec. II).
name: rocky_slope
description: Rough 18 degree slope with rocks of all sizes, boulders, ledges and logs.
extent: [-6, 40, -14, 14]
terrain:
  resolution: 0.1
  slope_deg: 18
  slope_direction_deg: 0
  noise: {amplitude: 0.18, wavelength: 8, octaves: 5, persistence: 0.55}
features:
  - {type: step, center: [14, 4], size: [4, 3], yaw_deg: 20, height: 0.35}
  - {type: step, center: [24, -5], size: [5, 3], yaw_deg: -10, height: 0.6}
objects:
  - type: grass
    area: {center: [17, 0], size: [46, 28]}
    height: 0.2
    height_noise: 0.5
    density: 0.7
  - type: scatter
    kind: rock
    count: 70
    area: {center: [18, 0], size: [40, 26]}
    min_spacing: 0.8
    params: {size: [[0.2, 0.9], [0.2, 0.9], [0.15, 0.7]]}
  - {type: rock, center: [10, -3], size: [2.5, 2.0, 2.6], height: 2.3}
  - {type: rock, center: [20, 6], size: [3.0, 2.2, 2.8], height: 2.4}
  - {type: rock, center: [30, 1], size: [2.0, 2.4, 2.2], height: 2.1}
  - {type: log, start: [6, 3], end: [9, 5], radius: 0.2}
  - {type: log, start: [27, -9], end: [31, -7], radius: 0.3}
  - type: scatter
    kind: bush
    count: 12
    area: {center: [18, 0], size: [40, 26]}
    params: {radii: [[0.4, 0.9], [0.4, 0.9], [0.3, 0.7]]}
start: {position: [0, 0], yaw_deg: 0}
goal: [36, 0]

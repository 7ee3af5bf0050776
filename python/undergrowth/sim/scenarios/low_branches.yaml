# Branches across a forest track at heights from 0.7 m to 3.5 m. Those below RAVON's 2.0 m are
# overhanging (critical for the sensor head), those above harmless; the grass below is
# vegetation. Scores the overhang classes.
name: low_branches
description: Forest track under branches at 0.7 to 3.5 m, critical below 2 m, harmless above.
extent: [-6, 36, -12, 12]
terrain:
  resolution: 0.1
  noise: {amplitude: 0.06, wavelength: 12, octaves: 3}
trail:
  points: [[0, 0], [34, 0]]
  width: 3.2
objects:
  - type: grass
    area: {center: [15, 0], size: [42, 24]}
    height: 0.25
    density: 0.8
  - {type: tree, center: [6, -3.0], trunk_radius: 0.3, height: 12, canopy: {radii: [3, 3, 2.5], base: 4.0}}
  - {type: branch, start: [6, -3.0, 0.9], end: [6.5, 2.0, 0.7], radius: 0.06}
  - {type: tree, center: [10, 3.2], trunk_radius: 0.3, height: 13, canopy: {radii: [3, 3, 2.5], base: 4.5}}
  - {type: branch, start: [10, 3.2, 2.5], end: [10.5, -2.5, 2.3], radius: 0.08}
  - {type: tree, center: [14, -3.1], trunk_radius: 0.25, height: 12, canopy: {radii: [3, 3, 2.5], base: 4.0}}
  - {type: branch, start: [14, -3.1, 1.4], end: [14.3, 1.8, 1.2], radius: 0.05}
  - {type: tree, center: [18, 3.0], trunk_radius: 0.35, height: 14, canopy: {radii: [3.5, 3.5, 3], base: 4.5}}
  - {type: branch, start: [18, 3.0, 3.0], end: [18.6, -2.6, 2.8], radius: 0.09}
  - {type: tree, center: [22, -3.2], trunk_radius: 0.3, height: 13, canopy: {radii: [3, 3, 2.5], base: 4.0}}
  - {type: branch, start: [22, -3.2, 1.8], end: [22.4, 2.2, 1.7], radius: 0.06}
  - {type: tree, center: [26, 3.1], trunk_radius: 0.3, height: 13, canopy: {radii: [3, 3, 2.5], base: 5.0}}
  - {type: branch, start: [26, 3.1, 3.6], end: [26.5, -2.0, 3.4], radius: 0.1}
  - {type: branch, start: [29, -3.0, 1.05], end: [29.2, 0.3, 0.95], radius: 0.05}
  - type: scatter
    kind: tree
    count: 30
    area: {center: [15, 0], size: [40, 22]}
    keep_clear: 2.0
    min_spacing: 3.0
    params:
      trunk_radius: [0.15, 0.35]
      height: [9, 15]
      canopy: {radii: [[2.0, 3.0], [2.0, 3.0], [1.5, 2.5]], base: [3.0, 5.0]}
start: {position: [0, 0], yaw_deg: 0}
goal: [33, 0]

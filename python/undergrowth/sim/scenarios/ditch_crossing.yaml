# Negative obstacles along a track: a ditch 1.4 m wide and 0.9 m deep across it (negative), a
# drainage rill 0.3 m wide (narrower than half a wheel: harmless), a hole beside the track, a
# puddle on it and, at the end, a 0.45 m ledge (a step beyond RAVON's 0.3 m).
name: ditch_crossing
description: Track crossing a deep ditch and a harmless rill, with a hole, a puddle and a ledge.
extent: [-6, 36, -12, 12]
terrain:
  resolution: 0.1
  noise: {amplitude: 0.06, wavelength: 12, octaves: 3}
trail:
  points: [[0, 0], [34, 0]]
  width: 3.0
features:
  - {type: ditch, points: [[12, -12], [12.6, 12]], width: 1.4, depth: 0.9, wall_deg: 65}
  - {type: ditch, points: [[19, -12], [19, 12]], width: 0.3, depth: 0.15}
  - {type: hole, center: [24, 3.5], radius: 0.6, depth: 0.8}
  - {type: puddle, center: [7, 0.3], radius: 1.1, depth: 0.12}
  - {type: step, center: [31, 0], size: [3, 10], height: 0.45}
objects:
  - type: grass                         # banks of the ditch
    area: {center: [12.3, 0], size: [5, 24]}
    height: 0.4
    density: 1.0
  - type: grass
    area: {polygon: [[-6, 2], [36, 2], [36, 12], [-6, 12]]}
    height: 0.35
    density: 0.9
  - type: grass
    area: {polygon: [[-6, -12], [36, -12], [36, -2], [-6, -2]]}
    height: 0.35
    density: 0.9
  - {type: bush, center: [16, -4.5], radii: [1.2, 1.0, 0.9]}
  - {type: tree, center: [22, -6], trunk_radius: 0.3, height: 12, canopy: {radii: [3, 3, 2.5], base: 3.0}}
start: {position: [0, 0], yaw_deg: 0}
goal: [33, 0]

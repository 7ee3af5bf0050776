# A meadow of tall grass hiding rocks that no single scan separates from the grass tops; a
# few large rocks stand out of it. Scores how often the hidden ones are found (or bumped).
name: meadow_hidden_rocks
description: Tall grass meadow with rocks hidden in it and a few visible boulders.
extent: [-6, 36, -16, 16]
terrain:
  resolution: 0.1
  noise: {amplitude: 0.1, wavelength: 14, octaves: 4}
objects:
  - type: grass
    area: {center: [15, 0], size: [42, 32]}
    height: 0.55
    height_noise: 0.3
    density: 1.2
  - type: grass                        # a mown strip at the start
    area: {center: [0, 0], size: [6, 32]}
    height: 0.08
    density: 0.5
  - type: scatter                      # hidden: their tops stay below the grass
    kind: rock
    count: 24
    area: {center: [17, 0], size: [34, 28]}
    min_spacing: 1.5
    params: {size: [[0.3, 0.6], [0.3, 0.6], [0.25, 0.45]], height: [0.18, 0.4]}
  - {type: rock, center: [9.0, -4.0], size: [1.0, 0.8, 0.9]}
  - {type: rock, center: [21.0, 5.0], size: [1.3, 1.0, 1.1]}
  - {type: rock, center: [27.0, -6.5], size: [0.9, 0.9, 0.8]}
  - {type: bush, center: [14.0, 8.0], radii: [1.3, 1.1, 1.0]}
  - {type: bush, center: [25.0, -1.0], radii: [1.0, 1.2, 0.9]}
  - {type: tree, center: [31.0, 9.0], trunk_radius: 0.35, height: 14, canopy: {radii: [4, 4, 3], base: 3.0}}
start: {position: [0, 0], yaw_deg: 0}
goal: [32, 0]

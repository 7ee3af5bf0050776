# The KITTI / SemanticKITTI recording car (VW Passat B6 station wagon) with its Velodyne HDL-64E.
# Sizes from the car's data sheet, the mount from the KITTI set-up (the Velodyne 1.73 m above
# the road); the Velodyne's x behind the front axle is approximate.
vehicle:
  length: 4.77
  width: 1.82
  height: 1.9
  front_x: 0.95
  wheel_diameter: 0.63
  ground_clearance: 0.15
  bumper_top: 0.5
  max_step: 0.12
  climb_limit_deg: 25.0
  descent_limit_deg: 25.0
  max_speed: 25.0
  creep_speed: 0.5
mount:
  x: -0.76
  y: 0.0
  z: 1.73

# The RELLIS-3D platform (Clearpath Warthog) with its Ouster OS1-64. Sizes from the Warthog's
# data sheet; the lidar's mount height is approximate.
vehicle:
  length: 1.52
  width: 1.38
  height: 1.4
  front_x: 0.55
  wheel_diameter: 0.6
  ground_clearance: 0.25
  bumper_top: 0.5
  max_step: 0.2
  climb_limit_deg: 35.0
  descent_limit_deg: 35.0
  max_speed: 5.0
  creep_speed: 0.2
mount:
  x: 0.0
  y: 0.0
  z: 1.0

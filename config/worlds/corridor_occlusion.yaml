# The corridor with a person crossing in front of the camera: a 0.5 x 0.4 x 1.8 m box walks
# back and forth 1.3 m ahead of the robot, across its whole view, from 40 to 70 s and again
# (a second person) from 200 to 230 s.
include: corridor.yaml
description: corridor, a person walking in front of the camera at 40-70 s and 200-230 s
occluders:
  - {path: [[1.3, -1.0], [1.3, 1.0]], frame: robot, speed_mps: 0.8, from_s: 40, to_s: 70}
  - {path: [[1.3, 1.0], [1.3, -1.0]], frame: robot, speed_mps: 0.8, from_s: 200, to_s: 230,
     color: [150, 60, 50]}

# The corridor with people in front of the camera. A 0.5 x 0.4 x 1.8 m box walks back and
# forth 1.3 m ahead of the robot, across its whole view, from 40 to 70 s and again (a second
# person) from 200 to 230 s. Someone walks just ahead of the robot, filling the view from
# 0.3 m, from 15 to 30 s and from 167 to 182 s (the straight south leg, x 14-23 m, on both
# laps): too near for depth (camera.min_range_m 0.4) and a plain colour to ORB, so the camera
# sees nothing it can track.
include: corridor.yaml
description: corridor, people in front of the camera at 15-30, 40-70, 167-182 and 200-230 s
occluders:
  - {path: [[1.3, -1.0], [1.3, 1.0]], frame: robot, speed_mps: 0.8, from_s: 40, to_s: 70}
  - {path: [[1.3, 1.0], [1.3, -1.0]], frame: robot, speed_mps: 0.8, from_s: 200, to_s: 230,
     color: [150, 60, 50]}
  - {path: [[0.45, -0.02], [0.45, 0.02]], frame: robot, size: [0.8, 0.3, 1.8], speed_mps: 0.02,
     from_s: 15, to_s: 30, color: [70, 80, 100]}
  - {path: [[0.45, 0.02], [0.45, -0.02]], frame: robot, size: [0.8, 0.3, 1.8], speed_mps: 0.02,
     from_s: 167, to_s: 182, color: [70, 80, 100]}

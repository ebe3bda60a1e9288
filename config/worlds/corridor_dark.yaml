# The corridor with its north stretch unlit: from x = 30 to 10 m on the north leg (driven
# westward, about 88-121 s into each lap; a lap takes ~153 s at 0.6 m/s) the camera's gain
# drops to 2 %, and the image is little more than sensor noise.
include: corridor.yaml
description: corridor, north stretch dark (x 10-30 m, y 14.6-17 m)
lights:
  - {box: [10, 14.5, 30, 17.1], gain: 0.02}

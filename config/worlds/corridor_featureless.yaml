# The corridor with a featureless east leg: walls, floor and ceiling of the whole east
# corridor (x 35.6-38 m, y 4-17 m) are plain paint, so a feature tracker has nothing to hold;
# so is the end of the north corridor it looks into (x 26-35.6 m), or the view up the leg
# would still catch the doors there.
# The robot drives it northward, about 56-73 s into each lap (a lap takes ~153 s at 0.6 m/s).
include: corridor.yaml
description: corridor, east leg featureless (x 35.5-38.5 m)
featureless:
  - {box: [35.5, 3.9, 38.5, 17.1]}
  - {box: [26, 14.5, 35.5, 17.1]}

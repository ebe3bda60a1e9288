# Two identical places far apart: the south corridor from x = 12 to 18 m (driven eastward,
# ~11-21 s into a lap) and the north corridor from x = 30 down to 24 m (driven westward,
# ~88-98 s) wear the same walls, laid out the same way along the direction of travel. A
# place-recognition front end sees the same place twice, 10 m apart, once per lap.
include: corridor.yaml
description: corridor, two look-alike places (south x 12-18, north x 24-30)
textures:
  - {name: doors_s, kind: doors, color: [214, 206, 186], contrast: 1.0, scale_m: 0.3, period_m: 36}
  - {name: doors_n, kind: doors, color: [214, 206, 186], contrast: 1.0, scale_m: 0.3, period_m: 36}
  - {name: posters_s, kind: posters, color: [176, 186, 196], contrast: 0.6, scale_m: 0.2, period_m: 32}
  - {name: posters_n, kind: posters, color: [176, 186, 196], contrast: 0.6, scale_m: 0.2, period_m: 32}
  - {name: wall, kind: noise, color: [190, 178, 156], contrast: 0.7, scale_m: 0.12}
  - {name: wall_e, kind: noise, color: [190, 178, 156], contrast: 0.7, scale_m: 0.12, period_m: 10}
  - {name: wall_w, kind: noise, color: [190, 178, 156], contrast: 0.7, scale_m: 0.12, period_m: 10}
  - {name: brick_e, kind: tiles, color: [170, 96, 72], contrast: 0.5, scale_m: 0.25, period_m: 14}
  - {name: brick_w, kind: tiles, color: [170, 96, 72], contrast: 0.5, scale_m: 0.25, period_m: 14}
  - {name: floor, kind: noise, color: [118, 112, 104], contrast: 0.4, scale_m: 0.3, period_m: 40}
  - {name: ceiling, kind: plain, color: [228, 228, 222], period_m: 4}
  - {name: twin, kind: posters, color: [200, 170, 150], contrast: 0.7, scale_m: 0.2, period_m: 6}
decals:
  - {box: [12, 3.9, 18, 6.5], texture: twin, origin: [12, 5.2], along: [1, 0]}
  - {box: [24, 14.5, 30, 17.1], texture: twin, origin: [30, 15.8], along: [-1, 0]}

# corridor_unique.yaml with the two look-alike places of config/worlds/corridor_lookalike.yaml:
# the south corridor at x 12-18 m (driving east) and the north corridor at x 30-24 m (driving
# west) wear the same walls. The only look-alike of this world: the loop detector must verify
# it (as ORB-SLAM3 does in the paper) and no other false loop.
include: corridor_unique.yaml
description: uniquely textured corridor with two look-alike places (loop-detection tests)
textures:
  - {name: doors_s, kind: doors, color: [214, 206, 186], contrast: 0.5, scale_m: 0.3, period_m: 36}
  - {name: doors_n, kind: doors, color: [214, 206, 186], contrast: 0.5, scale_m: 0.3, period_m: 36}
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

# The corridor of config/worlds/corridor.yaml (same walls, APs and path) without its visual
# aliasing, for the loop-detection tests. In corridor.yaml four wall textures are shared by
# several walls and repeat every 8 m (period_m's default), so the long corridors show the same
# walls every 8 m and the east and west legs look alike: a vision-only loop detector verifies
# loops 8, 16, 24 and 32 m apart there, correctly as far as the images go; the floor's tiles
# repeat every 4.8 m, which verifies loops 9.6, 14.4, ... m apart along a corridor. Here every
# wall has its own texture (its own pattern seed) with a period longer than the wall, and the
# floor is noise repeating every 40 m (coarser: 1024 texels a period): no two places look the
# same, and a loop more than 2 m off is the detector's fault.
include: ../../config/worlds/corridor.yaml
description: corridor with every wall textured uniquely (loop-detection tests)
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
walls:
  - {points: [[0, 0], [42, 0], [42, 21], [0, 21]], closed: true, texture: wall, loss_db: 8}
  - {points: [[10, 0], [10, 4]]}
  - {points: [[16, 0], [16, 4]]}
  - {points: [[22, 0], [22, 4]]}
  - {points: [[28, 0], [28, 4]]}
  - {points: [[34, 0], [34, 4]]}
  - {points: [[10, 17], [10, 21]]}
  - {points: [[16, 17], [16, 21]]}
  - {points: [[22, 17], [22, 21]]}
  - {points: [[28, 17], [28, 21]]}
  - {points: [[34, 17], [34, 21]]}
  - {points: [[0, 10.5], [4, 10.5]]}
  - {points: [[38, 10.5], [42, 10.5]]}
  - {points: [[6.4, 10.5], [35.6, 10.5]]}
  - {points: [[13, 6.4], [13, 14.6]]}
  - {points: [[21, 6.4], [21, 14.6]]}
  - {points: [[29, 6.4], [29, 14.6]]}
  - {points: [[4, 4], [38, 4]], texture: doors_s, offset_m: 0}
  - {points: [[38, 4], [38, 17]], texture: brick_e, offset_m: 0}
  - {points: [[38, 17], [4, 17]], texture: doors_n, offset_m: 0}
  - {points: [[4, 17], [4, 4]], texture: brick_w, offset_m: 0}
  - {points: [[6.4, 6.4], [35.6, 6.4]], texture: posters_s, offset_m: 0}
  - {points: [[35.6, 6.4], [35.6, 14.6]], texture: wall_e, offset_m: 0}
  - {points: [[35.6, 14.6], [6.4, 14.6]], texture: posters_n, offset_m: 0}
  - {points: [[6.4, 14.6], [6.4, 6.4]], texture: wall_w, offset_m: 0}

# The default world: an office floor of 42 m x 21 m (882 m²) like the paper's site. A 2.4 m
# wide corridor runs round a block of inner rooms, with rooms off its outer side; ~300 WiFi
# APs, a few strong ones inside the building and many weak ones of the neighbours around it.
#
#     y=21 +------------------------------------------------+   outer wall
#          |  rooms (north band)                            |
#     y=17 |    +--------------- corridor ---------------+  |   A: doors
#          |    |   +---------------------------------+  |  |
#          | W  | C |  inner rooms (posters outside)  |  | E|
#          |    |   +---------------------------------+  |  |   B: y 6.4 .. 14.6
#     y=4  |    +-----------------------------------------+  |
#          |  rooms (south band)                            |
#     y=0  +------------------------------------------------+
#          x=0  4   6.4                            35.6  38  42
#
# The robot's loop runs along the corridor's centre line, 1.2 m from either wall:
#   (5.2, 5.2) -> (36.8, 5.2) -> (36.8, 15.8) -> (5.2, 15.8), 84.4 m a lap.
# Scenario worlds (corridor_dark.yaml, ...) include this file and add one hard part each.
description: office corridor floor, 882 m², ~300 APs
height_m: 2.6
floor_texture: floor
ceiling_texture: ceiling

# Every wall has its own texture (own pattern seed) with a period longer than the wall, and the
# floor is noise repeating every 40 m: no two places look alike, so a place-recognition front
# end that closes a loop more than a few metres off is at fault (corridor_lookalike.yaml adds
# the one deliberate look-alike pair).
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

walls:
  # Building envelope and the rooms' partitions (seen only through doors: radio walls).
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
  # Corridor, outer side (A): doors to the rooms.
  - {points: [[4, 4], [38, 4]], texture: doors_s}
  - {points: [[38, 4], [38, 17]], texture: brick_e}
  - {points: [[38, 17], [4, 17]], texture: doors_n}
  - {points: [[4, 17], [4, 4]], texture: brick_w}
  # Corridor, inner side (B): the inner rooms' walls, with posters along the long sides.
  - {points: [[6.4, 6.4], [35.6, 6.4]], texture: posters_s}
  - {points: [[35.6, 6.4], [35.6, 14.6]], texture: wall_e}
  - {points: [[35.6, 14.6], [6.4, 14.6]], texture: posters_n}
  - {points: [[6.4, 14.6], [6.4, 6.4]], texture: wall_w}

ap_field:
  count: 300
  strong: 8
  far_m: 30
  strong_p0_dbm: [-38, -30]
  weak_p0_dbm: [-55, -40]
  eta: [1.8, 2.8]
  band5_fraction: 0.5
  height_m: 2.5

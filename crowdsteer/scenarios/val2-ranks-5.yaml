name: val2-ranks-5
description: 'Generated scene (crowdsteer.world.procgen, seed 1000005): 0 turns, 0 branches, 0 obstacles,
  26 people.'
world: worlds/val2-ranks-5.sdf
time_limit_s: 68.24
robots:
- profile: turtlebot2
  start:
    x: 0.0
    y:
    - -0.15
    - 0.15
    yaw:
    - -0.2
    - 0.2
  goal:
    x: 14.796
    y: 0.0
pedestrians:
- count: 2
  spawn:
    x:
    - 7.199
    - 10.199
    y:
    - -2.414
    - 2.414
  route:
  - - 15.296
    - 0.0
  speed_mean: 1.329
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.5
- count: 6
  spawn:
    x:
    - 12.257
    - 13.257
    y:
    - -2.464
    - 2.464
  route:
  - - -1.5
    - 0.0
  speed_mean: 0.834
  speed_std: 0.1
  robot_aware: false
  layout: row
  pairs: 1
  route_jitter_m: 0.2
- count: 6
  spawn:
    x:
    - 6.134
    - 7.134
    y:
    - -2.464
    - 2.464
  route:
  - - -1.5
    - 0.0
  speed_mean: 1.013
  speed_std: 0.1
  robot_aware: false
  layout: row
  pairs: 0
  route_jitter_m: 0.2
- count: 6
  spawn:
    x:
    - 8.661
    - 9.661
    y:
    - -2.464
    - 2.464
  route:
  - - -1.5
    - 0.0
  speed_mean: 1.182
  speed_std: 0.1
  robot_aware: false
  layout: row
  pairs: 0
  route_jitter_m: 0.2
- count: 4
  spawn:
    x:
    - 8.935
    - 11.935
    y:
    - -2.414
    - 2.414
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 0.941
  speed_std: 0.1
  robot_aware: false
  pairs: 2
  route_jitter_m: 0.3
- count: 2
  spawn:
    x:
    - 5.781
    - 8.781
    y:
    - -2.414
    - 2.414
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.212
  speed_std: 0.1
  robot_aware: false
  pairs: 1
  route_jitter_m: 0.3

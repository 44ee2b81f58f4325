name: val2-ranks-1
description: 'Generated scene (crowdsteer.world.procgen, seed 1000001): 0 turns, 0 branches, 0 obstacles,
  17 people.'
world: worlds/val2-ranks-1.sdf
time_limit_s: 69.672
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
    x: 15.369
    y: 0.0
pedestrians:
- count: 5
  spawn:
    x:
    - 8.771
    - 9.771
    y:
    - -1.816
    - 1.816
  route:
  - - -1.5
    - 0.0
  speed_mean: 1.281
  speed_std: 0.1
  robot_aware: false
  layout: row
  pairs: 1
  route_jitter_m: 0.2
- count: 2
  spawn:
    x:
    - 5.46
    - 8.46
    y:
    - -1.766
    - 1.766
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.176
  speed_std: 0.1
  robot_aware: false
  pairs: 1
  route_jitter_m: 0.3
- count: 5
  spawn:
    x:
    - 11.732
    - 12.732
    y:
    - -1.816
    - 1.816
  route:
  - - -1.5
    - 0.0
  speed_mean: 1.128
  speed_std: 0.1
  robot_aware: false
  layout: row
  pairs: 0
  route_jitter_m: 0.2
- count: 2
  spawn:
    x:
    - 12.246
    - 15.246
    y:
    - -1.766
    - 1.766
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.371
  speed_std: 0.1
  robot_aware: false
  pairs: 1
  route_jitter_m: 0.3
- count: 1
  spawn:
    x:
    - -2.2
    - -1.0
    y:
    - -1.866
    - 1.866
  route:
  - - 15.869
    - 0.0
  speed_mean: 1.192
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.2
  start_time_s:
  - 0.0
  - 4.0
- count: 2
  spawn:
    x:
    - -2.2
    - -1.0
    y:
    - -1.866
    - 1.866
  route:
  - - 15.869
    - 0.0
  speed_mean: 1.277
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.2
  start_time_s:
  - 0.0
  - 4.0

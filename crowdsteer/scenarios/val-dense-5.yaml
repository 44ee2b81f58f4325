name: val-dense-5
description: 'Generated scene (crowdsteer.world.procgen, seed 1000005): 0 turns, 0 branches, 0 obstacles,
  19 people.'
world: worlds/val-dense-5.sdf
time_limit_s: 63.24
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
    x: 12.796
    y: 0.0
pedestrians:
- count: 2
  spawn:
    x:
    - -2.2
    - -1.0
    y:
    - -2.536
    - 2.536
  route:
  - - 13.296
    - 0.0
  speed_mean: 1.458
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.2
  start_time_s:
  - 0.0
  - 4.0
- count: 4
  spawn:
    x:
    - 9.43
    - 12.43
    y:
    - -2.436
    - 2.436
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.231
  speed_std: 0.1
  robot_aware: false
  pairs: 2
  route_jitter_m: 0.3
- count: 1
  spawn:
    x:
    - -2.2
    - -1.0
    y:
    - -2.536
    - 2.536
  route:
  - - 13.296
    - 0.0
  speed_mean: 1.106
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.2
  start_time_s:
  - 0.0
  - 4.0
- count: 6
  spawn:
    x:
    - 10.626
    - 11.626
    y:
    - -2.486
    - 2.486
  route:
  - - -1.5
    - 0.0
  speed_mean: 0.689
  speed_std: 0.1
  robot_aware: false
  layout: row
  pairs: 2
  route_jitter_m: 0.2
- count: 4
  spawn:
    x:
    - 8.827
    - 11.827
    y:
    - -2.436
    - 2.436
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.271
  speed_std: 0.1
  robot_aware: false
  pairs: 2
  route_jitter_m: 0.3
- count: 1
  behaviour: stand
  spawn:
    x: 7.506
    y: 2.486
- count: 1
  behaviour: stand
  spawn:
    x: 12.951
    y: -2.486

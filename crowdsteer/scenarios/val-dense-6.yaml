name: val-dense-6
description: 'Generated scene (crowdsteer.world.procgen, seed 1000006): 0 turns, 0 branches, 0 obstacles,
  10 people.'
world: worlds/val-dense-6.sdf
time_limit_s: 63.534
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
    x: 12.914
    y: 0.0
pedestrians:
- count: 2
  spawn:
    x:
    - -2.2
    - -1.0
    y:
    - -2.124
    - 2.124
  route:
  - - 13.414
    - 0.0
  speed_mean: 1.315
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.2
  start_time_s:
  - 0.0
  - 4.0
- count: 4
  spawn:
    x:
    - 6.03
    - 9.03
    y:
    - -2.024
    - 2.024
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 0.761
  speed_std: 0.1
  robot_aware: false
  pairs: 2
  route_jitter_m: 0.3
- count: 4
  spawn:
    x:
    - 7.95
    - 10.95
    y:
    - -2.024
    - 2.024
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 0.714
  speed_std: 0.1
  robot_aware: false
  pairs: 2
  route_jitter_m: 0.3

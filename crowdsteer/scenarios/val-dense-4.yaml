name: val-dense-4
description: 'Generated scene (crowdsteer.world.procgen, seed 1000004): 0 turns, 0 branches, 0 obstacles,
  8 people.'
world: worlds/val-dense-4.sdf
time_limit_s: 66.457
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
    x: 14.083
    y: 0.0
pedestrians:
- count: 2
  spawn:
    x:
    - -2.2
    - -1.0
    y:
    - -2.206
    - 2.206
  route:
  - - 14.583
    - 0.0
  speed_mean: 1.38
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.2
  start_time_s:
  - 0.0
  - 4.0
- count: 4
  spawn:
    x:
    - 5.284
    - 8.284
    y:
    - -2.106
    - 2.106
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.344
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.5
- count: 1
  spawn:
    x:
    - -2.2
    - -1.0
    y:
    - -2.206
    - 2.206
  route:
  - - 14.583
    - 0.0
  speed_mean: 1.377
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.2
  start_time_s:
  - 0.0
  - 4.0
- count: 1
  behaviour: stand
  spawn:
    x: 9.075
    y: -2.156

name: val-dense-0
description: 'Generated scene (crowdsteer.world.procgen, seed 1000000): 0 turns, 0 branches, 0 obstacles,
  10 people.'
world: worlds/val-dense-0.sdf
time_limit_s: 65.187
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
    x: 13.575
    y: 0.0
pedestrians:
- count: 2
  spawn:
    x:
    - -2.2
    - -1.0
    y:
    - -1.878
    - 1.878
  route:
  - - 14.075
    - 0.0
  speed_mean: 1.108
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.2
  start_time_s:
  - 0.0
  - 4.0
- count: 4
  spawn:
    x:
    - 7.982
    - 10.982
    y:
    - -1.778
    - 1.778
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.161
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.5
- count: 2
  spawn:
    x:
    - 8.926
    - 11.926
    y:
    - -1.778
    - 1.778
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 0.585
  speed_std: 0.1
  robot_aware: false
  pairs: 1
  route_jitter_m: 0.3
- count: 2
  spawn:
    x:
    - -2.2
    - -1.0
    y:
    - -1.878
    - 1.878
  route:
  - - 14.075
    - 0.0
  speed_mean: 1.317
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.2
  start_time_s:
  - 0.0
  - 4.0

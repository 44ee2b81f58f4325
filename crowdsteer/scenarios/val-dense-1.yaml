name: val-dense-1
description: 'Generated scene (crowdsteer.world.procgen, seed 1000001): 0 turns, 0 branches, 0 obstacles,
  16 people.'
world: worlds/val-dense-1.sdf
time_limit_s: 64.672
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
    x: 13.369
    y: 0.0
pedestrians:
- count: 4
  spawn:
    x:
    - 6.163
    - 9.163
    y:
    - -1.949
    - 1.949
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.159
  speed_std: 0.1
  robot_aware: false
  pairs: 2
  route_jitter_m: 0.3
- count: 2
  spawn:
    x:
    - -2.2
    - -1.0
    y:
    - -2.049
    - 2.049
  route:
  - - 13.869
    - 0.0
  speed_mean: 1.278
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.2
  start_time_s:
  - 0.0
  - 4.0
- count: 5
  spawn:
    x:
    - 7.034
    - 8.034
    y:
    - -1.999
    - 1.999
  route:
  - - -1.5
    - 0.0
  speed_mean: 1.151
  speed_std: 0.1
  robot_aware: false
  layout: row
  pairs: 0
  route_jitter_m: 0.2
- count: 1
  spawn:
    x:
    - 9.94
    - 12.94
    y:
    - -1.949
    - 1.949
  route:
  - - 13.869
    - 0.0
  speed_mean: 1.451
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.5
- count: 1
  spawn:
    x:
    - -2.2
    - -1.0
    y:
    - -2.049
    - 2.049
  route:
  - - 13.869
    - 0.0
  speed_mean: 1.223
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.2
  start_time_s:
  - 0.0
  - 4.0
- count: 1
  behaviour: stand
  spawn:
    x: 9.397
    y: -1.999
- count: 1
  behaviour: stand
  spawn:
    x: 12.894
    y: -1.999
- count: 1
  behaviour: stand
  spawn:
    x: 9.912
    y: 1.999

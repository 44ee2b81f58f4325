name: val-dense-7
description: 'Generated scene (crowdsteer.world.procgen, seed 1000007): 0 turns, 0 branches, 0 obstacles,
  15 people.'
world: worlds/val-dense-7.sdf
time_limit_s: 61.342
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
    x: 12.037
    y: 0.0
pedestrians:
- count: 4
  spawn:
    x:
    - 9.028
    - 12.028
    y:
    - -2.307
    - 2.307
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 0.611
  speed_std: 0.1
  robot_aware: false
  pairs: 2
  route_jitter_m: 0.3
- count: 2
  spawn:
    x:
    - 8.523
    - 11.523
    y:
    - -2.307
    - 2.307
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.076
  speed_std: 0.1
  robot_aware: false
  pairs: 1
  route_jitter_m: 0.3
- count: 4
  spawn:
    x:
    - 6.921
    - 9.921
    y:
    - -2.307
    - 2.307
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 0.626
  speed_std: 0.1
  robot_aware: false
  pairs: 2
  route_jitter_m: 0.3
- count: 3
  spawn:
    x:
    - 4.74
    - 7.74
    y:
    - -2.307
    - 2.307
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.233
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.5
- count: 2
  spawn:
    x:
    - 4.765
    - 7.765
    y:
    - -2.307
    - 2.307
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.025
  speed_std: 0.1
  robot_aware: false
  pairs: 1
  route_jitter_m: 0.3

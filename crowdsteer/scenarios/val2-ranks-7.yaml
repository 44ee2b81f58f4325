name: val2-ranks-7
description: 'Generated scene (crowdsteer.world.procgen, seed 1000007): 0 turns, 0 branches, 0 obstacles,
  24 people.'
world: worlds/val2-ranks-7.sdf
time_limit_s: 66.342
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
    x: 14.037
    y: 0.0
pedestrians:
- count: 6
  spawn:
    x:
    - 13.716
    - 14.716
    y:
    - -2.293
    - 2.293
  route:
  - - -1.5
    - 0.0
  speed_mean: 0.973
  speed_std: 0.1
  robot_aware: false
  layout: row
  pairs: 3
  route_jitter_m: 0.2
- count: 6
  spawn:
    x:
    - 7.607
    - 8.607
    y:
    - -2.293
    - 2.293
  route:
  - - -1.5
    - 0.0
  speed_mean: 1.145
  speed_std: 0.1
  robot_aware: false
  layout: row
  pairs: 3
  route_jitter_m: 0.2
- count: 1
  spawn:
    x:
    - 8.561
    - 11.561
    y:
    - -2.243
    - 2.243
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 0.96
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.5
- count: 6
  spawn:
    x:
    - 4.846
    - 5.846
    y:
    - -2.293
    - 2.293
  route:
  - - -1.5
    - 0.0
  speed_mean: 0.962
  speed_std: 0.1
  robot_aware: false
  layout: row
  pairs: 1
  route_jitter_m: 0.2
- count: 1
  spawn:
    x:
    - 5.209
    - 8.209
    y:
    - -2.243
    - 2.243
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 0.927
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.5
- count: 4
  spawn:
    x:
    - 9.056
    - 12.056
    y:
    - -2.243
    - 2.243
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 0.907
  speed_std: 0.1
  robot_aware: false
  pairs: 2
  route_jitter_m: 0.3

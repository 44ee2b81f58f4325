name: val-narrow-7
description: 'Generated scene (crowdsteer.world.procgen, seed 1000007): 0 turns, 0 branches, 0 obstacles,
  8 people.'
world: worlds/val-narrow-7.sdf
time_limit_s: 59.137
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
    x: 11.155
    y: 0.0
pedestrians:
- count: 4
  spawn:
    x:
    - 3.507
    - 10.407
    y:
    - 0.417
    - 0.517
  route:
  - - 0.0
    - 0.467
  - - -1.5
    - 0.467
  speed_mean: 0.611
  speed_std: 0.05
  robot_aware: false
  spawn_spacing_m: 1.5
  route_jitter_m: 0.05
- count: 4
  spawn:
    x:
    - 4.01
    - 10.91
    y:
    - 0.417
    - 0.517
  route:
  - - 0.0
    - 0.467
  - - -1.5
    - 0.467
  speed_mean: 1.397
  speed_std: 0.05
  robot_aware: false
  spawn_spacing_m: 1.5
  route_jitter_m: 0.05

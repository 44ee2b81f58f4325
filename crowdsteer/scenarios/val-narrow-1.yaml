name: val-narrow-1
description: 'Generated scene (crowdsteer.world.procgen, seed 1000001): 1 turns, 0 branches, 0 obstacles,
  5 people.'
world: worlds/val-narrow-1.sdf
time_limit_s: 63.003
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
    x: 6.442
    y: 6.259
  waypoints:
  - - 6.442
    - 0.0
pedestrians:
- count: 3
  spawn:
    x:
    - 5.892
    - 5.992
    y:
    - 1.125
    - 6.425
  route:
  - - 5.942
    - 0.5
  - - 0.0
    - 0.5
  - - -1.5
    - 0.5
  speed_mean: 1.046
  speed_std: 0.05
  robot_aware: false
  spawn_spacing_m: 1.5
  route_jitter_m: 0.05
- count: 2
  spawn:
    x:
    - 5.892
    - 5.992
    y:
    - 2.898
    - 6.598
  route:
  - - 5.942
    - 0.5
  - - 0.0
    - 0.5
  - - -1.5
    - 0.5
  speed_mean: 1.3
  speed_std: 0.05
  robot_aware: false
  spawn_spacing_m: 1.5
  route_jitter_m: 0.05

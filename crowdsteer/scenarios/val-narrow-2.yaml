name: val-narrow-2
description: 'Generated scene (crowdsteer.world.procgen, seed 1000002): 1 turns, 0 branches, 0 obstacles,
  4 people.'
world: worlds/val-narrow-2.sdf
time_limit_s: 71.818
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
    x: 6.955
    y: -9.272
  waypoints:
  - - 6.955
    - 0.0
pedestrians:
- count: 2
  spawn:
    x:
    - 3.198
    - 6.898
    y:
    - 0.45
    - 0.55
  route:
  - - 0.0
    - 0.5
  - - -1.5
    - 0.5
  speed_mean: 0.656
  speed_std: 0.05
  robot_aware: false
  spawn_spacing_m: 1.5
  route_jitter_m: 0.05
- count: 2
  spawn:
    x:
    - 3.265
    - 6.265
    y:
    - -0.557
    - 0.557
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.465
  speed_std: 0.1
  robot_aware: false
  pairs: 1
  route_jitter_m: 0.3

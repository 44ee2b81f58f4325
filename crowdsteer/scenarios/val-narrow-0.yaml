name: val-narrow-0
description: 'Generated scene (crowdsteer.world.procgen, seed 1000000): 1 turns, 0 branches, 0 obstacles,
  5 people.'
world: worlds/val-narrow-0.sdf
time_limit_s: 72.276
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
    x: 6.098
    y: 10.312
  waypoints:
  - - 6.098
    - 0.0
pedestrians:
- count: 3
  spawn:
    x:
    - 5.548
    - 5.648
    y:
    - 4.178
    - 9.478
  route:
  - - 5.598
    - 0.5
  - - 0.0
    - 0.5
  - - -1.5
    - 0.5
  speed_mean: 1.259
  speed_std: 0.05
  robot_aware: false
  spawn_spacing_m: 1.5
  route_jitter_m: 0.05
- count: 2
  spawn:
    x:
    - 5.454
    - 6.742
    y:
    - 0.937
    - 3.937
  route:
  - - 6.098
    - 0.0
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.043
  speed_std: 0.1
  robot_aware: false
  pairs: 1
  route_jitter_m: 0.3

name: val-narrow-4
description: 'Generated scene (crowdsteer.world.procgen, seed 1000004): 1 turns, 0 branches, 0 obstacles,
  2 people.'
world: worlds/val-narrow-4.sdf
time_limit_s: 79.882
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
    x: 9.338
    y: 10.115
  waypoints:
  - - 9.338
    - 0.0
pedestrians:
- count: 2
  spawn:
    x:
    - 8.656
    - 10.021
    y:
    - 5.67
    - 8.67
  route:
  - - 9.338
    - 0.0
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.193
  speed_std: 0.1
  robot_aware: false
  pairs: 1
  route_jitter_m: 0.3

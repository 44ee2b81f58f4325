name: val-narrow-5
description: 'Generated scene (crowdsteer.world.procgen, seed 1000005): 1 turns, 0 branches, 0 obstacles,
  4 people.'
world: worlds/val-narrow-5.sdf
time_limit_s: 72.077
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
    x: 5.692
    y: 10.639
  waypoints:
  - - 5.692
    - 0.0
pedestrians:
- count: 4
  spawn:
    x:
    - 5.129
    - 6.254
    y:
    - 6.084
    - 9.084
  route:
  - - 5.692
    - 0.0
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 0.726
  speed_std: 0.1
  robot_aware: false
  pairs: 2
  route_jitter_m: 0.3

name: val-occluded-3
description: 'Generated scene (crowdsteer.world.procgen, seed 1000003): 2 turns, 3 branches, 0 obstacles,
  6 people.'
world: worlds/val-occluded-3.sdf
time_limit_s: 80.731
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
    x: -0.334
    y: 8.38
  waypoints:
  - - 5.539
    - 0.0
  - - 5.539
    - 8.38
pedestrians:
- count: 2
  spawn:
    x:
    - 3.0
    - 5.539
    y:
    - -0.43
    - 0.43
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 0.614
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.42977325339065886
- count: 1
  spawn:
    x:
    - 3.0
    - 5.539
    y:
    - -0.43
    - 0.43
  route:
  - - 5.539
    - 0.0
  - - 5.539
    - 8.38
  - - -0.834
    - 8.38
  speed_mean: 0.736
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.42977325339065886
- count: 3
  spawn:
    x:
    - -0.726
    - 2.274
    y:
    - 7.782
    - 8.978
  route:
  - - 5.539
    - 8.38
  - - 5.539
    - 0.0
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 0.782
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.5

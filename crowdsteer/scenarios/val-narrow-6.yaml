name: val-narrow-6
description: 'Generated scene (crowdsteer.world.procgen, seed 1000006): 0 turns, 0 branches, 0 obstacles,
  4 people.'
world: worlds/val-narrow-6.sdf
time_limit_s: 53.662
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
    x: 8.965
    y: 0.0
pedestrians:
- count: 2
  spawn:
    x:
    - 4.86
    - 7.86
    y:
    - -0.477
    - 0.477
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.211
  speed_std: 0.1
  robot_aware: false
  pairs: 1
  route_jitter_m: 0.3
- count: 2
  spawn:
    x:
    - 3.904
    - 6.904
    y:
    - -0.477
    - 0.477
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 0.656
  speed_std: 0.1
  robot_aware: false
  pairs: 1
  route_jitter_m: 0.3

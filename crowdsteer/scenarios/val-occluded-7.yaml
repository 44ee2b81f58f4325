name: val-occluded-7
description: 'Generated scene (crowdsteer.world.procgen, seed 1000007): 2 turns, 1 branches, 4 obstacles,
  6 people.'
world: worlds/val-occluded-7.sdf
time_limit_s: 91.235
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
    x: 16.933
    y: 7.061
  waypoints:
  - - 11.655
    - 0.0
  - - 11.655
    - 7.061
pedestrians:
- count: 4
  spawn:
    x:
    - 13.317
    - 16.317
    y:
    - 6.661
    - 7.461
  route:
  - - 11.655
    - 7.061
  - - 11.655
    - 0.0
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 0.771
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.4
- count: 1
  behaviour: stand
  spawn:
    x: 12.429
    y: 5.939
- count: 1
  behaviour: stand
  spawn:
    x: 12.429
    y: 4.191

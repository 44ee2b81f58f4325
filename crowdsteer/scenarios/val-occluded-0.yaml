name: val-occluded-0
description: 'Generated scene (crowdsteer.world.procgen, seed 1000000): 3 turns, 4 branches, 1 obstacles,
  8 people.'
world: worlds/val-occluded-0.sdf
time_limit_s: 109.365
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
    x: 13.189
    y: 3.567
  waypoints:
  - - 6.098
    - 0.0
  - - 6.098
    - 10.812
  - - 13.189
    - 10.812
pedestrians:
- count: 2
  spawn:
    x:
    - 5.548
    - 5.648
    y:
    - 3.099
    - 6.799
  route:
  - - 5.598
    - 0.5
  - - 0.0
    - 0.5
  - - -1.5
    - 0.5
  speed_mean: 0.805
  speed_std: 0.05
  robot_aware: false
  spawn_spacing_m: 1.5
  route_jitter_m: 0.05
- count: 3
  spawn:
    x:
    - 13.639
    - 13.739
    y:
    - 3.539
    - 8.839
  route:
  - - 13.689
    - 11.312
  - - 5.598
    - 11.312
  - - 5.598
    - 0.5
  - - 0.0
    - 0.5
  - - -1.5
    - 0.5
  speed_mean: 0.645
  speed_std: 0.05
  robot_aware: false
  spawn_spacing_m: 1.5
  route_jitter_m: 0.05
- count: 1
  behaviour: stand
  spawn:
    x: 12.502
    y: 8.714
- count: 1
  behaviour: stand
  spawn:
    x: 5.352
    y: 10.585
- count: 1
  behaviour: stand
  spawn:
    x: 5.352
    y: 7.597

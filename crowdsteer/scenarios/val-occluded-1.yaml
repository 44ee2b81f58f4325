name: val-occluded-1
description: 'Generated scene (crowdsteer.world.procgen, seed 1000001): 3 turns, 4 branches, 4 obstacles,
  5 people.'
world: worlds/val-occluded-1.sdf
time_limit_s: 110.943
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
    x: -3.173
    y: 15.82
  waypoints:
  - - 6.442
    - 0.0
  - - 6.442
    - 6.759
  - - -3.173
    - 6.759
pedestrians:
- count: 3
  spawn:
    x:
    - 2.901
    - 5.901
    y:
    - 5.975
    - 7.543
  route:
  - - 6.442
    - 6.759
  - - 6.442
    - 0.0
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 0.746
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.5
- count: 1
  behaviour: stand
  spawn:
    x: 5.802
    y: -0.637
- count: 1
  behaviour: stand
  spawn:
    x: 5.643
    y: 4.364

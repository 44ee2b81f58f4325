name: val-occluded-6
description: 'Generated scene (crowdsteer.world.procgen, seed 1000006): 2 turns, 3 branches, 6 obstacles,
  3 people.'
world: worlds/val-occluded-6.sdf
time_limit_s: 106.221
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
    x: 18.94
    y: -11.048
  waypoints:
  - - 9.465
    - 0.0
  - - 9.465
    - -11.048
pedestrians:
- count: 1
  behaviour: stand
  spawn:
    x: 8.464
    y: -0.591
- count: 1
  behaviour: stand
  spawn:
    x: 15.964
    y: -11.663
- count: 1
  behaviour: stand
  spawn:
    x: 9.436
    y: -0.591

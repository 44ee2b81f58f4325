name: val-pinch-1
description: 'Generated scene (crowdsteer.world.procgen, seed 1000001): 1 turns, 0 branches, 2 obstacles,
  0 people.'
world: worlds/val-pinch-1.sdf
time_limit_s: 63.003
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
    x: 6.442
    y: 6.259
  waypoints:
  - - 6.442
    - 0.0

name: val-pinch-0
description: 'Generated scene (crowdsteer.world.procgen, seed 1000000): 1 turns, 0 branches, 5 obstacles,
  0 people.'
world: worlds/val-pinch-0.sdf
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

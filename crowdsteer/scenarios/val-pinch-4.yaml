name: val-pinch-4
description: 'Generated scene (crowdsteer.world.procgen, seed 1000004): 1 turns, 0 branches, 6 obstacles,
  0 people.'
world: worlds/val-pinch-4.sdf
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

name: val-pinch-2
description: 'Generated scene (crowdsteer.world.procgen, seed 1000002): 1 turns, 0 branches, 4 obstacles,
  0 people.'
world: worlds/val-pinch-2.sdf
time_limit_s: 71.818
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
    x: 6.955
    y: -9.272
  waypoints:
  - - 6.955
    - 0.0

name: val-pinch-7
description: 'Generated scene (crowdsteer.world.procgen, seed 1000007): 0 turns, 0 branches, 3 obstacles,
  0 people.'
world: worlds/val-pinch-7.sdf
time_limit_s: 59.137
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
    x: 11.155
    y: 0.0

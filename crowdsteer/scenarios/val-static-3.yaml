name: val-static-3
description: 'Generated scene (crowdsteer.world.procgen, seed 1000003): 0 turns, 0 branches, 3 obstacles,
  0 people.'
world: worlds/val-static-3.sdf
time_limit_s: 43.848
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
    x: 5.039
    y: 0.0

name: val-chicane-6
description: 'Generated scene (crowdsteer.world.procgen, seed 1000006): 0 turns, 0 branches, 3 obstacles,
  0 people.'
world: worlds/val-chicane-6.sdf
time_limit_s: 53.662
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
    x: 8.965
    y: 0.0

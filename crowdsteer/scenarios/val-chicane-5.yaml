name: val-chicane-5
description: 'Generated scene (crowdsteer.world.procgen, seed 1000005): 1 turns, 0 branches, 3 obstacles,
  0 people.'
world: worlds/val-chicane-5.sdf
time_limit_s: 72.077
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
    x: 5.692
    y: 10.639
  waypoints:
  - - 5.692
    - 0.0

name: val-occluded-4
description: 'Generated scene (crowdsteer.world.procgen, seed 1000004): 3 turns, 7 branches, 3 obstacles,
  5 people.'
world: worlds/val-occluded-4.sdf
time_limit_s: 125.916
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
    x: 17.171
    y: 20.696
  waypoints:
  - - 9.338
    - 0.0
  - - 9.338
    - 10.615
  - - 17.171
    - 10.615
pedestrians:
- count: 2
  spawn:
    x:
    - 11.807
    - 14.807
    y:
    - 9.818
    - 11.412
  route:
  - - 9.338
    - 10.615
  - - 9.338
    - 0.0
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.354
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.5
- count: 3
  spawn:
    x:
    - 11.015
    - 14.015
    y:
    - 9.818
    - 11.412
  route:
  - - 9.338
    - 10.615
  - - 9.338
    - 0.0
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 0.647
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.5

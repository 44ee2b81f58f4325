name: val-occluded-2
description: 'Generated scene (crowdsteer.world.procgen, seed 1000002): 3 turns, 5 branches, 7 obstacles,
  5 people.'
world: worlds/val-occluded-2.sdf
time_limit_s: 119.163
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
    x: 14.819
    y: 0.801
  waypoints:
  - - 6.955
    - 0.0
  - - 6.955
    - -9.772
  - - 14.819
    - -9.772
pedestrians:
- count: 2
  spawn:
    x:
    - 10.489
    - 11.089
    y:
    - -12.528
    - -11.928
  route:
  - - 10.789
    - -7.317
  speed_mean: 1.499
  speed_std: 0.1
  robot_aware: false
  start_time_s:
  - 22.269
  - 34.269
  route_jitter_m: 0.2
- count: 3
  spawn:
    x:
    - 7.657
    - 12.957
    y:
    - -9.322
    - -9.222
  route:
  - - 7.455
    - -9.272
  - - 7.455
    - 0.5
  - - 0.0
    - 0.5
  - - -1.5
    - 0.5
  speed_mean: 0.557
  speed_std: 0.05
  robot_aware: false
  spawn_spacing_m: 1.5
  route_jitter_m: 0.05

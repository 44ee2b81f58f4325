name: val2-ranks-6
description: 'Generated scene (crowdsteer.world.procgen, seed 1000006): 0 turns, 0 branches, 0 obstacles,
  12 people.'
world: worlds/val2-ranks-6.sdf
time_limit_s: 68.534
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
    x: 14.914
    y: 0.0
pedestrians:
- count: 4
  spawn:
    x:
    - 5.782
    - 8.782
    y:
    - -1.866
    - 1.866
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.045
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.5
- count: 1
  spawn:
    x:
    - -2.2
    - -1.0
    y:
    - -1.966
    - 1.966
  route:
  - - 15.414
    - 0.0
  speed_mean: 1.147
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.2
  start_time_s:
  - 0.0
  - 4.0
- count: 5
  spawn:
    x:
    - 14.991
    - 15.991
    y:
    - -1.916
    - 1.916
  route:
  - - -1.5
    - 0.0
  speed_mean: 0.929
  speed_std: 0.1
  robot_aware: false
  layout: row
  pairs: 0
  route_jitter_m: 0.2
- count: 2
  spawn:
    x:
    - -2.2
    - -1.0
    y:
    - -1.966
    - 1.966
  route:
  - - 15.414
    - 0.0
  speed_mean: 1.187
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.2
  start_time_s:
  - 0.0
  - 4.0

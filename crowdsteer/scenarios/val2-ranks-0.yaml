name: val2-ranks-0
description: 'Generated scene (crowdsteer.world.procgen, seed 1000000): 0 turns, 0 branches, 0 obstacles,
  15 people.'
world: worlds/val2-ranks-0.sdf
time_limit_s: 70.187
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
    x: 15.575
    y: 0.0
pedestrians:
- count: 2
  spawn:
    x:
    - -2.2
    - -1.0
    y:
    - -1.637
    - 1.637
  route:
  - - 16.075
    - 0.0
  speed_mean: 1.106
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.2
  start_time_s:
  - 0.0
  - 4.0
- count: 2
  spawn:
    x:
    - 9.215
    - 12.215
    y:
    - -1.537
    - 1.537
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.035
  speed_std: 0.1
  robot_aware: false
  pairs: 1
  route_jitter_m: 0.3
- count: 4
  spawn:
    x:
    - 8.529
    - 11.529
    y:
    - -1.537
    - 1.537
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.255
  speed_std: 0.1
  robot_aware: false
  pairs: 2
  route_jitter_m: 0.3
- count: 2
  spawn:
    x:
    - -2.2
    - -1.0
    y:
    - -1.637
    - 1.637
  route:
  - - 16.075
    - 0.0
  speed_mean: 1.118
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.2
  start_time_s:
  - 0.0
  - 4.0
- count: 5
  spawn:
    x:
    - 4.186
    - 5.186
    y:
    - -1.587
    - 1.587
  route:
  - - -1.5
    - 0.0
  speed_mean: 1.211
  speed_std: 0.1
  robot_aware: false
  layout: row
  pairs: 1
  route_jitter_m: 0.2

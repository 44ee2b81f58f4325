name: val2-ranks-2
description: 'Generated scene (crowdsteer.world.procgen, seed 1000002): 0 turns, 0 branches, 0 obstacles,
  23 people.'
world: worlds/val2-ranks-2.sdf
time_limit_s: 70.147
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
    x: 15.559
    y: 0.0
pedestrians:
- count: 1
  spawn:
    x:
    - -2.2
    - -1.0
    y:
    - -2.24
    - 2.24
  route:
  - - 16.059
    - 0.0
  speed_mean: 1.182
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.2
  start_time_s:
  - 0.0
  - 4.0
- count: 6
  spawn:
    x:
    - 7.91
    - 8.91
    y:
    - -2.19
    - 2.19
  route:
  - - -1.5
    - 0.0
  speed_mean: 1.185
  speed_std: 0.1
  robot_aware: false
  layout: row
  pairs: 1
  route_jitter_m: 0.2
- count: 4
  spawn:
    x:
    - 10.978
    - 13.978
    y:
    - -2.14
    - 2.14
  route:
  - - 16.059
    - 0.0
  speed_mean: 1.212
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.5
- count: 6
  spawn:
    x:
    - 15.632
    - 16.632
    y:
    - -2.19
    - 2.19
  route:
  - - -1.5
    - 0.0
  speed_mean: 0.914
  speed_std: 0.1
  robot_aware: false
  layout: row
  pairs: 0
  route_jitter_m: 0.2
- count: 6
  spawn:
    x:
    - 11.972
    - 12.972
    y:
    - -2.19
    - 2.19
  route:
  - - -1.5
    - 0.0
  speed_mean: 1.112
  speed_std: 0.1
  robot_aware: false
  layout: row
  pairs: 0
  route_jitter_m: 0.2

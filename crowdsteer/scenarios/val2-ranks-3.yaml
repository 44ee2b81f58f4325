name: val2-ranks-3
description: 'Generated scene (crowdsteer.world.procgen, seed 1000003): 0 turns, 0 branches, 0 obstacles,
  18 people.'
world: worlds/val2-ranks-3.sdf
time_limit_s: 65.744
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
    x: 13.798
    y: 0.0
pedestrians:
- count: 6
  spawn:
    x:
    - 8.077
    - 9.077
    y:
    - -2.171
    - 2.171
  route:
  - - -1.5
    - 0.0
  speed_mean: 1.281
  speed_std: 0.1
  robot_aware: false
  layout: row
  pairs: 1
  route_jitter_m: 0.2
- count: 6
  spawn:
    x:
    - 11.272
    - 12.272
    y:
    - -2.171
    - 2.171
  route:
  - - -1.5
    - 0.0
  speed_mean: 1.324
  speed_std: 0.1
  robot_aware: false
  layout: row
  pairs: 3
  route_jitter_m: 0.2
- count: 3
  spawn:
    x:
    - 6.014
    - 9.014
    y:
    - -2.121
    - 2.121
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.085
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.5
- count: 1
  spawn:
    x:
    - -2.2
    - -1.0
    y:
    - -2.221
    - 2.221
  route:
  - - 14.298
    - 0.0
  speed_mean: 1.378
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.2
  start_time_s:
  - 0.0
  - 4.0
- count: 2
  spawn:
    x:
    - 9.835
    - 12.835
    y:
    - -2.121
    - 2.121
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.264
  speed_std: 0.1
  robot_aware: false
  pairs: 1
  route_jitter_m: 0.3

name: val-dense-3
description: 'Generated scene (crowdsteer.world.procgen, seed 1000003): 0 turns, 0 branches, 0 obstacles,
  17 people.'
world: worlds/val-dense-3.sdf
time_limit_s: 60.744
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
    x: 11.798
    y: 0.0
pedestrians:
- count: 4
  spawn:
    x:
    - 5.493
    - 8.493
    y:
    - -2.216
    - 2.216
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 0.696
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
    - -2.316
    - 2.316
  route:
  - - 12.298
    - 0.0
  speed_mean: 1.449
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.2
  start_time_s:
  - 0.0
  - 4.0
- count: 2
  spawn:
    x:
    - 4.562
    - 7.562
    y:
    - -2.216
    - 2.216
  route:
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.188
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.5
- count: 6
  spawn:
    x:
    - 6.421
    - 7.421
    y:
    - -2.266
    - 2.266
  route:
  - - -1.5
    - 0.0
  speed_mean: 1.055
  speed_std: 0.1
  robot_aware: false
  layout: row
  pairs: 0
  route_jitter_m: 0.2
- count: 1
  behaviour: stand
  spawn:
    x: 10.638
    y: 2.266
- count: 1
  behaviour: stand
  spawn:
    x: 10.191
    y: -2.266
- count: 1
  behaviour: stand
  spawn:
    x: 4.706
    y: 2.266

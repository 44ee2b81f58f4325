name: val-occluded-5
description: 'Generated scene (crowdsteer.world.procgen, seed 1000005): 3 turns, 2 branches, 5 obstacles,
  7 people.'
world: worlds/val-occluded-5.sdf
time_limit_s: 110.232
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
    x: 0.547
    y: 20.756
  waypoints:
  - - 5.692
    - 0.0
  - - 5.692
    - 11.139
  - - 0.547
    - 11.139
pedestrians:
- count: 2
  spawn:
    x:
    - -0.197
    - 1.291
    y:
    - 15.083
    - 18.083
  route:
  - - 0.547
    - 11.139
  - - 5.692
    - 11.139
  - - 5.692
    - 0.0
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 1.042
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.5
- count: 4
  spawn:
    x:
    - 5.055
    - 6.329
    y:
    - 3.636
    - 6.636
  route:
  - - 5.692
    - 0.0
  - - 0.0
    - 0.0
  - - -1.5
    - 0.0
  speed_mean: 0.61
  speed_std: 0.1
  robot_aware: false
  route_jitter_m: 0.5
- count: 1
  behaviour: stand
  spawn:
    x: 5.005
    y: 2.098

name: occluded-ped-blind
description: "Stress variant of Occluded-Ped, not in Table 1: 2 m corridor with three sharp turns and one-sided 0.9 m pinch points; robot-blind pedestrians hidden behind corners walk the corridor centre line toward the robot (LPS < 1 m)."
world: worlds/occluded.sdf
time_limit_s: 150
lps_m: 1.0
lps_source: static
robots:
  - profile: turtlebot2
    start: {x: 0.0, y: [-0.3, 0.3], yaw: 0.0}
    goal: {x: 16.0, y: 11.0}
    waypoints: [[8.0, 0.0], [8.0, 7.0], [16.0, 7.0]]
pedestrians:
  # Around the first corner, walking down leg B toward the robot.
  - count: 2
    spawn: {x: [7.4, 8.6], y: [5.5, 7.5]}
    route: [[7.45, 3.5], [8.0, 0.0], [0.0, 0.0]]
    route_jitter_m: 0.1
    speed_mean: 1.1
    start_time_s: [4.0, 14.0]
  # Around the second corner, walking west along leg C toward the robot.
  - count: 2
    spawn: {x: [13.5, 16.5], y: [6.5, 7.5]}
    route: [[12.0, 7.55], [8.0, 7.0], [8.0, 0.0]]
    route_jitter_m: 0.1
    speed_mean: 1.1
    start_time_s: [14.0, 28.0]
  # In the last leg, walking south toward the robot's goal side.
  - count: 1
    spawn: {x: [15.5, 16.5], y: [10.0, 11.5]}
    route: [[16.0, 7.0], [12.0, 7.55], [8.0, 7.0]]
    speed_mean: 1.0
    start_time_s: [25.0, 40.0]

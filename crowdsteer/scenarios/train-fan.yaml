name: train-fan
description: "Fan et al.'s training scene: six cooperative robots cross a 4 m circle to jittered antipodal goals; no pedestrians."
world: worlds/open.sdf
time_limit_s: 40
robots:
  - {profile: turtlebot2, face_goal: true, start: {x: [3.40, 4.60], y: [-0.60, 0.60], yaw: [-0.5, 0.5]}, goal: {x: [-4.60, -3.40], y: [-0.60, 0.60]}}
  - {profile: turtlebot2, face_goal: true, start: {x: [1.40, 2.60], y: [2.86, 4.06], yaw: [-0.5, 0.5]}, goal: {x: [-2.60, -1.40], y: [-4.06, -2.86]}}
  - {profile: turtlebot2, face_goal: true, start: {x: [-2.60, -1.40], y: [2.86, 4.06], yaw: [-0.5, 0.5]}, goal: {x: [1.40, 2.60], y: [-4.06, -2.86]}}
  - {profile: turtlebot2, face_goal: true, start: {x: [-4.60, -3.40], y: [-0.60, 0.60], yaw: [-0.5, 0.5]}, goal: {x: [3.40, 4.60], y: [-0.60, 0.60]}}
  - {profile: turtlebot2, face_goal: true, start: {x: [-2.60, -1.40], y: [-4.06, -2.86], yaw: [-0.5, 0.5]}, goal: {x: [1.40, 2.60], y: [2.86, 4.06]}}
  - {profile: turtlebot2, face_goal: true, start: {x: [1.40, 2.60], y: [-4.06, -2.86], yaw: [-0.5, 0.5]}, goal: {x: [-2.60, -1.40], y: [2.86, 4.06]}}

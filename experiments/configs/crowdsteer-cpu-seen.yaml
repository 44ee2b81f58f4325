# As crowdsteer-cpu-mixed, but the teacher plans only against the walkers the lidar reaches now
# (pretrain.teacher_sensed_only; their futures still come from the crowd's model), so that fewer
# labels depend on what the student cannot sense, and train-crowd is drawn twice as often.
# The teacher so restricted (0.15 / 0.05 m margins): dense-ped 7/10, train-crowd 3/4 (seeds 1000 /
# 7000); with constant-velocity forecasts as well, dense-ped 2/5, train-crowd 1/4. The students of
# this header and of crowdsteer-cpu-seen-more were trained before the visibility test moved from
# the robot's centre to the lidar's mount (5 cm ahead): on dense-ped seeds 1000-1004 that moved
# the teacher from 4/5 to 3/5.
# Warm start only: run with `--stop-after 0`.
# Measured (2026-12-15, 18 min on 2 cores): goal rate of the executed mix per round 0.85 / 0.71 /
# 0.53 / 0.34. Validation (16 episodes, seed 7000, as crowdsteer-cpu-teacher's header): 0.50 /
# 0.62 / 0.94 / 0.19 / 0.19 / 0.12, the first student to solve any train-crowd episode (2/16; the
# default 0.44 / 0.25 / 0.81 / 0.25 / 0.00 / 0.00, crowdsteer-cpu-mixed 0.50 / 0.69 / 0.56 / 0.12
# / 0.50 / 0.00). Table 1 (30 episodes, seed 1000): 0.40 (18 collisions) / 0.00 / 0.00 / 0.13,
# below the default's 1.00 / 0.00 / 0.00 / 0.17: not shipped.
method: crowdsteer-cpu
seed: 0
workers: 2
backend: local
checkpoint_every: 2
init_checkpoint: models/crowdsteer-cpu.pt
pretrain:
  expert: mixed
  teacher_margin_m: 0.15
  teacher_wall_margin_m: 0.05
  teacher_sensed_only: true
  steps: 16000
  epochs: 10
  action_noise: 0.1
  scenarios: [train-static-random, train-gaps-a, train-gaps-b, train-obstacles, train-corridor, train-crowd, train-crowd]
  dagger_rounds: 3
  dagger_steps: 8000
  dagger_epochs: 6
  dagger_beta: 0.5
ppo: {objective: kl, epochs: 4, minibatch: 256, lr: 0.0003, entropy_coef: 0.0}
stages:
  - {name: crowd, scenarios: [train-crowd, train-obstacles, train-corridor, train-gaps-a], iterations: 12, steps_per_iteration: 2048, world: drake}

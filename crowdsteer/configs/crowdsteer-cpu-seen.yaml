# As crowdsteer-cpu-mixed, but the teacher plans only against the walkers the lidar reaches now
# (pretrain.teacher_sensed_only; their futures still come from the crowd's model), so that fewer
# labels depend on what the student cannot sense, and train-crowd is drawn twice as often.
# The teacher so restricted (0.15 / 0.05 m margins): dense-ped 4/5, train-crowd 2/3 (seeds 1000 /
# 7000); with constant-velocity forecasts instead, dense-ped 2/5, train-crowd 1/4.
# Warm start only: run with `--stop-after 0`.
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
  - {name: crowd, scenarios: [train-crowd, train-obstacles, train-corridor, train-gaps-a], iterations: 12, steps_per_iteration: 2048}

# As crowdsteer-cpu-teacher, but the teacher labels only the scenes with pedestrians (DWA keeps
# labelling the static ones, where the default learnt Narrow-Static from it) and keeps 0.15 m from
# walkers and 0.05 m from walls instead of 0.02 / 0.01 (a student's small errors then still clear
# them). The teacher with these margins: dense-ped 4/4, train-crowd 3/4 (1 timeout), seeds 1000 /
# 7000. Warm start only: run with `--stop-after 0`.
# Measured (2026-12-15, 22 min on 2 cores): goal rate of the executed mix per round 0.96 / 0.74 /
# 0.61 / 0.29. Validation (16 episodes, seed 7000, as crowdsteer-cpu-teacher's header): 0.50 /
# 0.69 / 0.56 / 0.12 / 0.50 / 0.00 (the default: 0.44 / 0.25 / 0.81 / 0.25 / 0.00 / 0.00).
# Table 1 (30 episodes, seed 1000): 0.83 (5 timeouts) / 0.00 / 0.00 / 0.00, against the default's
# 1.00 / 0.00 / 0.00 / 0.17: not shipped. Better held-out training-scene success did not carry to
# the test scenes; the student never solved train-crowd (0/16), where the teacher does (3/4).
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
  steps: 12000
  epochs: 10
  action_noise: 0.1
  scenarios: [train-static-random, train-gaps-a, train-gaps-b, train-obstacles, train-corridor, train-crowd]
  dagger_rounds: 3
  dagger_steps: 6000
  dagger_epochs: 6
  dagger_beta: 0.5
ppo: {objective: kl, epochs: 4, minibatch: 256, lr: 0.0003, entropy_coef: 0.0}
stages:
  - {name: crowd, scenarios: [train-crowd, train-obstacles, train-corridor, train-gaps-a], iterations: 12, steps_per_iteration: 2048, world: drake}

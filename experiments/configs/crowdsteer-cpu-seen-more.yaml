# Four more DAgger rounds with the sensed-only teacher, from crowdsteer-cpu-seen's result: first
# `crowdsteer train --config experiments/configs/crowdsteer-cpu-seen.yaml --out runs/seen --stop-after 0`, then
# `crowdsteer train --config experiments/configs/crowdsteer-cpu-seen-more.yaml --out runs/seen-more --stop-after 0` from the
# repository root (the aggregate starts afresh: 8,000 demonstration samples + 4 x 10,000 DAgger).
# Measured (2026-12-15, 21 min on 2 cores): goal rate of the executed mix per round 0.90 / 0.81 /
# 0.51 / 0.68 / 0.44. Validation (16 episodes, seed 7000, as crowdsteer-cpu-teacher's header):
# 0.59 / 0.88 / 0.88 / 0.44 / 0.44 / 0.12, the best of every student so far (mean 0.56; the
# default 0.29, crowdsteer-cpu-seen 0.43). Table 1 (30 episodes, seed 1000): 1.00 / 0.00 / 0.00 /
# 0.07, against the default's 1.00 / 0.00 / 0.00 / 0.17: not shipped.
method: crowdsteer-cpu
seed: 1
workers: 2
backend: local
checkpoint_every: 2
init_checkpoint: runs/seen/checkpoints/pretrained.pt
pretrain:
  expert: mixed
  teacher_margin_m: 0.15
  teacher_wall_margin_m: 0.05
  teacher_sensed_only: true
  steps: 8000
  epochs: 6
  action_noise: 0.1
  scenarios: [train-static-random, train-gaps-a, train-gaps-b, train-obstacles, train-corridor, train-crowd, train-crowd]
  dagger_rounds: 4
  dagger_steps: 10000
  dagger_epochs: 5
  dagger_beta: 0.5
ppo: {objective: kl, epochs: 4, minibatch: 256, lr: 0.0003, entropy_coef: 0.0}
stages:
  - {name: crowd, scenarios: [train-crowd, train-obstacles, train-corridor, train-gaps-a], iterations: 12, steps_per_iteration: 2048, world: drake}

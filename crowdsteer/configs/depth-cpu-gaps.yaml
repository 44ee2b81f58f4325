# The 'depth-cpu' ablation's recipe since 2026-12-15: exactly the shipped default's
# (crowdsteer-cpu-gaps.yaml) with the lidar branch removed, so that Table 1 compares sensors, not
# training recipes. Only the warm start is run (--stop-after 0), as for the default.
# 2026-12-15 (56 min, sharing the CPU with evaluations): goal rate of the executed mix per round
# 0.26 / 0.35 / 0.30 / 0.18. Table 1 (30 episodes, seed 1000): 0.00 / 0.00 / 0.00 / 0.00, every
# episode a collision (the default with the lidar branch: 1.00 / 0.00 / 0.00 / 0.17).
method: depth-cpu
seed: 0
workers: 2
backend: local
checkpoint_every: 2
pretrain:
  steps: 20000
  epochs: 20
  action_noise: 0.2
  scenarios: [train-static-random, train-gaps-a, train-gaps-b, train-obstacles, train-corridor]
  dagger_rounds: 3
  dagger_steps: 8000
  dagger_epochs: 8
  dagger_beta: 0.5
ppo: {objective: kl, epochs: 4, minibatch: 256, lr: 0.0003, entropy_coef: 0.0}
stages:
  - {name: static, scenarios: [train-static, train-static-random, train-gaps-a, train-gaps-b], iterations: 8, steps_per_iteration: 2048, world: drake}
  - {name: obstacles, scenarios: [train-obstacles], iterations: 12, steps_per_iteration: 2048, world: drake}
  - {name: corridor, scenarios: [train-corridor, train-static-random, train-gaps-a, train-gaps-b], iterations: 12, steps_per_iteration: 2048, world: drake}

# crowdsteer-cpu warm-started by DWA cloning plus DAgger rounds, as crowdsteer-cpu-dagger, with
# narrow-passage training scenes added (train-gaps-a/b: partitions with 0.70-1.00 m gaps in a
# 3 m corridor; not the Narrow-Static layout). An experiment of 2026-12-14 found that no training scene had gaps
# as narrow as the test's and that the cloned policy hit the first block of narrow-static.
# The shipped default's recipe since 2026-12-15: warm start only (`--stop-after 0`; 20,000 DART +
# 3 x 8,000 DAgger samples, ~17 min on 2 cores; goal rate of the executed mix per round 0.26 /
# 0.37 / 0.31 / 0.24). Validation, 16 episodes, seed 7000, success static-random / gaps-a /
# gaps-b / obstacles / corridor: 0.44 / 0.25 / 0.81 / 0.25 / 0.00 (former default 0.28 / 0.00 /
# 0.06 / 0.00 / 0.06). Table 1 (30 episodes, seed 1000): 1.00 / 0.00 / 0.00 / 0.17. The PPO
# stages below were not run.
method: crowdsteer-cpu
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

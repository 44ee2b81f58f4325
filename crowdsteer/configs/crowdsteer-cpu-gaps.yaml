# crowdsteer-cpu warm-started by DWA cloning plus DAgger rounds, as crowdsteer-cpu-dagger, with
# narrow-passage training scenes added (train-gaps-a/b: partitions with 0.70-1.00 m gaps in a
# 3 m corridor; not the Narrow-Static layout). Session 6 found that no training scene had gaps
# as narrow as the test's and that the cloned policy hit the first block of narrow-static.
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
  - {name: static, scenarios: [train-static, train-static-random, train-gaps-a, train-gaps-b], iterations: 8, steps_per_iteration: 2048}
  - {name: obstacles, scenarios: [train-obstacles], iterations: 12, steps_per_iteration: 2048}
  - {name: corridor, scenarios: [train-corridor, train-static-random, train-gaps-a, train-gaps-b], iterations: 12, steps_per_iteration: 2048}

# crowdsteer-cpu warm-started by DWA cloning plus DAgger rounds (the cloned policy drives, DWA
# labels the states it reaches), on the same training scenes as crowdsteer-cpu-bc, then the same
# PPO curriculum. Results of this recipe are recorded below once measured.
method: crowdsteer-cpu
seed: 0
workers: 2
backend: local
checkpoint_every: 2
pretrain:
  steps: 16000
  epochs: 20
  action_noise: 0.2
  scenarios: [train-static-random, train-obstacles, train-corridor]
  dagger_rounds: 3
  dagger_steps: 8000
  dagger_epochs: 8
  dagger_beta: 0.5
ppo: {objective: kl, epochs: 4, minibatch: 256, lr: 0.0003, entropy_coef: 0.0}
stages:
  - {name: static, scenarios: [train-static, train-static-random], iterations: 8, steps_per_iteration: 2048}
  - {name: obstacles, scenarios: [train-obstacles], iterations: 12, steps_per_iteration: 2048}
  - {name: corridor, scenarios: [train-corridor, train-static-random], iterations: 12, steps_per_iteration: 2048}

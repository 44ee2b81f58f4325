# The former default policy's recipe (models/crowdsteer-cpu-ppo.pt): crowdsteer-cpu,
# warm-started by behaviour cloning of DWA on the training scenes, then PPO (the paper's
# adaptive-KL objective) through the curriculum.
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
ppo: {objective: kl, epochs: 4, minibatch: 256, lr: 0.0003, entropy_coef: 0.0}
stages:
  - {name: static, scenarios: [train-static, train-static-random], iterations: 8, steps_per_iteration: 2048, world: drake}
  - {name: obstacles, scenarios: [train-obstacles], iterations: 12, steps_per_iteration: 2048, world: drake}
  - {name: corridor, scenarios: [train-corridor, train-static-random], iterations: 12, steps_per_iteration: 2048, world: drake}

# The paper's recipe for 'crowdsteer': pure PPO (adaptive-KL objective) through the three-stage curriculum
# (static with 2 robots, fixed then random goals -> static and dynamic obstacles -> occluded
# corridor with simple static scenes in parallel). The paper reports convergence after ~100
# iterations and stability after ~200. The paper-sized branches need a GPU: ~24 ms per sample forward+backward on the 2-core CPU.
method: crowdsteer
seed: 0
workers: 2
backend: local
checkpoint_every: 5
ppo: {objective: kl, epochs: 4, minibatch: 256, lr: 0.0003}
stages:
  - {name: static-fixed, scenarios: [train-static], iterations: 40, steps_per_iteration: 4096, world: drake}
  - {name: static-random, scenarios: [train-static-random], iterations: 40, steps_per_iteration: 4096, world: drake}
  - {name: obstacles, scenarios: [train-obstacles], iterations: 60, steps_per_iteration: 4096, world: drake}
  - {name: corridor, scenarios: [train-corridor, train-static-random], iterations: 60, steps_per_iteration: 4096, world: drake}

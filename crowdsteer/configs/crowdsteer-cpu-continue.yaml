# More PPO for the shipped default policy: starts from models/crowdsteer-cpu.pt (behaviour cloning
# of DWA + 32 PPO iterations, see its model card) instead of redoing the warm start, with the
# longer discount that kept the cloned behaviour in the `empty` learning check (gamma 0.995,
# GAE lambda 0.99; with 0.99 PPO after cloning lowered success there) and a smaller step size for
# fine-tuning. Stages: the two training scenes with pedestrians and obstacles.
# Measured (session 4; 120 iterations, 245,794 env steps, 30.1 min of rollouts + updates at
# 131-142 env steps/s): on held-out seeds of the training scenes (16 episodes each, seed 7000,
# mean action) success went 0.00 -> 0.19 on train-obstacles but 0.06 -> 0.00 on train-corridor;
# no clear gain, so the shipped checkpoint was NOT replaced. Stochastic training success stayed
# at 0.0-0.15 (obstacles) and 0.0-0.5 (corridor, 4-11 episodes per iteration).
method: crowdsteer-cpu
seed: 1
workers: 2
backend: local
checkpoint_every: 2
init_checkpoint: models/crowdsteer-cpu.pt
ppo: {objective: kl, epochs: 4, minibatch: 256, lr: 0.0001, entropy_coef: 0.0, kl_target: 0.005, gae_lambda: 0.99, gamma: 0.995}
stages:
  - {name: obstacles, scenarios: [train-obstacles], iterations: 60, steps_per_iteration: 2048}
  - {name: corridor, scenarios: [train-corridor, train-static-random], iterations: 60, steps_per_iteration: 2048}

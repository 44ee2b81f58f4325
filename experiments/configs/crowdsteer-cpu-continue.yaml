# More PPO for the former default policy: starts from models/crowdsteer-cpu-ppo.pt (cloning
# of DWA + 32 PPO iterations, see its model card) instead of redoing the warm start, with a long
# discount and a smaller step size for fine-tuning. Stages: the two training scenes with
# pedestrians and obstacles. Validation: held-out seeds of those scenes, 16 episodes each,
# `crowdsteer evaluate --methods policy:RUN/checkpoints/latest.pt --scenarios
# train-obstacles,train-corridor --episodes 16 --seed 7000`; the shipped checkpoint scores
# 0.00 (obstacles) / 0.06 (corridor) success there, collisions 0.88 / 0.94.
# - 2026-12-14: gamma 0.995, 60 + 60 iterations (245,794 env steps, 30 min): 0.19 / 0.00 (no clear
#   gain; not shipped).
# - 2026-12-14 (this file): gamma 0.999, the discount that fixed PPO-after-cloning in the `empty`
#   learning check, 30 + 30 iterations (122,904 env steps, 11.5 min at ~158 env steps/s):
#   0.19 / 0.06 success, collisions 0.75 / 0.94. Table 1 of this checkpoint (README's command,
#   30 episodes, seed 1000): success 0.00 / 0.00 / 0.00 / 0.10 (narrow-static / narrow-ped /
#   occluded-ped / dense-ped), the same as the shipped one; collisions 0.00 / 1.00 / 1.00 / 0.87;
#   on narrow-static it now stops after ~1.1 m and is declared stuck. Not shipped.
method: crowdsteer-cpu
seed: 1
workers: 2
backend: local
checkpoint_every: 2
init_checkpoint: models/crowdsteer-cpu-ppo.pt
ppo: {objective: kl, epochs: 4, minibatch: 256, lr: 0.0001, entropy_coef: 0.0, kl_target: 0.005, gae_lambda: 0.99, gamma: 0.999}
stages:
  - {name: obstacles, scenarios: [train-obstacles], iterations: 30, steps_per_iteration: 2048, world: drake}
  - {name: corridor, scenarios: [train-corridor, train-static-random], iterations: 30, steps_per_iteration: 2048, world: drake}

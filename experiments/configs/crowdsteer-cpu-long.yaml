# A long PPO continuation of the former default policy (models/crowdsteer-cpu-ppo.pt) with the
# settings crowdsteer-cpu-continue validated on 2026-12-14 (gamma 0.999, lr 1e-4, KL target 0.005),
# on all three training scene types at once (obstacles, corridor, random static goals) so that no
# stage forgets another. Sized for ~75 min of the 2-core CPU (~155 env steps/s); `--resume`
# continues a killed run exactly.
# 2026-12-14: stopped by hand after 188 of the 330 iterations (385,106 env steps, ~40 min at
# 155-161 env steps/s) because the training statistics did not improve: goal rate of the
# stochastic policy per 30 iterations 0.07 / 0.17 / 0.06 / 0.08 / 0.07 / 0.06, collisions
# 0.65 / 0.60 / 0.59 / 0.58 / 0.61 / 0.66 (the last 8 iterations: 0.06 goal, 0.75 collision).
# Validation of its latest.pt (`crowdsteer evaluate --methods policy:RUN/checkpoints/latest.pt
# --scenarios train-static-random,train-obstacles,train-corridor --episodes 16 --seed 7000`):
# success 0.06 / 0.00 / 0.06, collisions 0.00 / 0.44 / 0.94 (shipped default: 0.28 / 0.00 / 0.06,
# collisions 0.00 / 0.88 / 0.94). It collides less among the walkers but reaches fewer goals
# (more timeouts): worse, not shipped. Table 1 was not run for it.
method: crowdsteer-cpu
seed: 2
workers: 2
backend: local
checkpoint_every: 2
init_checkpoint: models/crowdsteer-cpu-ppo.pt
ppo: {objective: kl, epochs: 4, minibatch: 256, lr: 0.0001, entropy_coef: 0.0, kl_target: 0.005, gae_lambda: 0.99, gamma: 0.999}
stages:
  - {name: mixed, scenarios: [train-obstacles, train-corridor, train-static-random], iterations: 330, steps_per_iteration: 2048, world: drake}

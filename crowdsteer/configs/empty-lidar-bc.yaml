# Learning check, warm-start path: DWA demonstrations (6,000 samples, DART noise) cloned into the
# lidar network, two critic-only PPO iterations (so the first policy steps use a fitted baseline),
# then six PPO actor iterations (the paper's adaptive-KL objective), 2,048 samples each.
# Measured (2026-12-13), mean policy on held-out seeds 5000-5019 of `empty`:
# - with the default discount (gamma 0.99) PPO after cloning LOWERS success (1.0 after cloning ->
#   0.25-0.7 over six settings incl. a DAPG term and GAE lambda 0.99): the mean policy speeds up
#   by ~0.03 m/s and then orbits goals it cannot turn onto at |w| <= 0.3 rad/s;
# - with gamma 0.995 and lambda 0.99 it mostly keeps it: seeds 0/1/2/3 -> 0.90/0.60/0.95/1.00
#   after PPO (1.0/1.0/1.0/0.95 after cloning). The test uses this file's seed 0.
# - 2026-12-14, after float-level changes in the rollouts (critic batched at flush, channels-last
#   update): seeds 0/1/2/3 -> 0.65/0.60/0.95/1.00 after PPO with gamma 0.995 (seed 0: 1.0 after
#   cloning). Why (seed 1, 20 held-out episodes): cloning drives slowly (mean v 0.21-0.39 m/s,
#   all 20 reached); PPO speeds the mean policy up to 0.62-0.77 m/s but keeps |w| <= 0.26 rad/s,
#   just under r_osc's 0.3 threshold, and in the failures passes 0.3-1.1 m from the goal, then
#   circles on a 1.3-3 m radius until the timeout. The discount pays for arriving sooner; the
#   orbit's missing +20 lies beyond its horizon. Tried without a fix (2 seeds each): a DAPG
#   term (bc_coef 0.5, bc_decay 0.9) 0.60/0.70; four critic-only iterations 0.65/0.95; 14 PPO
#   iterations 0.65/0.90; a smaller PPO-start log-std (-2.3, 2026-12-14) 0.65/0.70.
# - 2026-12-14: gamma 0.999 (below; a horizon of ~1,000 steps, longer than the 300-step episode,
#   so arriving late costs almost nothing and missing the goal costs the full +20): seeds
#   0/1/2/3/4/5 -> 1.0/1.0/1.0/0.9/1.0/0.8 after PPO, no collisions (the misses time out).
#   The test asserts >= 0.8 after PPO with seed 0.
method: lidar
seed: 0
workers: 2
backend: local
checkpoint_every: 5
pretrain: {steps: 6000, epochs: 30, log_std: -1.6, value_iterations: 2}
ppo: {objective: kl, epochs: 4, minibatch: 256, lr: 0.0001, entropy_coef: 0.0, kl_target: 0.005, gae_lambda: 0.99, gamma: 0.999}
stages:
  - {name: empty, scenarios: [empty], iterations: 8, steps_per_iteration: 2048}

# Learning check, warm-start path: DWA demonstrations (6,000 samples, DART noise) cloned into the
# lidar network, two critic-only PPO iterations (so the first policy steps use a fitted baseline),
# then six PPO actor iterations (the paper's adaptive-KL objective), 2,048 samples each.
# Measured (session 3), mean policy on held-out seeds 5000-5019 of `empty`:
# - with the default discount (gamma 0.99) PPO after cloning LOWERS success (1.0 after cloning ->
#   0.25-0.7 over six settings incl. a DAPG term and GAE lambda 0.99): the mean policy speeds up
#   by ~0.03 m/s and then orbits goals it cannot turn onto at |w| <= 0.3 rad/s;
# - with gamma 0.995 and lambda 0.99 (below) it keeps it: seeds 0/1/2/3 -> 0.90/0.60/0.95/1.00
#   after PPO (1.0/1.0/1.0/0.95 after cloning). The test uses this file's seed 0.
# - session 4, after float-level changes in the rollouts (critic batched at flush, channels-last
#   update): seeds 0/1/2/3 -> 0.65/0.60/0.95/1.00 after PPO (seed 0: 1.0 after cloning). So PPO
#   after cloning is not reliably >= 0.8 here; the test asserts >= 0.8 after cloning and >= 0.5
#   with <= 0.1 collisions after PPO. Tried without a clear fix (2 seeds each): a DAPG term
#   (bc_coef 0.5, bc_decay 0.9) 0.60/0.70; four critic-only iterations 0.65/0.95; 14 instead
#   of 6 PPO actor iterations 0.65/0.90.
#   Why (seed 1, measured on the 20 held-out episodes): cloning drives slowly (mean v 0.21-0.39
#   m/s, 12-16 s per goal, all 20 reached); PPO speeds the mean policy up to 0.62-0.77 m/s
#   (goals in 4-7 s) but keeps |w| <= 0.26 rad/s, just under r_osc's 0.3 threshold. In the 8
#   failures it passes 0.3-1.1 m from the goal at ~5 s, then circles on a 1.3-3 m radius (last
#   5 s: v 0.24-0.74 m/s, |w| 0.16-0.26 rad/s, heading error 1.7-2.0 rad) until the timeout.
#   Six iterations teach "faster", not yet "slow down to turn when the goal is beside you".
method: lidar
seed: 0
workers: 2
backend: local
checkpoint_every: 5
pretrain: {steps: 6000, epochs: 30, log_std: -1.6, value_iterations: 2}
ppo: {objective: kl, epochs: 4, minibatch: 256, lr: 0.0001, entropy_coef: 0.0, kl_target: 0.005, gae_lambda: 0.99, gamma: 0.995}
stages:
  - {name: empty, scenarios: [empty], iterations: 8, steps_per_iteration: 2048}

# The 46 h crowdsteer-cpu campaign in the Drake Diagram (2026-12-16..20; stopped at iteration
# 2100, 8.6 M env steps; docs/training-log.md), as it ran at the end:
#   crowdsteer train --config crowdsteer-cpu-campaign --out experiments/campaign/crowdsteer-cpu-campaign --resume
# - Warm start: cloning the privileged teacher (24,000 samples, presquash space; the teacher
#   senses only what the robot senses), then 3 critic-only iterations.
# - PPO: adaptive KL (target 0.025), 4 epochs over 4,096 samples in minibatches of 256, lr
#   1.5e-4, the privileged critic (learn/privileged.py).
# - Online teacher labels (DAgger inside PPO) every 3rd step and on every step within 2 m of a
#   walker, kept in a 90,000-sample buffer; label weight 2.0 decaying by 0.99 per iteration
#   from iteration 1910; a walker-state head on the actor's features (weight 0.5); two turn
#   candidates for the actor's w.
# - Worlds: 24 generated scenes of preset tight (25% crowd), a new block every 10 iterations.
# - Validation in the Diagram on val-* (3 episodes per scene, seed 7000) every 50 iterations, on
#   a moving average of the weights (decay 0.97); best.pt keeps the best.
# How the recipe came to be, change by change: docs/experiments.md, "The crowdsteer-cpu
# campaign config's history" (2026-12-20).
method: crowdsteer-cpu
seed: 20261216
workers: 2
backend: local
checkpoint_every: 10
pretrain:
  steps: 24000
  epochs: 10
  lr: 0.001
  minibatch: 256
  action_noise: 0.1
  expert: teacher
  teacher_margin_m: 0.08
  teacher_wall_margin_m: 0.03
  teacher_sensed_only: true
  teacher_constant_velocity: false
  teacher_turn_change_weight: 0.05
  teacher_pass_side_weight: 1.0
  teacher_v_change_weight: 0.2
  log_std: -1.6
  value_iterations: 3
network: {critic: privileged, turn_modes: 2}
ppo:
  objective: kl
  epochs: 4
  minibatch: 256
  lr: 0.00015
  entropy_coef: 0.0
  label_every: 3
  label_coef: 2.0
  label_decay: 0.99
  label_decay_from: 1910
  label_buffer: 90000
  label_near_walker_m: 2.0
  kl_target: 0.025
  bc_space: presquash
  advantage_coef: 1.0
  aux_walker_coef: 0.5
reward:
  collision_dist_m: 0.24
  collision_dist_static_m: 0.2
validation: {every: 50, scenarios: [val-*], episodes: 3, seed: 7000, average: 0.97}
stages:
  - name: generated-worlds
    world: drake
    iterations: 2500
    steps_per_iteration: 4096
    generated: {preset: tight, count: 24, seed: 0, refresh_every: 10, mix_preset: crowd,
                mix_share: 0.25}

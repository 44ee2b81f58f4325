# Table 2's pair from a start that never had a reward (docs/experiments.md, 2026-12-21, "Plan:
# Table 2's pair from random weights on the open training scenes"): crowdsteer-cpu from random
# weights, PPO clip with the privileged critic in the batched world, episodes carried across
# iterations, on the paper's first curriculum scenes (a wall between two robots, the same with
# random starts, headings and goals, standing people and random walkers: goals 5-14 m away,
# as in Table 2's `empty` and `static-obstacle`). This twin trains without r_osc; its twin
# table2-pair-osc.yaml differs only in reward.use_osc. No validation: Table 2 takes
# each at its last iteration, unselected.
method: crowdsteer-cpu
seed: 20261222
workers: 2
backend: local
checkpoint_every: 5
network: {critic: privileged}
ppo:
  objective: clip
  clip: 0.2
  epochs: 1
  minibatch: 256
  lr: 0.0003
  entropy_coef: 0.0
reward:
  use_osc: false
  collision_dist_m: 0.24
  collision_dist_static_m: 0.2
validation: {every: 0}
stages:
  - name: open-scenes
    world: batched
    batch: 64
    carry_episodes: true
    iterations: 300
    steps_per_iteration: 16384
    scenarios: [train-static, train-static-random, train-obstacles]

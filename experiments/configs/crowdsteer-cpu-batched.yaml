# The batched-world recipe for crowdsteer-cpu: PPO with the privileged critic (the actor sees the
# paper's sensors, the critic every walker's state), rollouts in the batched world
# (crowdsteer/batched/), generated corridors and crowds refreshed every 20 iterations, from the
# shipped default's weights (DWA cloning and DAgger). Validation and model selection run in the
# Drake Diagram on the val-* suite.
#
# Update cost: one epoch over 16,384 samples in minibatches of 1,024 (bench train --config
# crowdsteer-cpu-batched measures it); the reward is the paper's with the campaign's collision
# distances (0.24 m to walkers and robots, 0.2 m to walls and boxes).
method: crowdsteer-cpu
seed: 20261220
workers: 2
backend: local
checkpoint_every: 5
init_checkpoint: models/crowdsteer-cpu.pt
network: {critic: privileged}
ppo:
  objective: clip
  clip: 0.2
  epochs: 1
  minibatch: 1024
  lr: 0.0003
  entropy_coef: 0.0
reward:
  collision_dist_m: 0.24
  collision_dist_static_m: 0.2
validation: {every: 25, scenarios: [val-*], episodes: 2, seed: 7000}
stages:
  - name: generated-worlds
    world: batched
    batch: 64
    iterations: 6000
    steps_per_iteration: 16384
    generated: {preset: tight, count: 24, seed: 0, refresh_every: 20, mix_preset: crowd,
                mix_share: 0.25}

# Pure-PPO learning check (no demonstrations): the lidar network on the open floor, 25 iterations
# (~51k samples, ~3-4 minutes on 2 cores). Measured: the mean policy stops driving into the walls
# (collisions on held-out seeds 0.8 -> 0.0) but within this budget does not yet learn to reach the
# goal (success 0.2 -> 0.1); see tests/test_train.py::test_pure_ppo_on_empty_learns_to_stop_colliding.
method: lidar
seed: 0
workers: 2
backend: local
checkpoint_every: 5
ppo: {objective: clip, clip: 0.2, epochs: 8, minibatch: 256, lr: 0.0003, entropy_coef: 0.0}
stages:
  - {name: empty, scenarios: [empty], iterations: 25, steps_per_iteration: 2048, world: drake}

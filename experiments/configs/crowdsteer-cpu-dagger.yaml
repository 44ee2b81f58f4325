# crowdsteer-cpu warm-started by DWA cloning plus DAgger rounds (the cloned policy drives, DWA
# labels the states it reaches), on the same training scenes as crowdsteer-cpu-bc, then the same
# PPO curriculum.
# 2026-12-14, warm start only (`--stop-after 0`, 40,003 samples, 16.6 min): goal rate of the
# executed mix per round 0.31 (DWA + noise) / 0.50 / 0.40 / 0.25 (1/8 DWA). Validation, 16
# episodes, seed 7000 (`crowdsteer evaluate --methods dwa,crowdsteer-cpu,policy:RUN/checkpoints/
# pretrained.pt --scenarios train-static-random,train-obstacles,train-corridor --episodes 16
# --seed 7000`): success train-static-random / train-obstacles / train-corridor = DWA 0.97 / 0.38
# / 0.00, shipped crowdsteer-cpu 0.28 / 0.00 / 0.06, this warm start 0.28 / 0.06 / 0.00 (it
# drives at ~0.2-0.25 m/s where DWA drives ~0.32, so 0.44 of its static episodes time out). No
# gain over the shipped policy; the PPO stages were not run and nothing was shipped. DWA plans on
# the map, which the policy cannot see, and fails every train-corridor episode itself.
# Diagnostic, same recipe on train-static-random alone (warm start only): mix goal rate per round
# 0.72 / 0.85 / 0.78 / 0.75; validation on train-static-random (16 episodes, seed 7000) 0.59
# success (shipped 0.28, DWA 0.97), so cloning works better on one scene type than on the mix;
# but on narrow-static (30 episodes, seed 1000; not a selection step) 0.00 success, 1.00
# collisions after ~1.8 m: it hits the first block. No training scene has gaps that narrow.
method: crowdsteer-cpu
seed: 0
workers: 2
backend: local
checkpoint_every: 2
pretrain:
  steps: 16000
  epochs: 20
  action_noise: 0.2
  scenarios: [train-static-random, train-obstacles, train-corridor]
  dagger_rounds: 3
  dagger_steps: 8000
  dagger_epochs: 8
  dagger_beta: 0.5
ppo: {objective: kl, epochs: 4, minibatch: 256, lr: 0.0003, entropy_coef: 0.0}
stages:
  - {name: static, scenarios: [train-static, train-static-random], iterations: 8, steps_per_iteration: 2048, world: drake}
  - {name: obstacles, scenarios: [train-obstacles], iterations: 12, steps_per_iteration: 2048, world: drake}
  - {name: corridor, scenarios: [train-corridor, train-static-random], iterations: 12, steps_per_iteration: 2048, world: drake}

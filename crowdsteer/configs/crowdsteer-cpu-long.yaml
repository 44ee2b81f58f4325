# A long PPO continuation of the shipped default policy (models/crowdsteer-cpu.pt) with the
# settings crowdsteer-cpu-continue validated in session 5 (gamma 0.999, lr 1e-4, KL target 0.005),
# on all three training scene types at once (obstacles, corridor, random static goals) so that no
# stage forgets another. Sized for ~75 min of the 2-core CPU (~155 env steps/s); `--resume`
# continues a killed run exactly. What it gave is recorded below once measured.
method: crowdsteer-cpu
seed: 2
workers: 2
backend: local
checkpoint_every: 2
init_checkpoint: models/crowdsteer-cpu.pt
ppo: {objective: kl, epochs: 4, minibatch: 256, lr: 0.0001, entropy_coef: 0.0, kl_target: 0.005, gae_lambda: 0.99, gamma: 0.999}
stages:
  - {name: mixed, scenarios: [train-obstacles, train-corridor, train-static-random], iterations: 330, steps_per_iteration: 2048}

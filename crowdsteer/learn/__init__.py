"""Learning: the gymnasium environment and its reward (``reward.py``), observations, networks,
PPO maths and update (``ppo.py``), rollout workers, the privileged teacher and imitation, the
trainer and its configs, checkpoints and model cards."""

"""Learning: the gymnasium environment and its reward (``reward.py``), observations, networks,
PPO maths and update (``ppo.py``), the imitation loss (``cloning.py``), rollout workers, the
privileged teacher and imitation, the trainer and its configs, checkpoints and model cards."""

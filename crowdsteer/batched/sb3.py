"""Stable-Baselines3 over the batched world: ``make_sb3_vec_env`` gives an SB3 ``VecEnv`` of
robot 0 of ``num_envs`` batched episodes (SB3's own vector API: same-step autoreset, the final
observation in ``infos[i]["terminal_observation"]``, truncations flagged ``TimeLimit.truncated``).

    from stable_baselines3 import PPO
    from crowdsteer.batched.sb3 import make_sb3_vec_env
    PPO("MultiInputPolicy", make_sb3_vec_env("empty", 16, depth=False)).learn(100_000)
"""

from __future__ import annotations

import numpy as np

from crowdsteer.batched.env import TERMS, BatchedCore, BatchedEnvConfig, spaces
from crowdsteer.world.kinematics import go_to_goal


def make_sb3_vec_env(scenario: str = "empty", num_envs: int = 8, depth: bool = True,
                     seed: int = 0, noise: bool = True):  # fmt: skip
    """An SB3 ``VecEnv`` (needs ``pip install stable-baselines3``)."""
    from stable_baselines3.common.vec_env import VecEnv

    class CrowdSteerSb3VecEnv(VecEnv):
        render_mode = None

        def __init__(self):
            self.core = BatchedCore(BatchedEnvConfig((scenario,), num_envs, depth, noise=noise))
            obs_space, act_space = spaces(self.core, depth)
            super().__init__(num_envs, obs_space, act_space)
            self._next_seed = seed
            self._actions = np.zeros((num_envs, 2))

        def _draw_seeds(self, n: int) -> np.ndarray:
            out = self._next_seed + np.arange(n)
            self._next_seed += n
            return out

        def _obs(self, obs: dict, rows=slice(None)) -> dict:
            out = {k: v[rows, 0] for k, v in obs.items()}
            if "depth" in out:
                out["depth"] = out["depth"].astype(np.float32) / np.float32(255.0)
            return out

        def reset(self):
            return self._obs(self.core.reset(np.arange(num_envs), self._draw_seeds(num_envs)))

        def step_async(self, actions) -> None:
            self._actions = np.asarray(actions, float).reshape(num_envs, 2)

        def step_wait(self):
            st = self.core.state
            acts = go_to_goal(st.robots, st.current_target, self.core.limits)
            acts[:, 0] = self._actions
            obs, rew, term, trunc, info = self.core.step(acts)
            rew, term, trunc = rew[:, 0], term[:, 0], trunc[:, 0]
            done = term | trunc
            infos = [
                {"outcome": int(info["outcome"][i, 0]), **{k: float(info[k][i, 0]) for k in TERMS}}
                for i in range(num_envs)
            ]
            ended = np.flatnonzero(done)
            if len(ended):
                final = self._obs(obs, ended)
                for j, i in enumerate(ended):
                    infos[i]["terminal_observation"] = {k: v[j] for k, v in final.items()}
                    infos[i]["TimeLimit.truncated"] = bool(trunc[i] and not term[i])
                obs = self.core.reset(ended, self._draw_seeds(len(ended)))
            return self._obs(obs), rew.astype(np.float32), done, infos

        def close(self) -> None:
            pass

        def get_attr(self, attr_name, indices=None):
            return [getattr(self, attr_name)] * len(self._idx(indices))

        def set_attr(self, attr_name, value, indices=None) -> None:
            setattr(self, attr_name, value)

        def env_method(self, method_name, *args, indices=None, **kwargs):
            return [getattr(self, method_name)(*args, **kwargs)] * len(self._idx(indices))

        def env_is_wrapped(self, wrapper_class, indices=None):
            return [False] * len(self._idx(indices))

        def _idx(self, indices):
            if indices is None:
                return range(num_envs)
            return [indices] if isinstance(indices, int) else list(indices)

    return CrowdSteerSb3VecEnv()

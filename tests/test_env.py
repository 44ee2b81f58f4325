"""The gymnasium environment and the multi-robot core over the real diagram."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import crowdsteer  # noqa: F401  (registers CrowdSteer-v0)
from crowdsteer.learn.env import CrowdCore, EnvConfig
from crowdsteer.world.reward import TERMS


def test_registered_env_passes_check_env():
    env = gym.make("CrowdSteer-v0", scenario="empty")
    check_env(env.unwrapped, skip_render_check=True)
    obs, info = env.reset(seed=1)
    assert obs["lidar"].shape == (3, 512) and obs["depth"].shape == (3, 120, 150)
    assert obs["goal"].shape == (2,) and obs["velocity"].shape == (2,)
    _, r, term, trunc, info = env.step(np.array([0.5, 0.0], np.float32))
    assert set(info["reward_terms"]) == set(TERMS)
    assert info["outcome"] == "running" and not term and not trunc
    # one step forward toward the goal: progress pays, nothing else does
    assert info["reward_terms"]["r_g"] > 0 and info["reward_terms"]["r_c"] == 0.0
    assert r == pytest.approx(sum(info["reward_terms"].values()))
    env.close()


def _rollout(env, seed, steps=15):
    obs, _ = env.reset(seed=seed)
    out = [obs["lidar"].copy(), obs["depth"].copy(), obs["goal"].copy()]
    for k in range(steps):
        obs, r, *_ = env.step(np.array([0.6, 0.3 * np.sin(k)], np.float32))
        out += [obs["lidar"].copy(), obs["depth"].copy(), np.array([r])]
    return out


def test_reset_with_seed_is_deterministic():
    env = gym.make("CrowdSteer-v0", scenario="dense-ped")
    a = _rollout(env, 7)
    _rollout(env, 3)  # something else in between
    b = _rollout(env, 7)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x, y)
    c = _rollout(env, 8)
    assert not all(np.array_equal(x, y) for x, y in zip(a, c, strict=True))


def test_core_steps_every_robot_and_stops_finished_ones():
    core = CrowdCore(EnvConfig("train-static", depth=False))
    obs = core.reset(0)
    assert core.num_robots == 2 and len(obs) == 2
    # Robot 0 drives into the wall ahead; robot 1 stands still.
    for _ in range(200):
        _, rew, term, trunc, infos = core.step(np.array([[1.0, 0.0], [0.0, 0.0]]))
        if term[0]:
            break
    assert term[0] and infos[0]["outcome"] == "collision" and infos[0]["reward_terms"]["r_c"] == -20
    assert not core.done[1]
    _, rew, *_, infos = core.step(np.array([[1.0, 0.0], [0.0, 0.0]]))
    assert infos[0]["active"] is False and rew[0] == 0.0
    # Finished robots get a zero command: they brake (acceleration-limited) to a stop.
    for _ in range(15):
        core.step(np.array([[1.0, 0.0], [0.0, 0.0]]))
    assert core.robot_states[0, 3] == 0.0

"""The batched world's environment, vector env, kernels and layout, each against its reference:
``CrowdCore`` for rewards and terminations, ``DepthPostprocess`` for the depth constants, the
package layout for what the batched world may import."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest
from crowdsteer.systems.depth_camera import DepthCameraConfig, postprocess_depth

from crowdsteer.batched import kernels
from crowdsteer.batched import world as bw
from crowdsteer.batched.env import BatchedCore, BatchedEnvConfig, CrowdSteerVecEnv
from crowdsteer.batched.model import UnsupportedSceneError, put_model
from crowdsteer.batched.shapes import convex_hull, polygon_edges, read_obj_parts
from crowdsteer.cli import main
from crowdsteer.learn.env import CrowdCore, EnvConfig
from crowdsteer.paths import sdf_dir
from crowdsteer.world.observation import normalize_depth
from crowdsteer.world.reward import RewardConfig
from crowdsteer.world.scenario import load_scenario

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize(
    ("name", "reward"),
    [("dense-ped", RewardConfig()), ("train-static", RewardConfig()),
     ("val-pinch-1", RewardConfig(collision_dist_m=0.24, collision_dist_static_m=0.2))],
)  # fmt: skip
def test_rewards_and_terminations_equal_crowdcore(name, reward):
    # Same seeds, same actions: every reward term, termination and outcome as the Diagram env
    # pays them (noise off for the lidar, which r_safedist reads; depth is not observed here).
    ref = CrowdCore(EnvConfig(scenario=name, depth=False, reward=reward))
    core = BatchedCore(BatchedEnvConfig((name,), 2, depth=False, reward=reward, noise=False))
    rng = np.random.default_rng(0)
    for slot, seed in enumerate((11, 12)):  # the other slot runs beside it, untouched
        ref.reset(seed)
        core.reset([slot], [seed])
        for _ in range(150):
            act = rng.uniform([-0.2, -0.6], [1.2, 0.6], (ref.num_robots, 2))
            acts = np.zeros((2, ref.num_robots, 2))
            acts[slot] = act
            _, r_ref, te_ref, tr_ref, infos = ref.step(act)
            _, r, te, tr, info = core.step(acts)
            np.testing.assert_allclose(r[slot], r_ref, atol=1e-9)
            assert np.array_equal(te[slot], te_ref) and np.array_equal(tr[slot], tr_ref)
            for i, inf in enumerate(infos):
                if inf["active"]:
                    for k, v in inf["reward_terms"].items():
                        assert abs(info[k][slot, i] - v) < 1e-9, (k, info[k][slot, i], v)
            if ref.all_done:
                break
        assert core.done[slot].all() == ref.all_done


def test_postprocess_matches_depth_postprocess_and_noise_is_gaussian():
    raw = np.random.default_rng(1).uniform(0.3, 7.0, (3, 120, 150)).astype(np.float32)
    raw[0, :4] = np.inf
    raw[1, 10:12] = np.nan
    keys = np.arange(3, dtype=np.uint64)
    metres, levels = kernels.postprocess_depth(raw, keys, bw.NORMAL_QUANTILES, 1.4, 5.0, 0.0)
    for m in range(3):
        ref = postprocess_depth(raw[m], DepthCameraConfig(), None)
        assert np.array_equal(metres[m], ref)
        assert np.array_equal(levels[m], np.round(normalize_depth(ref, 1.4, 5.0) * 255))
    noisy, _ = kernels.postprocess_depth(raw, keys, bw.NORMAL_QUANTILES, 1.4, 5.0, 0.2)
    inside = (raw > 2.5) & (raw < 3.9)
    n = (noisy - metres)[inside]
    assert abs(n.std() - 0.2) < 0.005 and abs(n.mean()) < 0.005
    again, _ = kernels.postprocess_depth(raw, keys, bw.NORMAL_QUANTILES, 1.4, 5.0, 0.2)
    assert np.array_equal(again, noisy)  # the same keys give the same noise


def test_walker_mesh_parts():
    parts = read_obj_parts(sdf_dir() / "pedestrian" / "pedestrian.obj")
    assert [len(h) for h, *_ in parts] == [8, 8, 8, 8]
    assert [exact for *_, exact in parts] == [True, True, True, False]  # the faceted head
    hull = convex_hull(np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5]]))
    assert len(hull) == 4
    edges = polygon_edges(hull[None])[0]
    inside = np.all(edges[:, :2] @ np.array([0.5, 0.5]) <= edges[:, 2])
    outside = np.all(edges[:, :2] @ np.array([1.5, 0.5]) <= edges[:, 2])
    assert inside and not outside


def test_vector_env_api_and_autoreset():
    env = CrowdSteerVecEnv("empty", num_envs=3, depth=True)
    obs, info = env.reset(seed=4)
    assert list(info["episode_seed"]) == [4, 5, 6]
    assert env.observation_space.contains(obs)
    ended, restarted = 0, 0
    pending = np.zeros(3, bool)
    for _ in range(400):
        obs, rew, term, trunc, info = env.step(np.tile([1.0, 0.0], (3, 1)).astype(np.float32))
        assert env.observation_space.contains(obs)
        restarted += int(np.sum(pending & ~term & ~trunc & (rew == 0.0)))
        pending = term | trunc
        ended += int(pending.sum())
    assert ended > 0 and restarted > 0


def test_stable_baselines3_ppo_trains_on_the_batched_world():
    pytest.importorskip("stable_baselines3")
    from stable_baselines3 import PPO

    from crowdsteer.batched.sb3 import make_sb3_vec_env

    venv = make_sb3_vec_env("empty", 8, depth=False)
    model = PPO("MultiInputPolicy", venv, n_steps=128, batch_size=256, n_epochs=2, seed=0)
    model.learn(2048)
    assert model.num_timesteps >= 2048


def test_a_recorded_crowd_is_refused_with_an_input_error():
    with pytest.raises(UnsupportedSceneError, match="recorded crowds"):
        put_model(load_scenario("replay"))


def test_models_of_unlike_scenes_are_refused():
    with pytest.raises(UnsupportedSceneError, match="same robots"):
        put_model([load_scenario("dense-ped"), load_scenario("circle")])


@pytest.mark.parametrize(
    "argv",
    [
        ["bench", "sim", "--compare", "drake"],
        ["bench", "sim", "--world", "batched", "--batch", "0"],
        ["bench", "parity", "--scenarios", "replay", "--states", "1"],
        ["bench", "parity", "--drivers", "teleport"],
    ],
)
def test_bench_bad_input_is_one_line_and_exit_2(argv, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("crowdsteer") and ": error:" in err[0]


def test_batched_package_imports_no_drake_systems_learning_or_evaluation():
    # The MJX shape: pydrake (and the Diagram builder and SceneGraph reader that use it) only
    # inside put_model, the build step; nothing from learn/ or evaluation/, no torch.
    build_step = ("pydrake", "crowdsteer.world.builder", "crowdsteer.systems.planar_scene")
    banned = ("crowdsteer.systems", "crowdsteer.learn", "crowdsteer.evaluation", "torch")
    for path in sorted((ROOT / "crowdsteer" / "batched").glob("*.py")):
        tree = ast.parse(path.read_text())
        top = {id(n) for n in tree.body}
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                names = [node.module or ""]
            else:
                continue
            for n in names:
                if n.startswith(build_step):
                    assert id(node) not in top, f"{path.name} imports {n} at module level"
                    assert path.name == "model.py", (path.name, n)
                else:
                    assert not n.startswith(banned), (path.name, n)

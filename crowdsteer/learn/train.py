"""``crowdsteer train``: PPO through the curriculum stages of a training config.

Per iteration: every worker collects ``steps_per_iteration / workers`` samples from its scenes
(all robots of a scene are separate trajectory streams driven by the same policy), the learner
runs ``ppo_update`` over all of them, then logs and (every ``checkpoint_every`` iterations and at
each stage's end) writes ``OUT/checkpoints/latest.pt`` atomically. ``--resume`` reloads it and
continues with the identical next iteration (see the determinism note in rollout.py).

Writes into OUT: ``checkpoints/latest.pt``, ``checkpoints/stage{k}-{name}.pt`` (the weights at
each stage's end; the next stage starts from them), ``tensorboard/``, ``metrics.csv`` and
``reward_curve.png`` (mean episode return per iteration and stage, like the paper's Figure 6).
"""

from __future__ import annotations

import time
from pathlib import Path

import torch

from crowdsteer.errors import InputError
from crowdsteer.heap import keep_freed_memory
from crowdsteer.learn.anchor import PolicyAnchor
from crowdsteer.learn.auxiliary import WalkerStateHead, walker_state_targets
from crowdsteer.learn.averaging import update_average
from crowdsteer.learn.checkpoint import (
    copy_atomic,
    load_policy,
    load_tensors,
    remove_stale_temps,
    save_checkpoint,
)
from crowdsteer.learn.device import batch_to, check_device_recipe, learner_on, resolve_device
from crowdsteer.learn.env import EnvConfig
from crowdsteer.learn.imitation import LabelBuffer
from crowdsteer.learn.networks import load_weights, make_network
from crowdsteer.learn.objectives import (
    Demonstrations,
    LabelledSamples,
    WalkerTargets,
    objectives_for,
)
from crowdsteer.learn.ppo import hold_log_std_floor, ppo_update
from crowdsteer.learn.ppo import label_weight as ppo_label_weight
from crowdsteer.learn.privileged import PRIVILEGED_DIM
from crowdsteer.learn.resume import load_actor, load_label_buffer, resume_run
from crowdsteer.learn.rollout import WorkerTask
from crowdsteer.learn.run_records import (
    SourceChangedError,
    episode_stats,
    log_row,
    source_digest,
    write_tables,
)
from crowdsteer.learn.run_state import Counters, RunState
from crowdsteer.learn.samples import merge_results
from crowdsteer.learn.stage_scenes import block_of, first_scenario, generated_scenes
from crowdsteer.learn.train_config import TrainConfig
from crowdsteer.learn.validation import (
    Validator,
    best_validation,
    policy_payload,
    validated_payload,
)
from crowdsteer.learn.warmstart import WarmStart, teacher_config
from crowdsteer.learn.workers import make_pool


class Trainer:
    """Owns the model, optimizer, run state and outputs of one training run; its parts are the
    resume (``resume_run``), the warm start (``WarmStart``) and validation (``Validator``)."""

    def __init__(self, cfg: TrainConfig, out: Path, resume: bool = False, quiet: bool = False,
                 device: str | torch.device = "cpu"):  # fmt: skip
        self.cfg, self.out, self.quiet = cfg, Path(out), quiet
        keep_freed_memory()  # each iteration's sample buffers reuse the last one's pages
        self.device = resolve_device(device)  # the networks' (learn/device.py)
        check_device_recipe(self.device, cfg)
        self._source = source_digest()  # the code this process and its workers run
        self.ckpt_dir = self.out / "checkpoints"
        self.latest = self.ckpt_dir / "latest.pt"
        torch.manual_seed(cfg.seed)
        first = first_scenario(cfg)
        ls, ds, lim = first.sensors.lidar, first.sensors.depth, first.limits
        self.privileged = cfg.network.critic == "privileged"
        self.net_info = {
            "num_beams": ls.num_beams,
            "depth_shape": [ds.height, ds.width],
            "v_max": lim.v_max,
            "w_max": lim.w_max,
            "privileged_dim": PRIVILEGED_DIM if self.privileged else 0,
            "turn_modes": cfg.network.turn_modes,
            "frames": cfg.network.frames,
        }
        self.model = make_network(
            cfg.method,
            num_beams=ls.num_beams,
            depth_shape=(ds.height, ds.width),
            v_max=lim.v_max,
            w_max=lim.w_max,
            privileged_dim=self.net_info["privileged_dim"],
            turn_modes=cfg.network.turn_modes,
            frames=cfg.network.frames,
        )
        self.optimizer = torch.optim.Adam(self.model.parameters(), lr=cfg.ppo.lr)
        reference = cfg.ppo.anchor_checkpoint or cfg.init_checkpoint
        self.anchor = PolicyAnchor(reference) if cfg.ppo.anchor_coef > 0 else None
        self._check_reference()
        # not part of the policy: its parameters are the optimizer's second group
        self.aux_head = (
            WalkerStateHead(self.model.spec.fusion) if cfg.ppo.aux_walker_coef > 0 else None
        )
        self.state = RunState(beta=cfg.ppo.beta_init)
        self._restarts_before = 0
        self.demos: tuple[dict, torch.Tensor] | None = None  # kept for ppo.bc_coef > 0
        self.demos_path = self.ckpt_dir / "demos.pt"
        self.labels_path = self.ckpt_dir / "labels.pt"
        self.episodes_path = self.ckpt_dir / "episodes.pt"  # a carrying stage's episodes in flight
        self._live_pool = None
        self.labels = LabelBuffer(cfg.ppo.label_buffer) if cfg.ppo.label_buffer else None
        self.validator = Validator(cfg.validation, self.out, cfg.workers, quiet)
        if resume:
            self.state = resume_run(
                self.latest, cfg, self.model, self.optimizer, self.aux_head, quiet
            )
            if self.labels is not None:
                self.labels = load_label_buffer(self.labels_path, cfg.ppo.label_buffer, quiet)
            if cfg.ppo.bc_coef > 0 and self.counters.pretrained:
                d = load_tensors(self.demos_path)
                self.demos = (d["obs"], d["actions"])
        elif cfg.init_checkpoint:
            init = load_policy(cfg.init_checkpoint, cfg.method)
            if init.privileged_dim == self.model.privileged_dim:
                load_weights(self.model, init.state_dict())
            else:  # another kind of critic: the actor is taken, the critic starts fresh
                load_actor(self.model, init.state_dict())
        if self.aux_head is not None and len(self.optimizer.param_groups) == 1:
            self.optimizer.add_param_group({"params": list(self.aux_head.parameters())})

    def _check_reference(self) -> None:
        """A reference of another architecture (distillation) needs the batched world, which
        records its inputs beside the student's; its sensors must be this run's."""
        a = self.anchor
        if a is not None and a.model.frames != self.model.frames:
            raise InputError(
                f"{a.path}: the reference reads {a.model.frames} frames per sensor stack, "
                f"this run's network (network.frames) {self.model.frames}"
            )
        if a is None or a.method == self.cfg.method:
            return
        drake = [s.name for s in self.cfg.stages if s.world != "batched"]
        if drake:
            raise InputError(
                f"{a.path}: a '{a.method}' reference for a '{self.cfg.method}' "
                f"run needs world: batched in every stage (not in {drake})"
            )
        mine = (self.net_info["num_beams"], tuple(self.net_info["depth_shape"]))
        ref = (a.model.num_beams, tuple(a.model.depth_shape))
        if mine != ref:
            raise InputError(
                f"{a.path}: the reference reads {ref[0]} beams and {ref[1]} "
                f"depth images, this run's scenes give {mine[0]} and {mine[1]}"
            )

    def _rollout_keys(self) -> tuple[str, ...]:
        """What rollouts record: the student's stored keys and a reference's inputs."""
        extra = self.anchor.keys if self.anchor is not None else ()
        own = self.model.stored_keys
        return own + tuple(k for k in extra if k not in own)

    # The run state's fields, read where the trainer's users (the CLI, tests) look for them.
    @property
    def counters(self) -> Counters:
        return self.state.counters

    @property
    def history(self) -> list[dict]:
        return self.state.history

    @property
    def validation(self) -> list[dict]:
        return self.state.validation

    @property
    def pretrain_info(self) -> dict:
        return self.state.pretrain_info

    @property
    def config_changes(self) -> list[dict]:
        return self.state.config_changes

    # -- checkpoints --------------------------------------------------------------------------
    def payload(self) -> dict:
        return {
            "method": self.cfg.method,
            "net": self.net_info,
            "model": self.model.state_dict(),
            "optimizer": self.optimizer.state_dict(),
            "config": self.cfg.to_dict(),
            "torch_rng": torch.get_rng_state(),
            **self.state.records(),
            "aux_head": None if self.aux_head is None else self.aux_head.state_dict(),
        }

    def save(self, stage_end: str | None = None) -> None:
        if self.labels is not None:  # first, so that latest.pt never runs ahead of it
            save_checkpoint(self.labels_path, self.labels.state())
        episodes = getattr(self._live_pool, "episodes_state", lambda: None)()
        if episodes is not None:
            c = self.counters
            save_checkpoint(self.episodes_path, {"iteration": c.iteration, "stage": c.stage,
                                                 **episodes})  # fmt: skip
        save_checkpoint(self.latest, self.payload())
        if stage_end is not None:
            copy_atomic(self.latest, self.ckpt_dir / f"{stage_end}.pt")
        if self.history:  # the tables and the curve stay current for a long, watched run
            self._write_tables()

    # -- one iteration ------------------------------------------------------------------------
    def iteration(self, pool, stage_idx: int) -> dict:
        cfg, stage = self.cfg, self.cfg.stages[stage_idx]
        nw = max(1, pool.num_workers)
        per = -(-stage.steps_per_iteration // nw)
        it = self.counters.iteration
        tasks = [
            WorkerTask(it, w, per, cfg.seed, cfg.ppo.gamma, cfg.ppo.gae_lambda,
                       teacher=teacher_config(cfg) if cfg.ppo.label_every else None,
                       label_every=cfg.ppo.label_every,
                       label_near_m=cfg.ppo.label_near_walker_m)
            for w in range(nw)
        ]  # fmt: skip
        hold_log_std_floor(self.model, cfg.ppo.log_std_min)  # a resumed run's first rollout too
        state = {k: v.detach().clone() for k, v in self.model.state_dict().items()}
        t0 = time.perf_counter()
        results = pool.run(state, tasks)
        t1 = time.perf_counter()
        batch = merge_results(results)
        stats = self._update(batch, it)
        t2 = time.perf_counter()
        n = len(batch)
        self.counters.iteration += 1
        self.counters.stage_iteration += 1
        self.counters.env_steps += n
        self.state.worker_restarts = getattr(pool, "restarts", 0) + self._restarts_before
        episodes = [e for r in results for e in r["episodes"]]
        row = {
            "stage": stage_idx,
            "stage_name": stage.name,
            "iteration": it,
            "env_steps": self.counters.env_steps,
            **episode_stats(episodes),
            **stats,
            "log_std_v": self.model.log_std[0].item(),
            "log_std_w": self.model.log_std[1].item(),
            "rollout_s": t1 - t0,
            "update_s": t2 - t1,
            "rollout_steps_per_s": n / max(t1 - t0, 1e-9),
            "env_steps_per_s": n / max(t2 - t0, 1e-9),
            "worker_restarts": self.state.worker_restarts,
        }
        self.history.append(row)
        return row

    def _update(self, batch, it: int) -> dict:
        """The learner's step on one iteration's ``batch``: the label buffer takes the batch's
        labels, then ``ppo_update`` with the objectives this iteration uses; its statistics."""
        cfg = self.cfg
        gen = torch.Generator().manual_seed(cfg.seed * 1_000_003 + it)
        pre = cfg.pretrain
        critic_only = (
            pre.steps > 0 and it < pre.value_iterations
        ) or it < self.counters.critic_only_until
        use_bc = self.demos is not None and not critic_only
        bc_weight = cfg.ppo.bc_coef * cfg.ppo.bc_decay**it if use_bc else 0.0
        label_weight = ppo_label_weight(cfg.ppo, it)
        if self.anchor is not None:  # every sample labelled by the reference policy
            batch = self.anchor.label(batch, keep=self.model.stored_keys)
            label_weight = cfg.ppo.anchor_coef
        buffer = aux = None
        if self.labels is not None and batch.expert is not None:
            lab = torch.isfinite(batch.expert).all(dim=1)
            # kept with a privileged critic's key too (for diagnosis: what a student that knew
            # the walkers' states could fit); imitation reads the actor's inputs only
            self.labels.add(
                {k: batch.obs[k][lab] for k in self.model.stored_keys}, batch.expert[lab]
            )
            b_obs, b_act = self.labels.view()
            buffer = LabelledSamples({k: b_obs[k] for k in self.model.input_keys}, b_act)
            if self.aux_head is not None and "privileged" in b_obs:
                aux = WalkerTargets(self.aux_head, walker_state_targets(b_obs["privileged"]))
        demos = Demonstrations(*self.demos) if self.demos is not None else None
        terms = objectives_for(
            cfg.ppo, not critic_only, batch.expert is not None, demos, bc_weight, label_weight,
            buffer, aux,
        )  # fmt: skip
        self.model.train()
        modules = [self.model] + ([self.aux_head] if self.aux_head is not None else [])
        with learner_on(self.device, modules, self.optimizer):
            stats, self.state.beta = ppo_update(
                self.model, self.optimizer, batch_to(batch, self.device), cfg.ppo,
                self.state.beta, gen, not critic_only, terms,
            )  # fmt: skip
        stats["label_buffer"] = float(len(self.labels)) if self.labels is not None else 0.0
        if cfg.validation.average:
            self.state.average = update_average(
                self.state.average, self.model.state_dict(), cfg.validation.average
            )
        stats["bc_weight"] = bc_weight
        stats["label_weight"] = label_weight
        self.model.eval()
        return stats

    # -- the run ------------------------------------------------------------------------------
    def run(self, stop_after: int | None = None) -> dict:
        """Train to the end of the last stage, or stop (checkpointed) after ``stop_after``
        iterations of this call — for splitting a long run into pieces."""
        from torch.utils.tensorboard import SummaryWriter
        from tqdm import tqdm

        cfg = self.cfg
        self.out.mkdir(parents=True, exist_ok=True)
        for p in remove_stale_temps(self.ckpt_dir):  # left by a kill in the middle of a write
            if not self.quiet:
                print(f"removed a partial checkpoint write: {p.name}")
        writer = SummaryWriter(str(self.out / "tensorboard"), purge_step=self.counters.iteration)
        bar = tqdm(
            total=cfg.total_iterations,
            initial=self.counters.iteration,
            desc=cfg.method,
            unit="it",
            disable=self.quiet,
        )
        spec = make_network(cfg.method).spec
        done_here = 0
        try:
            if cfg.pretrain.steps > 0 and not self.counters.pretrained:
                self._pretrain(spec, writer)
            c = self.counters
            if self.validator.pending(c.iteration, self.validation):  # killed during it
                self.validate(writer)
            while self.counters.stage < len(cfg.stages):
                k = self.counters.stage
                stage = cfg.stages[k]
                if self.counters.stage_iteration >= stage.iterations:
                    self._next_stage(k)
                    continue
                pool = self._stage_pool(k, stage)
                budget = None if stop_after is None else stop_after - done_here
                try:
                    done_here += self._run_block(pool, k, writer, bar, budget)
                finally:
                    pool.close()
                if self.counters.stage_iteration < stage.iterations:
                    if stop_after is not None and done_here >= stop_after:
                        self.save()  # stopped early (stop_after): resume continues from here
                        break
                    continue  # the next block of generated scenes: a new pool
                self._next_stage(k)
        finally:
            bar.close()
            writer.close()
            if self.history:
                self._write_tables()
        return self.history[-1] if self.history else {}

    # -- the parts ----------------------------------------------------------------------------
    def _pretrain(self, spec, writer) -> None:
        """The warm start, checkpointed after every round; ``pretrained.pt`` is its result."""
        cfg = self.cfg
        scenarios = cfg.pretrain.scenarios or [
            *cfg.stages[0].scenarios,
            *self._generated_scenes(0, cfg.stages[0]),
        ]
        warm = WarmStart(cfg, self.demos_path, self.privileged, self.quiet)
        self.demos = warm.run(self.model, self.state, scenarios, spec, self.save, writer)
        self.save()
        copy_atomic(self.latest, self.ckpt_dir / "pretrained.pt")

    def validate(self, writer=None) -> dict:
        """Evaluate the current weights (or their average) on the validation scenes; keeps
        ``best.pt``, the best validated state with its own validation row."""
        c = self.counters
        self._check_source("validation's workers")
        self.save()
        snap = self.ckpt_dir / f"val-{c.iteration:06d}.pt"
        if self.state.average is None:
            copy_atomic(self.latest, snap)
        else:
            save_checkpoint(snap, self._validated_payload())
        row = self.validator.evaluate(snap, c.iteration, c.env_steps)
        self.validation.append(row)
        best = row["success"] > best_validation(self.validation[:-1], row)
        if best or self.cfg.validation.keep_snapshots:
            payload = self._validated_payload()
        if best:
            c.best_validation_iteration = c.iteration
            save_checkpoint(self.ckpt_dir / "best.pt", payload)
        if self.cfg.validation.keep_snapshots:
            save_checkpoint(snap, policy_payload(payload))
        else:
            snap.unlink(missing_ok=True)
        self.save()
        self.validator.log(row, writer)
        return row

    def _validated_payload(self) -> dict:
        return validated_payload(self.payload(), self.state.average, self.cfg.validation.average)

    def _stage_pool(self, k: int, stage):
        """The rollout pool of stage ``k`` on its scenarios and current block of generated
        scenes (checked first: new workers import the package as it is on disk now)."""
        keys = self._rollout_keys()
        env_cfgs = [
            EnvConfig(s, lidar="lidar" in keys, depth="depth" in keys, reward=self.cfg.reward,
                      privileged=self.privileged, frames=self.model.frames)
            for s in [*stage.scenarios, *self._generated_scenes(k, stage)]
        ]  # fmt: skip
        self._check_source("new workers")
        pool = self._pool(stage, env_cfgs, keys)
        self._restarts_before = self.state.worker_restarts
        if getattr(pool, "carry", False):
            self._resume_episodes(pool)
        self._live_pool = pool
        return pool

    def _resume_episodes(self, pool) -> None:
        """A carrying pool continues the episodes saved with this iteration's checkpoint (a
        resume in the middle of a block of scenes); otherwise its slots start fresh (a new
        block, or a run folder without ``episodes.pt``, such as an unpacked run)."""
        c = self.counters
        if not self.episodes_path.is_file():
            return
        data = load_tensors(self.episodes_path)
        now = (data.get("iteration"), data.get("stage")) == (c.iteration, c.stage)
        if not now or data.get("scenes") != pool.scene_names():
            return  # saved at another iteration, or by the block before (a stop at its end)
        try:
            pool.load_episodes_state(data)
        except ValueError as e:  # the same scenes in another batch layout
            if not self.quiet:
                print(f"{self.episodes_path}: not continued ({e}); episodes start fresh")
            return
        if not self.quiet:
            print(f"continuing the episodes in flight at iteration {c.iteration}")

    def _run_block(self, pool, k: int, writer, bar, budget: int | None) -> int:
        """Iterations of stage ``k`` on ``pool`` until the stage ends, its block of generated
        scenes changes or ``budget`` iterations (None: no limit) have run, each logged,
        checkpointed and validated when due; returns how many ran."""
        stage, done_here = self.cfg.stages[k], 0
        block = self._block(stage)
        while self.counters.stage_iteration < stage.iterations:
            if (budget is not None and done_here >= budget) or self._block(stage) != block:
                break
            row = self.iteration(pool, k)
            done_here += 1
            self._log(writer, row)
            bar.update(1)
            bar.set_postfix(stage=stage.name, ret=f"{row['ep_return']:.1f}",
                            succ=f"{row['goal_rate']:.2f}",
                            sps=f"{row['env_steps_per_s']:.0f}")  # fmt: skip
            done = self.counters.stage_iteration >= stage.iterations
            if done or self.counters.iteration % self.cfg.checkpoint_every == 0:
                self.save(f"stage{k}-{stage.name}" if done else None)
            if self.validator.due(self.counters.iteration):
                self.validate(writer)
        return done_here

    def _pool(self, stage, env_cfgs: list[EnvConfig], keys: tuple[str, ...]):
        """The stage's rollout pool: Diagram workers, or the batched world in this process."""
        if stage.world == "batched":
            from crowdsteer.learn.batched_rollout import BatchedPool

            return BatchedPool(
                env_cfgs,
                self.cfg.method,
                stage.batch,
                device=self.device,
                keys=keys,
                carry=stage.carry_episodes,
            )
        return make_pool(self.cfg.backend, env_cfgs, self.cfg.method, self.cfg.workers)

    # -- generated scenes ---------------------------------------------------------------------
    def _block(self, stage) -> int:
        return block_of(stage, self.counters.stage_iteration)

    def _generated_scenes(self, k: int, stage) -> list[str]:
        return generated_scenes(self.out, k, stage, self.counters.stage_iteration)

    def _check_source(self, what: str) -> None:
        """Stop, checkpointed, if the package changed on disk since this run started: ``what``
        (spawned workers: the rollout pool, validation's evaluation) would import it."""
        if source_digest() != self._source:
            self.save()
            raise SourceChangedError(
                f"{self.out}: the crowdsteer package changed on disk since this run "
                f"started; {what} would import the changed code unrecorded. "
                f"Stopped at iteration {self.counters.iteration} (checkpointed): "
                "rerun with --resume to go on with the new code."
            )

    def _next_stage(self, k: int) -> None:
        self.counters.stage = k + 1
        self.counters.stage_iteration = 0
        self.save()

    def _log(self, writer, row: dict) -> None:
        log_row(writer, row)

    def _write_tables(self) -> None:
        write_tables(self.out, self.history, self.validation, f"{self.cfg.method} PPO")

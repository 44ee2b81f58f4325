"""How a campaign student fits its own label buffer, and what a keyframe-weighted fit changes.

    python experiments/scripts/label_buffer_fit.py [--run DIR] [--average] [--keyframe 0,4]
        [--steps 400] [--holdout 6000] [--config crowdsteer-cpu-campaign] [--w-noise 0,0.5]
        [--v-caution 1,3] [--save DIR]

Reads ``checkpoints/labels.pt`` (the DAgger aggregate: observations the policy visited and the
labeller's commands there) and ``checkpoints/latest.pt`` of a training run. It splits full-turn
labels (|w| >= 0.75 w_max) by the robot's current turn rate in the observation: *reversals*
(the label turns the other way from a current |w| > 0.1 w_max), *continuations* (same way) and
*from straight*, and prints the share of each on which the student's mean w has the label's
sign. With ``--keyframe``, for each weight k it fine-tunes a copy of the actor on the buffer
minus its newest ``--holdout`` labels (Huber in pre-squash space, as the campaign fits them,
each label weighted ``1 + k |w_label - w_now| / 2``, Adam 1.5e-4, minibatch 256, fixed seeds)
and prints the same shares on the held-out labels halfway and at the end, so k = 0 is the
unweighted control. ``--w-noise`` adds, for each k, fits whose training minibatches carry
Gaussian noise of that std (units of w_max, clipped to the limits) on the observation's current
turn rate, a test of whether a student told its turn rate less reliably copies it less; the
held-out shares always use the true observation. ``--v-caution`` adds, for each k and noise,
fits whose v error counts c times where the student is faster than its label (an asymmetric
Huber loss: a quantile-like fit that errs slow), and every report prints the held-out v bias
(mean v - v_label in units of v_max, and the share of labels the student exceeds by more than
0.1 v_max). ``--save DIR`` writes each fit as a policy checkpoint that ``crowdsteer evaluate
--checkpoint`` reads, for a closed-loop check on validation scenes. One thread; a diagnosis
tool, it never selects a model.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import torch

from crowdsteer.learn.checkpoint import load_checkpoint, load_tensors, save_checkpoint
from crowdsteer.learn.cloning import keyframe_weights, presquash_targets, turn_agreement
from crowdsteer.learn.networks import make_network
from crowdsteer.learn.obs_tensors import channels_last_obs, obs_to_float, take_obs
from crowdsteer.learn.privileged import PRIVILEGED_DIM
from crowdsteer.learn.train_config import load_train_config


def predict(model, obs: dict[str, torch.Tensor], idx: torch.Tensor) -> torch.Tensor:
    """The model's mean (v / v_max, w / w_max) on the buffer rows ``idx``."""
    model.eval()
    out = []
    with torch.no_grad():
        for i in range(0, len(idx), 1024):
            out.append(model.mean(obs_to_float(take_obs(obs, idx[i : i + 1024]))))
    model.train()
    return torch.cat(out) / model.action_scale


def report(tag: str, model, obs, act, idx) -> None:
    pred = predict(model, obs, idx)
    label = act[idx] / model.action_scale
    res = turn_agreement(pred[:, 1], label[:, 1], obs["velocity"][idx, 1])
    dv = pred[:, 0] - label[:, 0]
    print(tag, "  ".join(f"{k} {a / max(n, 1):.3f} (n {n})" for k, (a, n) in res.items()),
          f" v bias {dv.mean():+.3f}, faster by > 0.1: {(dv > 0.1).float().mean():.3f}",
          flush=True)  # fmt: skip


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--run", default="experiments/campaign/crowdsteer-cpu-campaign")
    p.add_argument("--average", action="store_true", help="start from the moving average")
    p.add_argument("--keyframe", default="", help="comma-separated weights to fine-tune with")
    p.add_argument("--steps", type=int, default=400)
    p.add_argument("--holdout", type=int, default=6000)
    p.add_argument("--config", default="crowdsteer-cpu-campaign", help="the run's config")
    p.add_argument("--w-noise", default="0", help="comma-separated stds of turn-rate noise")
    p.add_argument("--v-caution", default="1", help="comma-separated v asymmetries (>= 1)")
    p.add_argument("--save", help="folder for the fitted actors as policy checkpoints")
    args = p.parse_args()
    torch.set_num_threads(1)
    privileged = load_train_config(args.config).ppo.critic == "privileged"
    ckpt = Path(args.run) / "checkpoints"
    t0 = time.time()
    lab = load_tensors(ckpt / "labels.pt")
    obs = channels_last_obs({k: v for k, v in lab["obs"].items() if k != "privileged"})
    act, n = lab["actions"], int(lab["actions"].shape[0])
    age = (torch.arange(n) - int(lab["pos"])) % n  # 0 = oldest label in the ring
    train_idx = torch.nonzero(age < n - args.holdout).flatten()
    test_idx = torch.nonzero(age >= n - args.holdout).flatten()
    data = load_checkpoint(ckpt / "latest.pt")
    weights = data["model_average"] if args.average else data["model"]
    kind = "average" if args.average else "weights"
    it = data["counters"]["iteration"]
    print(f"{n} labels ({time.time() - t0:.0f} s to load), checkpoint iteration {it}, {kind}")

    def fresh():
        m = make_network(data["method"], num_beams=obs["lidar"].shape[-1],
                         depth_shape=tuple(obs["depth"].shape[-2:]),
                         privileged_dim=PRIVILEGED_DIM if privileged else 0)  # fmt: skip
        m.load_state_dict(weights)
        return m

    start = fresh()
    report("whole buffer:", start, obs, act, torch.arange(n))
    report("held out (newest):", start, obs, act, test_idx)
    noises = [float(x) for x in args.w_noise.split(",") if x]
    cautions = [float(x) for x in args.v_caution.split(",") if x]
    fits = [(float(x), sd, c) for x in args.keyframe.split(",") if x for sd in noises
            for c in cautions]  # fmt: skip
    for k, sd, c in fits:
        torch.manual_seed(0)
        m = fresh()
        opt = torch.optim.Adam(m.actor_parameters(), lr=1.5e-4)
        g = torch.Generator().manual_seed(1)
        for s in range(args.steps):
            j = train_idx[torch.randint(len(train_idx), (256,), generator=g)]
            batch = take_obs(obs, j)
            if sd > 0.0:
                vel = batch["velocity"].float().clone()
                vel[:, 1] = (vel[:, 1] + sd * torch.randn(len(j), generator=g)).clamp(-1.0, 1.0)
                batch = {**batch, "velocity": vel}
            # keyframe weights from the true turn rate, so only the input is noisy
            wk = keyframe_weights(act[j], obs["velocity"][j].float(), m.action_scale, k)
            target = presquash_targets(act[j], m.action_scale)
            raw = m.pre_squash(obs_to_float(batch))
            per = torch.nn.functional.smooth_l1_loss(raw, target, reduction="none")
            if c != 1.0:  # the sigmoid is monotone: raw v above its target is a faster v
                per = per * torch.stack([1.0 + (c - 1.0) * (raw[:, 0] > target[:, 0]).float(),
                                         torch.ones(len(j))], dim=-1)  # fmt: skip
            per = per.mean(dim=-1)
            loss = (wk * per).sum() / wk.sum()
            opt.zero_grad()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(m.actor_parameters(), 0.5)
            opt.step()
            if (s + 1) % max(args.steps // 2, 1) == 0:
                report(f"k={k:g} noise {sd:g} caution {c:g} step {s + 1}, held out:", m, obs, act,
                       test_idx)  # fmt: skip
        if args.save:
            out = Path(args.save) / f"fit-it{it}-k{k:g}-noise{sd:g}-caution{c:g}.pt"
            m.eval()
            save_checkpoint(out, {"method": data["method"], "net": data.get("net", {}),
                                  "model": m.state_dict()})  # fmt: skip
            print("saved", out, flush=True)


if __name__ == "__main__":
    main()

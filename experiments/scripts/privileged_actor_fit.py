"""Is the student's perception what limits its imitation? Fit the labels of a campaign's label
buffer with the sensor actor and with an actor that reads the simulator's state instead.

    python experiments/scripts/privileged_actor_fit.py [--labels PATH] [--run DIR] [--checkpoint F]
        [--steps 3000] [--holdout 6000] [--lr 3e-4] [--fits privileged,sensor,sensor-finetune]
        [--near 2.0] [--save DIR] [--aux 1.0]

Reads a label buffer (``checkpoints/labels.pt`` of a run, or ``--labels``: observations the
policy visited, the labeller's commands there, and the privileged vector of the asymmetric critic,
``crowdsteer/learn/privileged.py``: goal, velocity, the lidar min-pooled to 64 sectors and the six
nearest agents' true positions and velocities; kept with each label since 2026-12-18, NaN in
older rows, which are skipped) and fits, on all but the newest ``--holdout`` labels, with one
recipe (Huber in pre-squash space as the campaign fits its labels, Adam, minibatch
256, gradient norm 0.5, fixed seeds):

- ``privileged``: an MLP (the critic's shape, 256-256-128) on the privileged vector: what a
  student that knew where every nearby walker is and how fast it goes could fit;
- ``sensor``: the campaign's actor (the paper's observation) from fresh weights;
- ``sensor-finetune``: the same from the moving average of ``--checkpoint`` (the run's
  ``checkpoints/latest.pt``);
- ``privileged-no-velocity``: the MLP with the robot's own velocity zeroed (does it copy it?);
- ``sensor-aux``: the sensor actor from fresh weights with the campaign's auxiliary head
  (``ppo.aux_walker_coef``, weight ``--aux``): its features also regress the agents' true
  states (``crowdsteer/learn/auxiliary.py``). Does being told where the walkers are, while
  learning, let the sensor actor fit its labels as the privileged MLP does?

It prints, on the held-out labels (all, and those with a walker within ``--near`` m), the
Huber loss, the mean |dv| and |dw| in units of v_max and w_max, and the share of full-turn labels
whose sign the fit shares (reversals of the current turn separately). A low privileged loss
beside a high sensor one says the walkers' states are not extracted from the sensors; equal
losses say the labels themselves are what cannot be fitted. ``--save DIR`` writes each privileged
fit as ``DIR/NAME.pt`` for ``privileged_closed_loop.py``, which drives validation episodes with
it, and each sensor fit as a policy checkpoint (``crowdsteer evaluate --methods policy:FILE``).
One thread; a diagnosis tool, it never selects a model.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import torch
from torch import nn

from crowdsteer.learn.auxiliary import (
    AGENT0,
    WalkerStateHead,
    walker_state_loss,
    walker_state_targets,
)
from crowdsteer.learn.checkpoint import load_checkpoint, load_tensors, save_checkpoint
from crowdsteer.learn.cloning import presquash_targets, turn_agreement
from crowdsteer.learn.networks import make_network, squash
from crowdsteer.learn.obs_tensors import channels_last_obs, obs_to_float, take_obs
from crowdsteer.learn.privileged import AGENTS, PRIVILEGED_DIM


class PrivilegedActor(nn.Module):
    """Privileged vector -> pre-squash (v, w)."""

    def __init__(self, zero_velocity: bool = False):
        super().__init__()
        self.zero_velocity = zero_velocity
        self.net = nn.Sequential(
            nn.Linear(PRIVILEGED_DIM, 256), nn.ReLU(), nn.Linear(256, 256), nn.ReLU(),
            nn.Linear(256, 128), nn.ReLU(), nn.Linear(128, 2),
        )  # fmt: skip

    def pre_squash(self, obs: dict[str, torch.Tensor]) -> torch.Tensor:
        x = obs["privileged"].float()
        if self.zero_velocity:
            x = torch.cat([x[:, :2], torch.zeros_like(x[:, 2:4]), x[:, 4:]], dim=-1)
        return self.net(x)


def evaluate(model, obs, act, idx: torch.Tensor, scale: torch.Tensor) -> dict[str, float]:
    """Held-out figures of ``model`` on the buffer rows ``idx``."""
    model.eval()
    raws = []
    with torch.no_grad():
        for i in range(0, len(idx), 1024):
            raws.append(model.pre_squash(obs_to_float(take_obs(obs, idx[i : i + 1024]))))
    model.train()
    raw = torch.cat(raws)
    target = presquash_targets(act[idx], scale)
    mean = squash(raw)
    err = (mean - act[idx] / scale).abs()
    res = turn_agreement(mean[:, 1], act[idx, 1] / scale[1], obs["velocity"][idx, 1].float())
    out = {
        "huber": float(nn.functional.smooth_l1_loss(raw, target)),
        "dv": float(err[:, 0].mean()),
        "dw": float(err[:, 1].mean()),
    }
    for k in ("all", "reversal"):
        a, n = res[k]
        out[f"turn_{k}"] = float(a) / max(int(n), 1)
    return out


def describe(model, obs, act, test_sets: dict[str, torch.Tensor], scale) -> str:
    """One line of held-out figures per test set."""
    return "  ".join(
        f"{name}: "
        + " ".join(f"{k} {v:.3f}" for k, v in evaluate(model, obs, act, idx, scale).items())
        for name, idx in test_sets.items()
    )


def fit(model, params, obs, act, train_idx, test_sets, scale, steps: int, lr: float,
        aux: tuple[nn.Module, float] | None = None) -> None:  # fmt: skip
    """Adam on the Huber loss of the labels; ``aux`` (head, weight): plus the weighted
    walker-state loss of the head on the sensor actor's features."""
    torch.manual_seed(0)
    opt = torch.optim.Adam(params + (list(aux[0].parameters()) if aux else []), lr=lr)
    g = torch.Generator().manual_seed(1)
    t0 = time.time()
    for s in range(steps):
        j = train_idx[torch.randint(len(train_idx), (256,), generator=g)]
        x = obs_to_float(take_obs(obs, j))
        if aux is None:
            raw = model.pre_squash(x)
            extra = 0.0
        else:
            feats = model.actor(x)
            raw = model.mean_head(feats)
            extra = aux[1] * walker_state_loss(
                aux[0](feats), walker_state_targets(obs["privileged"][j])
            )
        loss = nn.functional.smooth_l1_loss(raw, presquash_targets(act[j], scale)) + extra
        opt.zero_grad()
        loss.backward()
        torch.nn.utils.clip_grad_norm_(params, 0.5)
        if aux is not None:
            torch.nn.utils.clip_grad_norm_(aux[0].parameters(), 0.5)
        opt.step()
        if (s + 1) % max(steps // 3, 1) == 0:
            line = describe(model, obs, act, test_sets, scale)
            print(f"  step {s + 1} ({time.time() - t0:.0f} s, train {loss.item():.3f}) {line}",
                  flush=True)  # fmt: skip


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--run", default="experiments/campaign/crowdsteer-cpu-campaign")
    p.add_argument("--labels", help="a label buffer (default: the run's checkpoints/labels.pt)")
    p.add_argument("--checkpoint", help="the policy to fine-tune (default: the run's latest.pt)")
    p.add_argument("--steps", type=int, default=3000)
    p.add_argument("--holdout", type=int, default=6000)
    p.add_argument("--lr", type=float, default=3e-4)
    p.add_argument("--near", type=float, default=2.0, help="m: held-out labels near a walker")
    p.add_argument("--fits", default="privileged,sensor,sensor-finetune")
    p.add_argument("--save", help="folder for the privileged fits (NAME.pt)")
    p.add_argument("--aux", type=float, default=1.0, help="weight of sensor-aux's walker loss")
    args = p.parse_args()
    torch.set_num_threads(1)
    ckpt = Path(args.run) / "checkpoints"
    t0 = time.time()
    lab = load_tensors(Path(args.labels) if args.labels else ckpt / "labels.pt")
    obs = channels_last_obs(dict(lab["obs"]))
    act, n = lab["actions"], int(lab["actions"].shape[0])
    if "privileged" not in obs:
        raise SystemExit(
            "this label buffer holds no privileged vectors (saved before it kept them)"
        )
    age = (torch.arange(n) - int(lab["pos"])) % n  # 0 = oldest label in the ring
    known = torch.isfinite(obs["privileged"]).all(dim=1)  # rows saved before it was kept: NaN
    train_idx = torch.nonzero((age < n - args.holdout) & known).flatten()
    test_idx = torch.nonzero((age >= n - args.holdout) & known).flatten()
    a0 = obs["privileged"][:, AGENT0 : AGENT0 + 5].float()
    near = (a0[:, 4] > 0) & (a0[:, :2].norm(dim=-1) * 5.0 <= args.near)
    tests = {"held out": test_idx, f"near {args.near:g} m": test_idx[near[test_idx]]}
    print(f"{n} labels ({time.time() - t0:.0f} s to load; {AGENTS} agents in the privileged "
          f"vector), held out {len(test_idx)}, of them {int(near[test_idx].sum())} near a walker",
          flush=True)  # fmt: skip
    data = load_checkpoint(Path(args.checkpoint) if args.checkpoint else ckpt / "latest.pt")
    net = data.get("net", {})

    def sensor(weights=None):
        m = make_network(data["method"], num_beams=obs["lidar"].shape[-1],
                         depth_shape=tuple(obs["depth"].shape[-2:]),
                         privileged_dim=PRIVILEGED_DIM)  # fmt: skip
        if weights is not None:
            m.load_state_dict(weights)
        return m

    scale = torch.tensor([net.get("v_max", 1.0), net.get("w_max", 0.4)], dtype=torch.float32)
    for name in [f for f in args.fits.split(",") if f]:
        aux = None
        torch.manual_seed(0)  # every fit from the same fresh weights of its kind
        if name in ("privileged", "privileged-no-velocity"):
            m = PrivilegedActor(zero_velocity=name == "privileged-no-velocity")
            params = list(m.parameters())
        elif name in ("sensor", "sensor-finetune", "sensor-aux"):
            start = data.get("model_average", data["model"]) if name == "sensor-finetune" else None
            m = sensor(start)
            params = [*m.actor.parameters(), *m.mean_head.parameters()]
            if name == "sensor-aux":
                aux = (WalkerStateHead(m.spec.fusion), args.aux)
        else:
            raise SystemExit(f"--fits: unknown fit '{name}'")
        if name == "sensor-finetune":
            print(f"{name} before fitting: {describe(m, obs, act, tests, scale)}", flush=True)
        print(name, flush=True)
        fit(m, params, obs, act, train_idx, tests, scale, args.steps, args.lr, aux)
        if args.save:
            Path(args.save).mkdir(parents=True, exist_ok=True)
            out = Path(args.save) / f"{name}.pt"
            if isinstance(m, PrivilegedActor):
                torch.save({"state_dict": m.state_dict(), "zero_velocity": m.zero_velocity,
                            "scale": scale, "labels": len(train_idx), "steps": args.steps},
                           out)  # fmt: skip
            else:  # a policy checkpoint: crowdsteer evaluate --methods policy:OUT
                m.eval()
                save_checkpoint(out, {"method": data["method"], "net": net,
                                      "model": m.state_dict()})  # fmt: skip


if __name__ == "__main__":
    main()

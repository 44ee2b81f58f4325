"""Policy networks: the paper's fusion network, its CPU-sized twin, Fan et al.'s lidar network and
the depth-only ablation. Each is an actor-critic: a Gaussian policy over (v, w) whose mean is
``v = v_max * sigmoid(.)`` and ``w = w_max * tanh(.)`` (the paper's output layer), a learned
state-independent log-std, and a value head on the fused features.

Inputs are the normalized observations of ``crowdsteer.world.observation`` with a batch dimension:
``lidar`` (B, F, 512), ``depth`` (B, F, 120, 150), ``goal`` (B, 2), ``velocity`` (B, 2), with F
the network's ``frames`` (3, the paper's, unless a config's ``network.frames`` says more).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import torch
from torch import nn

from crowdsteer.errors import InputError

METHODS = ("crowdsteer", "crowdsteer-cpu", "lidar", "depth", "depth-cpu")
MAX_FRAMES = 12
# The first layer of each sensor branch: the layers whose input channels are the frames.
FRAME_LAYERS = ("lidar_branch.0.weight", "depth_branch.0.weight")


@dataclass(frozen=True)
class NetSpec:
    """Which sensors a method uses and how wide its branches are."""

    method: str
    lidar: bool
    depth: bool
    lidar_channels: tuple[int, int] = (32, 16)
    lidar_fc: int = 256
    depth_convs: tuple[tuple[int, int, int], ...] = ((64, 5, 2), (64, 5, 1), (32, 3, 2))
    depth_fc: tuple[int, ...] = (512, 256)
    fusion: int = 128
    init_log_std: float = -1.0


SPECS: dict[str, NetSpec] = {
    # The paper, layer for layer (Section 4.2).
    "crowdsteer": NetSpec("crowdsteer", True, True),
    # Same four branches, sized for PPO on a 2-core CPU: strided convs shrink the image early.
    "crowdsteer-cpu": NetSpec(
        "crowdsteer-cpu",
        True,
        True,
        lidar_channels=(16, 16),
        lidar_fc=128,
        depth_convs=((8, 8, 4), (16, 4, 2), (16, 3, 2)),
        depth_fc=(128,),
    ),
    # Fan et al. 2018 (public port): Conv1D 32/k5/s2 -> Conv1D 32/k3/s2 -> FC 256 -> FC 128.
    "lidar": NetSpec("lidar", True, False, lidar_channels=(32, 32), lidar_fc=256),
    # The paper's depth-only ablation: the depth branch of the fusion network alone.
    "depth": NetSpec("depth", False, True),
    # The same ablation of crowdsteer-cpu: its depth branch alone (trainable on the CPU, and the
    # like-for-like comparison for the shipped default policy).
    "depth-cpu": NetSpec(
        "depth-cpu", False, True, depth_convs=((8, 8, 4), (16, 4, 2), (16, 3, 2)), depth_fc=(128,)
    ),
}


def squash(raw: torch.Tensor, scale: torch.Tensor | float = 1.0) -> torch.Tensor:
    """The mean head's output (B, 2) -> (v, w) in units of ``scale`` (v_max, w_max):
    ``sigmoid`` for v, ``tanh`` for w (the paper's output layer)."""
    return torch.stack([torch.sigmoid(raw[:, 0]), torch.tanh(raw[:, 1])], dim=-1) * scale


def _conv_out(size: int, k: int, s: int) -> int:
    return (size - k) // s + 1


class Body(nn.Module):
    """The sensor branches and the fusion layer of ``spec``: observation -> features (B, fusion)."""

    def __init__(self, spec: NetSpec, num_beams: int, depth_shape: tuple[int, int], frames: int):
        super().__init__()
        self.spec = spec
        width = 4  # goal (2) + velocity (2)
        if spec.lidar:
            c1, c2 = spec.lidar_channels
            n = _conv_out(_conv_out(num_beams, 5, 2), 3, 2)
            self.lidar_branch = nn.Sequential(
                nn.Conv1d(frames, c1, 5, 2), nn.ReLU(),
                nn.Conv1d(c1, c2, 3, 2), nn.ReLU(),
                nn.Flatten(), nn.Linear(c2 * n, spec.lidar_fc), nn.ReLU(),
            )  # fmt: skip
            width += spec.lidar_fc
        if spec.depth:
            layers: list[nn.Module] = []
            ch, (h, w) = frames, depth_shape
            for out_ch, k, s in spec.depth_convs:
                layers += [nn.Conv2d(ch, out_ch, k, s), nn.ReLU()]
                ch, h, w = out_ch, _conv_out(h, k, s), _conv_out(w, k, s)
            layers.append(nn.Flatten())
            prev = ch * h * w
            for size in spec.depth_fc:
                layers += [nn.Linear(prev, size), nn.ReLU()]
                prev = size
            self.depth_branch = nn.Sequential(*layers)
            width += prev
        self.fusion = nn.Sequential(nn.Linear(width, spec.fusion), nn.ReLU())

    def forward(self, obs: dict[str, torch.Tensor]) -> torch.Tensor:
        parts = [obs["goal"], obs["velocity"]]
        if self.spec.lidar:
            parts.append(self.lidar_branch(obs["lidar"]))
        if self.spec.depth:
            parts.append(self.depth_branch(obs["depth"]))
        return self.fusion(torch.cat(parts, dim=-1))


class ActorCritic(nn.Module):
    """Gaussian actor-critic over the sensor branches of ``spec``.

    Actor and critic have bodies of the same architecture but separate weights: with a shared
    trunk the value loss (returns of +-20 from goal and collision terms) swamped the policy
    gradient under gradient clipping, and the empty-scene learning check did not learn to steer.
    """

    def __init__(
        self,
        spec: NetSpec,
        num_beams: int = 512,
        depth_shape: tuple[int, int] = (120, 150),
        v_max: float = 1.0,
        w_max: float = 0.4,
        frames: int = 3,
        privileged_dim: int = 0,
        turn_modes: int = 0,
    ):
        super().__init__()
        if turn_modes == 1 or turn_modes < 0:
            raise ValueError(f"turn_modes must be 0 (off) or >= 2, got {turn_modes}")
        self.spec = spec
        if not 1 <= int(frames) <= MAX_FRAMES:
            raise ValueError(f"frames must be in [1, {MAX_FRAMES}], got {frames}")
        self.num_beams, self.depth_shape = num_beams, tuple(depth_shape)
        self.frames = int(frames)
        self.privileged_dim = int(privileged_dim)
        self.turn_modes = int(turn_modes)
        self.register_buffer("action_scale", torch.tensor([v_max, w_max], dtype=torch.float32))
        self.actor = Body(spec, num_beams, self.depth_shape, frames)
        if self.privileged_dim:  # asymmetric: the critic sees the simulator's state (privileged.py)
            self.critic = nn.Sequential(
                nn.Linear(self.privileged_dim, 256), nn.ReLU(),
                nn.Linear(256, 256), nn.ReLU(),
                nn.Linear(256, spec.fusion), nn.ReLU(),
            )  # fmt: skip
        else:
            self.critic = Body(spec, num_beams, self.depth_shape, frames)
        self.mean_head = nn.Linear(spec.fusion, 2)
        self.value_head = nn.Linear(spec.fusion, 1)
        self.log_std = nn.Parameter(torch.full((2,), spec.init_log_std))
        # Small initial means: the untrained policy drives at about v_max / 2, w about 0.
        nn.init.orthogonal_(self.mean_head.weight, 0.01)
        nn.init.zeros_(self.mean_head.bias)
        nn.init.orthogonal_(self.value_head.weight, 1.0)
        nn.init.zeros_(self.value_head.bias)
        if self.turn_modes:  # registered last: its parameters follow all others (optimizer)
            # K candidate turn rates and a logit each (multiple-choice imitation): the mean's w
            # is the most probable candidate, so where labels go left in some states and right
            # in like ones the fit keeps both turns instead of averaging them to straight ahead.
            self.turn_head = nn.Linear(spec.fusion, 2 * self.turn_modes)
            self.init_turn_modes()

    @torch.no_grad()
    def init_turn_modes(self, spread: float = 0.25, sharpness: float = 4.0) -> None:
        """Start the turn candidates from the mean head's w: candidate k is that w (pre-tanh)
        plus an offset in [-spread, spread], with a logit ``sharpness x offset_k x w``, so the
        candidate on the side the current w points to is chosen and the policy drives as before
        (to within ``spread`` before the tanh), while the offsets break the candidates' symmetry."""
        k = self.turn_modes
        offsets = torch.linspace(-1.0, 1.0, k)
        w_row, w_bias = self.mean_head.weight[1], self.mean_head.bias[1]
        self.turn_head.weight[:k] = w_row
        self.turn_head.bias[:k] = w_bias + spread * offsets
        self.turn_head.weight[k:] = sharpness * offsets[:, None] * w_row
        self.turn_head.bias[k:] = sharpness * offsets * w_bias

    def raw_heads(
        self, features: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor | None, torch.Tensor | None]:
        """Actor features (B, fusion) -> (pre-squash mean (B, 2), the turn candidates' pre-tanh
        w (B, K) and logits (B, K)); without turn modes the last two are None. With them the
        mean's w is the candidate of the largest logit."""
        raw = self.mean_head(features)
        if not self.turn_modes:
            return raw, None, None
        out = self.turn_head(features)
        modes, logits = out[:, : self.turn_modes], out[:, self.turn_modes :]
        chosen = modes.gather(1, logits.argmax(dim=1, keepdim=True))
        return torch.cat([raw[:, :1], chosen], dim=1), modes, logits

    def mean_near(self, obs: dict[str, torch.Tensor], old_mean: torch.Tensor) -> torch.Tensor:
        """Like ``mean``, but with turn candidates w is the candidate nearest ``old_mean``'s w
        (B, 2, command units) rather than the chosen one: PPO's trust region then holds each
        candidate near where it acted, and which candidate acts is the logits' (the labels')
        choice, where a switch of candidate would read as a jump of the whole action."""
        raw, modes, _ = self.raw_heads(self.actor(obs))
        if modes is not None:
            w = torch.tanh(modes) * self.action_scale[1]
            near = (w - old_mean[:, 1:]).abs().argmin(dim=1, keepdim=True)
            raw = torch.cat([raw[:, :1], modes.gather(1, near)], dim=1)
        return squash(raw, self.action_scale)

    def pre_squash(self, obs: dict[str, torch.Tensor]) -> torch.Tensor:
        """The mean head's output (B, 2) before the sigmoid (v) and tanh (w)."""
        return self.raw_heads(self.actor(obs))[0]

    def mean(self, obs: dict[str, torch.Tensor]) -> torch.Tensor:
        """Action mean (B, 2) in command units (m/s, rad/s)."""
        return squash(self.pre_squash(obs), self.action_scale)

    def value(self, obs: dict[str, torch.Tensor]) -> torch.Tensor:
        x = obs["privileged"] if self.privileged_dim else obs
        return self.value_head(self.critic(x)).squeeze(-1)

    def std(self) -> torch.Tensor:
        return torch.exp(self.log_std.clamp(-5.0, 1.0)) * self.action_scale

    def forward(self, obs: dict[str, torch.Tensor]) -> torch.Tensor:
        """Mean action, for deployment and ONNX export."""
        return self.mean(obs)

    def actor_parameters(self) -> list[nn.Parameter]:
        turn = [*self.turn_head.parameters()] if self.turn_modes else []
        return [*self.actor.parameters(), *self.mean_head.parameters(), self.log_std, *turn]

    def critic_parameters(self) -> list[nn.Parameter]:
        return [*self.critic.parameters(), *self.value_head.parameters()]

    @property
    def stored_keys(self) -> tuple[str, ...]:
        """What rollouts keep per sample: the actor's inputs, and the critic's if it differs."""
        return self.input_keys + (("privileged",) if self.privileged_dim else ())

    @property
    def critic_keys(self) -> tuple[str, ...]:
        """What ``value`` reads: the privileged key alone, or the actor's inputs."""
        return ("privileged",) if self.privileged_dim else self.input_keys

    @property
    def input_keys(self) -> tuple[str, ...]:
        s = self.spec
        return (
            (("lidar",) if s.lidar else ())
            + (("depth",) if s.depth else ())
            + (
                "goal",
                "velocity",
            )
        )


def turn_modes_of(state: dict[str, torch.Tensor]) -> int:
    """The number of turn candidates a state dict's weights hold (0: none)."""
    w = state.get("turn_head.weight")
    return 0 if w is None else int(w.shape[0]) // 2


def load_weights(
    model: ActorCritic, state: dict[str, torch.Tensor], fresh: tuple[str, ...] = ()
) -> bool:
    """``model.load_state_dict(state)``, where weights without a turn head may start a model with
    one (its candidates then start from the loaded mean head: ``init_turn_modes``), and the
    modules named by the key prefixes ``fresh`` keep their own weights, and weights that read
    fewer frames than ``model`` are expanded to its frames (``expand_frames``). Returns True
    when the turn head was started so; any other mismatch raises ``RuntimeError``."""
    if state and frames_of(state) < model.frames:
        state = expand_frames(state, model.frames)
    stored = turn_modes_of(state)
    if stored and stored != model.turn_modes:
        raise RuntimeError(f"weights hold {stored} turn modes, the network {model.turn_modes}")
    added = bool(model.turn_modes) and not stored
    allowed = fresh + (("turn_head.",) if added else ())
    missing, unexpected = model.load_state_dict(state, strict=False)
    stray = [k for k in missing if not k.startswith(allowed)]
    if stray or unexpected:
        raise RuntimeError(f"weights missing {stray[:3]}, unexpected {unexpected[:3]}")
    if added:
        model.init_turn_modes()
    return added


def frames_of(state: dict[str, torch.Tensor]) -> int:
    """The number of frames a state dict's sensor branches read (3 where it has none)."""
    for name in FRAME_LAYERS:
        for body in ("actor.", "critic."):
            w = state.get(body + name)
            if w is not None:
                return int(w.shape[1])
    return 3


def expand_frames(state: dict[str, torch.Tensor], frames: int) -> dict[str, torch.Tensor]:
    """Weights read ``frames_of(state)`` frames -> the same network reading ``frames``: the
    first layer of each sensor branch gets zero weights for the older frames, placed first (the
    stacks are oldest first), so the expanded network computes exactly what the stored one did
    from the newest frames, and training decides what the older ones are worth. A state that
    already reads ``frames`` is returned unchanged; fewer frames than stored raise ValueError."""
    have = frames_of(state)
    if frames == have:
        return state
    if frames < have:
        raise ValueError(f"weights read {have} frames; cannot cut them to {frames}")
    out = dict(state)
    for key, w in state.items():
        if key.split(".", 1)[-1] in FRAME_LAYERS:
            pad = w.new_zeros((w.shape[0], frames - have, *w.shape[2:]))
            out[key] = torch.cat([pad, w], dim=1)
    return out


def make_network(method: str, **kwargs) -> ActorCritic:
    if method not in SPECS:
        raise InputError(f"unknown method '{method}'; available: {', '.join(METHODS)}")
    return ActorCritic(SPECS[method], **kwargs)


class MeanAction(nn.Module):
    """``model.mean`` taking the observation tensors positionally, in ``model.input_keys``
    order: ONNX export and TorchScript tracing take tensors, not a dict."""

    def __init__(self, model: ActorCritic):
        super().__init__()
        self.model = model
        self.keys = model.input_keys

    def forward(self, *xs: torch.Tensor) -> torch.Tensor:
        return self.model.mean(dict(zip(self.keys, xs, strict=True)))


def traced_mean(model: ActorCritic):
    """``model.mean`` as a TorchScript trace: the same ATen ops without the Python module
    overhead (~0.3 ms of ~1.1 ms per batch-1 call of crowdsteer-cpu here). The trace shares
    ``model``'s parameter tensors, so ``load_state_dict`` on ``model`` updates it too. Returns a
    function of an observation dict (any batch size), for inference under ``torch.no_grad``.

    ``torch.jit.trace`` is deprecated from torch 2.10 on but works in the pinned 2.13; where it
    fails or is gone, this falls back to ``model.mean`` (same results, slower).
    """
    example = example_observation(model, 1, model.num_beams, model.depth_shape)
    keys = model.input_keys
    try:
        with torch.no_grad(), warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)
            traced = torch.jit.trace(
                MeanAction(model).eval(), tuple(example[k] for k in keys), check_trace=False
            )
    except Exception:  # noqa: BLE001 - any tracing failure: the eager path is always correct
        return model.mean

    def mean(obs: dict[str, torch.Tensor]) -> torch.Tensor:
        return traced(*(obs[k] for k in keys))

    return mean


def count_parameters(model: nn.Module) -> int:
    return sum(p.numel() for p in model.parameters())


def count_macs(model: ActorCritic, num_beams: int = 512, depth_shape=(120, 150)) -> int:
    """Multiply-accumulates of one policy forward pass (actor body and mean head)."""
    total = 0

    def hook(mod, inp, out):
        nonlocal total
        if isinstance(mod, nn.Linear):
            total += mod.in_features * mod.out_features
        elif isinstance(mod, nn.Conv1d | nn.Conv2d):
            k = int(torch.tensor(mod.kernel_size).prod())
            total += out[0].numel() * mod.in_channels * k

    handles = [m.register_forward_hook(hook) for m in model.modules()]
    with torch.no_grad():
        model.mean(example_observation(model, 1, num_beams, depth_shape))
    for h in handles:
        h.remove()
    return total


def example_observation(
    model: ActorCritic, batch: int = 1, num_beams: int = 512, depth_shape=(120, 150)
) -> dict[str, torch.Tensor]:
    """A batch of plausible observations (mid-range readings) for shapes, FLOPs and export."""
    obs = {"goal": torch.full((batch, 2), 0.5), "velocity": torch.zeros(batch, 2)}
    if model.spec.lidar:
        obs["lidar"] = torch.full((batch, model.frames, num_beams), 0.5)
    if model.spec.depth:
        obs["depth"] = torch.full((batch, model.frames, *depth_shape), 0.5)
    return obs

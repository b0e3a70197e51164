"""The actor-critic interface shared by DS-RNN, HEIGHT and NaviSTAR.

A network keeps a recurrent state (a tuple of tensors, batch first) and maps one step's inputs to
actor features, a value and the next state (:meth:`RecurrentActorCritic.forward_step`).  The base adds
what the PPO of pytorch-a2c-ppo-acktr (the code base of DS-RNN and HEIGHT) does around it:

* the state is zeroed where an episode starts (``episode_start``), so nothing flows across episodes;
* :meth:`evaluate_sequence` runs a ``[T, B]`` rollout segment step by step (back-propagation
  through time) from the state stored at its first step;
* the action distribution: a diagonal Gaussian with a state-independent learnable log-std (DS-RNN,
  NaviSTAR) or a categorical head (HEIGHT's discrete action set);
* orthogonal initialisation with zero biases (gain sqrt(2) for hidden layers, 1 for the Gaussian mean,
  0.01 for logits), orthogonal GRU weights.
"""

from __future__ import annotations

import abc
import math
from typing import Optional

import torch
from torch import nn

State = tuple[torch.Tensor, ...]


def init_linear(layer: nn.Linear, gain: float = math.sqrt(2.0)) -> nn.Linear:
    """Orthogonal weights with ``gain``, zero bias (pytorch-a2c-ppo-acktr's ``init_``)."""
    nn.init.orthogonal_(layer.weight, gain=gain)
    if layer.bias is not None:
        nn.init.zeros_(layer.bias)
    return layer


def init_gru(cell: nn.GRUCell) -> nn.GRUCell:
    """Orthogonal GRU weights, zero biases."""
    for name, p in cell.named_parameters():
        if "weight" in name:
            nn.init.orthogonal_(p)
        else:
            nn.init.zeros_(p)
    return cell


def tanh_mlp(dims: list[int]) -> nn.Sequential:
    """Linear layers with Tanh after each (the actor and critic bodies of DS-RNN and HEIGHT)."""
    layers: list[nn.Module] = []
    for a, b in zip(dims[:-1], dims[1:]):
        layers += [init_linear(nn.Linear(a, b)), nn.Tanh()]
    return nn.Sequential(*layers)


def masked_softmax(scores: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
    """Softmax over the last axis restricted to ``mask``; all-zero weights where no entry is real."""
    m = mask > 0
    w = torch.softmax(scores.masked_fill(~m, -1e9), dim=-1) * m
    return w / w.sum(-1, keepdim=True).clamp(min=1e-12)


class RecurrentActorCritic(nn.Module, abc.ABC):
    """Base of the three networks (module docstring).  ``action_dim``: 2 for the holonomic
    velocity (Gaussian), or the number of discrete actions when ``discrete``."""

    #: which encoder of :mod:`.features` builds the inputs
    input_kind: str = ""

    def __init__(self, feature_dim: int, action_dim: int = 2, discrete: bool = False, init_log_std: float = 0.0):
        super().__init__()
        self.discrete = bool(discrete)
        self.action_dim = int(action_dim)
        if self.discrete:
            self.action_head = init_linear(nn.Linear(feature_dim, action_dim), gain=0.01)
        else:
            self.action_head = init_linear(nn.Linear(feature_dim, action_dim), gain=1.0)
            self.log_std = nn.Parameter(torch.full((action_dim,), float(init_log_std)))

    # -- to implement ---------------------------------------------------------------------------
    @abc.abstractmethod
    def initial_state(self, batch: int) -> State:
        """The zero recurrent state of ``batch`` episodes."""

    @abc.abstractmethod
    def forward_step(self, inputs: dict, state: State) -> tuple[torch.Tensor, torch.Tensor, State]:
        """One step: ``(actor features [B, F], value [B], next state)``."""

    @abc.abstractmethod
    def critic_parameters(self) -> list[nn.Parameter]:
        """The parameters only the value depends on (trained alone during the critic warm-up)."""

    # -- shared -----------------------------------------------------------------------------------
    def step(self, inputs: dict, state: State, episode_start: Optional[torch.Tensor] = None):
        """:meth:`forward_step` after zeroing the state of episodes that start now (``episode_start [B]``)."""
        if episode_start is not None:
            keep = 1.0 - episode_start.float()
            state = tuple(s * keep.view(-1, *([1] * (s.dim() - 1))) for s in state)
        return self.forward_step(inputs, state)

    def evaluate_sequence(self, inputs: dict, state: State, episode_start: torch.Tensor):
        """Actor features ``[T, B, F]`` and values ``[T, B]`` of a segment ``inputs[k] [T, B, ...]`` from the
        state at its first step; the state is reset wherever ``episode_start [T, B]`` is set."""
        T = episode_start.shape[0]
        feats, values = [], []
        for t in range(T):
            f, v, state = self.step({k: x[t] for k, x in inputs.items()}, state, episode_start[t])
            feats.append(f)
            values.append(v)
        return torch.stack(feats), torch.stack(values)

    def distribution(self, features: torch.Tensor) -> torch.distributions.Distribution:
        out = self.action_head(features)
        if self.discrete:
            return torch.distributions.Categorical(logits=out)
        return torch.distributions.Normal(out, self.log_std.exp().expand_as(out))

    def log_prob_entropy(self, features: torch.Tensor, actions: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Log-probability of ``actions`` and the entropy, one value per sample."""
        d = self.distribution(features)
        if self.discrete:
            return d.log_prob(actions.long()), d.entropy()
        return d.log_prob(actions).sum(-1), d.entropy().sum(-1)

    def mode(self, features: torch.Tensor) -> torch.Tensor:
        """The deterministic action: the Gaussian mean or the most likely discrete action."""
        out = self.action_head(features)
        return out.argmax(-1) if self.discrete else out


def select_state(state: State, index) -> State:
    """The recurrent state of the episodes ``index`` (batch axis 0)."""
    return tuple(s[index] for s in state)


def cat_states(states: list[State]) -> State:
    """Concatenate per-episode states along the batch axis."""
    return tuple(torch.cat(parts, dim=0) for parts in zip(*states))

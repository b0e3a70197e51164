"""A trained network acting in episodes: the shared core of the planner and the trainer's validation.

:class:`RecurrentPolicy` holds one recurrent state and one slot memory per episode key and runs every
episode of a batch through one forward call; its output is the holonomic velocity of the network's
Gaussian (its mean when deterministic) scaled to norm ``<= v_pref``.  Checkpoints are dicts with the
network name, its constructor arguments, the weights, the encoder settings and the training stats.
"""

from __future__ import annotations

from pathlib import Path
from typing import Hashable, Optional, Sequence

import numpy as np
import torch

from baselines.crowdnav_rl.crowds import clip_speed
from baselines.crowdnav_rl.features import ObservationEncoder
from baselines.crowdnav_rl.networks import build_network
from baselines.crowdnav_rl.recurrent import RecurrentActorCritic, cat_states, select_state
from envs.types import Observation

CHECKPOINT_KEYS = ("network", "kwargs", "state_dict", "encoder", "stats")


def to_tensors(inputs: dict) -> dict:
    return {k: torch.from_numpy(v) for k, v in inputs.items()}


class RecurrentPolicy:
    """Network + observation encoder + per-episode recurrent state (module docstring)."""

    def __init__(self, net: RecurrentActorCritic, encoder: ObservationEncoder):
        if net.discrete:
            raise ValueError("RecurrentPolicy drives the holonomic (Gaussian) networks")
        self.net = net
        self.encoder = encoder
        self._states: dict[Hashable, tuple] = {}

    def begin(self, keys: Sequence[Hashable]) -> None:
        for key in keys:
            self.encoder.begin(key)
            self._states[key] = self.net.initial_state(1)

    def end(self, key: Hashable) -> None:
        self.encoder.end(key)
        self._states.pop(key, None)

    def velocities(self, observations: Sequence[Observation], keys: Sequence[Hashable], deterministic: bool = True,
                   generator: Optional[torch.Generator] = None) -> np.ndarray:
        """Holonomic velocities ``[B, 2]`` (norm ``<= v_pref``) for one step of the episodes ``keys``."""
        inputs = to_tensors(self.encoder.encode(observations, keys))
        state = cat_states([self._states[k] for k in keys])
        with torch.no_grad():
            feats, _, new_state = self.net.step(inputs, state)
            if deterministic:
                a = self.net.mode(feats)
            else:
                d = self.net.distribution(feats)
                a = d.mean + d.stddev * torch.randn(d.mean.shape, generator=generator)
        for b, key in enumerate(keys):
            self._states[key] = select_state(new_state, slice(b, b + 1))
        return clip_speed(a.numpy(), self.encoder.v_pref)


def encoder_dict(encoder: ObservationEncoder) -> dict:
    """The encoder's settings as a checkpoint stores them (``ObservationEncoder(**d)`` rebuilds it)."""
    return {"kind": encoder.kind, "slots": encoder.slots, "dt": encoder.dt, "v_pref": encoder.v_pref,
            "lidar_beams": encoder.lidar_beams, "lidar_range": encoder.lidar_range,
            "map_resolution": encoder.map_resolution, "goal_frame": encoder.goal_frame}


def checkpoint_dict(name: str, kwargs: dict, net: RecurrentActorCritic, encoder: ObservationEncoder,
                    stats: dict) -> dict:
    return {"network": name, "kwargs": dict(kwargs), "state_dict": net.state_dict(), "encoder": encoder_dict(encoder),
            "stats": dict(stats)}


def load_policy(path: Path) -> tuple[RecurrentPolicy, dict]:
    """The policy of a checkpoint written by :func:`checkpoint_dict` and the checkpoint itself."""
    ckpt = torch.load(path, map_location="cpu", weights_only=True)
    missing = [k for k in CHECKPOINT_KEYS if k not in ckpt]
    if missing:
        raise ValueError(f"{path} is not a recurrent-PPO checkpoint (missing {missing})")
    net = build_network(ckpt["network"], **ckpt["kwargs"])
    net.load_state_dict(ckpt["state_dict"])
    net.eval()
    return RecurrentPolicy(net, ObservationEncoder(**ckpt["encoder"])), ckpt

"""``RecurrentPPOPlanner``: DS-RNN, HEIGHT or NaviSTAR behind the benchmark's planner interface.

Each step the network maps the observation (and its recurrent state) to a holonomic velocity, the
mean of its Gaussian scaled to norm ``<= v_pref``; :func:`baselines.holonomic_tracking.track_holonomic_velocity`
turns it into the unicycle command under the robot's limits - the paper's evaluation of these
holonomically trained networks.  All episodes of a lockstep batch go through one forward call; every
episode keeps its own recurrent state and pedestrian slots, started by ``reset_batch`` and released by
``end_episode``, so episodes can be refilled while others run.  Checkpoints
(``baselines/crowdnav_rl/checkpoints/<network>.pt``, written by :mod:`.train`) carry the network,
its sizes and the observation settings.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any, Optional, Sequence

import torch

from baselines.crowdnav_rl.networks import NETWORKS
from baselines.crowdnav_rl.policy import load_policy
from baselines.holonomic_tracking import track_holonomic_velocity
from envs.types import Observation
from planners.base import Planner, PlannerMetadata, SceneInfo
from planners.checkpoints import file_fingerprint

CHECKPOINT_DIR = Path(__file__).resolve().parent / "checkpoints"
NAMES = {"dsrnn": "DS-RNN", "height": "HEIGHT", "navistar": "NaviSTAR"}


def resolve_checkpoint(network: str, checkpoint: Optional[str]) -> Path:
    """``None`` -> the shipped ``checkpoints/<network>.pt``; anything else is a path."""
    path = CHECKPOINT_DIR / f"{network}.pt" if not checkpoint else Path(str(checkpoint))
    if not path.exists():
        shipped = sorted(p.stem for p in CHECKPOINT_DIR.glob("*.pt"))
        raise FileNotFoundError(f"recurrent-PPO checkpoint not found: {path}. Shipped: {shipped}; train one with "
                                f"`python -m baselines.crowdnav_rl.train rl_network={network}`.")
    return path


class RecurrentPPOPlanner(Planner):
    """A recurrent PPO network, tracked by the unicycle (module docstring)."""

    supports_batch = True
    supports_refill = True

    def __init__(self, network: str = "dsrnn", checkpoint: Optional[str] = None, threads: int = 1):
        if network not in NETWORKS:
            raise ValueError(f"network = {network!r}; allowed: {list(NETWORKS)}")
        if int(threads) < 1:
            raise ValueError(f"threads = {threads!r}; allowed: an integer >= 1")
        path = resolve_checkpoint(network, checkpoint)
        self.policy, ckpt = load_policy(path)
        if ckpt["network"] != network:
            raise ValueError(f"{path} holds a {ckpt['network']!r} network, not {network!r}")
        self.checkpoint = path
        self.stats = ckpt["stats"]
        self.fingerprint = file_fingerprint(path)
        self.threads = int(threads)
        self.metadata = PlannerMetadata(name=NAMES[network], kinematics="holonomic (tracked by a unicycle controller)")
        self._infos: dict[Any, SceneInfo] = {}

    def _check(self, info: SceneInfo) -> None:
        if abs(float(info.dt) - self.policy.encoder.dt) > 1e-9:
            raise ValueError(f"{self.metadata.name} was trained with dt = {self.policy.encoder.dt} s; the environment "
                             f"runs dt = {info.dt} s (allowed: the training dt)")

    def reset(self, scene_info: SceneInfo) -> None:
        self.reset_batch([dataclasses.replace(scene_info, episode_id=None)])

    def reset_batch(self, scene_infos: Sequence[SceneInfo]) -> None:
        """Start the episodes of ``scene_infos``; running episodes keep their state (refills)."""
        for info in scene_infos:
            self._check(info)
        for info in scene_infos:
            self.policy.end(info.episode_id)
            self.policy.begin([info.episode_id])
            self._infos[info.episode_id] = info

    def end_episode(self, episode_id) -> None:
        self.policy.end(episode_id)
        self._infos.pop(episode_id, None)

    def act(self, obs: Observation) -> tuple[float, float]:
        return self.act_batch([obs], [None])[0]

    def act_batch(self, observations: Sequence[Observation], episode_ids: Sequence[Any]) -> list[tuple[float, float]]:
        if len(observations) != len(episode_ids):
            raise ValueError(f"act_batch: {len(observations)} observations but {len(episode_ids)} episode ids")
        for eid in episode_ids:
            if eid not in self._infos:
                raise ValueError(f"act_batch: unknown episode id {eid!r} (not started by reset_batch)")
        torch.set_num_threads(self.threads)
        velocities = self.policy.velocities(observations, list(episode_ids))
        return [track_holonomic_velocity(v, obs.robot, self._infos[e].dt, self._infos[e].limits)
                for v, obs, e in zip(velocities, observations, episode_ids)]

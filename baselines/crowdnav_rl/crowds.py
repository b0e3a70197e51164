"""The training crowds: ``B`` episodes of the ``random_crowd`` distribution stepped together.

Scenes are :func:`envs.scenarios.random_crowd.scene_from_seed` with seeds ``seed, seed + 1, ...``
(the trainer's training seeds are disjoint from the comparison set's 1010-1509 and from its
validation seeds); each environment starts the next unused seed when its episode ends.  The policy's
action is the holonomic velocity ``(vx, vy)`` of DS-RNN's holonomic robot, scaled down to norm
``<= v_pref``; :func:`baselines.holonomic_tracking.track_holonomic_velocity` turns it into the
unicycle command the simulator executes (the same tracking the planner uses under evaluation).
The reward is :class:`envs.crowd_env.RewardConfig` with DS-RNN's constants (:func:`dsrnn_reward`).
An episode ends at success, collision or timeout (the timeout is terminal, as in DS-RNN's PPO).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from baselines.holonomic_tracking import track_holonomic_velocity
from envs.crowd_env import RewardConfig
from envs.simulator import CrowdSim, SimConfig
from envs.types import Observation, Outcome


def dsrnn_reward() -> RewardConfig:
    """DS-RNN's reward (shared by NaviSTAR; HEIGHT's without its unicycle terms): success +10, collision
    -20, timeout 0, ``(d_min - 0.25) * 10 * dt`` under 0.25 m, potential shaping ``2 (d_prev - d_now)``."""
    return RewardConfig(success=10.0, collision=-20.0, timeout=0.0, discomfort_dist=0.25, discomfort_scale=10.0,
                        progress_weight=2.0)


def clip_speed(velocity: np.ndarray, v_pref: float) -> np.ndarray:
    """Scale holonomic velocities ``[..., 2]`` down to norm ``<= v_pref`` (DS-RNN's holonomic action)."""
    v = np.asarray(velocity, dtype=np.float64)
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return v * np.minimum(1.0, v_pref / np.maximum(n, 1e-12))


def training_scene(seed: int):
    from envs.scenarios.random_crowd import scene_from_seed

    return scene_from_seed(int(seed), index=int(seed), suite="random_crowd_train")


@dataclass
class FinishedEpisode:
    env: int
    seed: int
    outcome: Outcome
    steps: int
    episode_return: float


class TrainingCrowds:
    """``num_envs`` simulators with automatic restarts on the next training seed (module docstring)."""

    def __init__(self, num_envs: int, first_seed: int, reward: RewardConfig, config: SimConfig = SimConfig(),
                 v_pref: float = 1.0):
        self.config = config
        self.reward = reward
        self.v_pref = float(v_pref)
        self.next_seed = int(first_seed)
        self.sims: list[CrowdSim] = []
        self.seeds: list[int] = []
        self.returns = np.zeros(num_envs)
        for _ in range(num_envs):
            self.sims.append(self._new_sim())
            self.seeds.append(self.next_seed - 1)

    def _new_sim(self) -> CrowdSim:
        sim = CrowdSim(training_scene(self.next_seed), self.config)
        self.next_seed += 1
        return sim

    @property
    def num_envs(self) -> int:
        return len(self.sims)

    def observations(self) -> list[Observation]:
        return [s.observation() for s in self.sims]

    def step(self, velocities: np.ndarray) -> tuple[np.ndarray, np.ndarray, list[FinishedEpisode]]:
        """Apply holonomic ``velocities [B, 2]``; returns rewards ``[B]``, dones ``[B]`` and the episodes that
        ended (their environments already hold the next episode)."""
        v = clip_speed(velocities, self.v_pref)
        rewards = np.zeros(self.num_envs)
        dones = np.zeros(self.num_envs, dtype=bool)
        finished = []
        dt = self.config.dt
        for i, sim in enumerate(self.sims):
            cmd = track_holonomic_velocity(v[i], sim.robot, dt, self.config.limits)
            d_prev = float(np.linalg.norm(sim.robot[:2] - sim.scene.goal))
            res = sim.step(*cmd)
            d_now = float(np.linalg.norm(sim.robot[:2] - sim.scene.goal))
            rewards[i] = self.reward(res, dt, d_prev - d_now)
            self.returns[i] += rewards[i]
            if res.done:
                dones[i] = True
                finished.append(FinishedEpisode(i, self.seeds[i], res.outcome, sim.step_count,
                                                float(self.returns[i])))
                self.returns[i] = 0.0
                self.sims[i] = self._new_sim()
                self.seeds[i] = self.next_seed - 1
        return rewards, dones, finished

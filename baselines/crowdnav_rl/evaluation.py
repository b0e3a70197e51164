"""Lockstep validation of a :class:`.policy.RecurrentPolicy` on given scenes (the trainer's held-out
check; the benchmark itself evaluates through :mod:`.planner`)."""

from __future__ import annotations

from typing import Sequence

import numpy as np

from baselines.crowdnav_rl.policy import RecurrentPolicy
from baselines.holonomic_tracking import track_holonomic_velocity
from envs.crowd_env import RewardConfig
from envs.simulator import CrowdSim, SimConfig
from envs.types import Outcome, Scene


def validate(policy: RecurrentPolicy, scenes: Sequence[Scene], config: SimConfig, reward: RewardConfig,
             gamma: float = 0.99) -> dict:
    """Deterministic episodes of all ``scenes`` in one batch: success / collision / timeout rates, the mean
    time to goal of the successes and the mean discounted return (``reward``, discount ``gamma``)."""
    sims = [CrowdSim(s, config) for s in scenes]
    keys = list(range(len(sims)))
    policy.begin(keys)
    returns = np.zeros(len(sims))
    discount = np.ones(len(sims))
    running = list(keys)
    while running:
        obs = [sims[k].observation() for k in running]
        vel = policy.velocities(obs, running)
        still = []
        for k, v in zip(running, vel):
            sim = sims[k]
            d_prev = float(np.linalg.norm(sim.robot[:2] - sim.scene.goal))
            res = sim.step(*track_holonomic_velocity(v, sim.robot, config.dt, config.limits))
            d_now = float(np.linalg.norm(sim.robot[:2] - sim.scene.goal))
            returns[k] += discount[k] * reward(res, config.dt, d_prev - d_now)
            discount[k] *= gamma
            if res.done:
                policy.end(k)
            else:
                still.append(k)
        running = still
    outcomes = [s.outcome for s in sims]
    ttg = [s.time for s in sims if s.outcome is Outcome.SUCCESS]
    n = max(1, len(sims))
    return {"val_sr": sum(o is Outcome.SUCCESS for o in outcomes) / n,
            "val_cr": sum(o.is_collision for o in outcomes) / n,
            "val_tr": sum(o is Outcome.TIMEOUT for o in outcomes) / n,
            "val_ttg": float(np.mean(ttg)) if ttg else float("nan"),
            "val_return": float(np.mean(returns))}

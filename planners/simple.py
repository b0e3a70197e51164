"""Reference planners with no social reasoning: useful as sanity baselines and in tests."""

from __future__ import annotations

import math

import numpy as np

from envs.geometry import wrap_angle
from envs.types import Observation
from planners.base import Planner, PlannerMetadata, SceneInfo


class StraightToGoal(Planner):
    """Turn toward the goal and drive at ``speed``, ignoring pedestrians and the map.

    The turn rate is proportional to the heading error (``gain`` per second), and the
    speed is scaled by ``max(cos(error), 0)`` so the robot turns on the spot first.
    Stateless, so episodes can run in lockstep.
    """

    metadata = PlannerMetadata(name="straight", kinematics="unicycle")
    supports_batch = True
    supports_refill = True  # stateless

    def __init__(self, speed: float = 1.0, gain: float = 4.0):
        if not (0.0 < float(speed) <= 10.0):
            raise ValueError(f"speed must be in (0, 10], got {speed!r}")
        if not float(gain) > 0.0:
            raise ValueError(f"gain must be positive, got {gain!r}")
        self.speed = float(speed)
        self.gain = float(gain)

    def reset(self, scene_info: SceneInfo) -> None:
        self.limits = scene_info.limits

    def act(self, obs: Observation) -> tuple[float, float]:
        to_goal = obs.goal - obs.position
        err = float(wrap_angle(math.atan2(to_goal[1], to_goal[0]) - obs.heading))
        omega = float(np.clip(self.gain * err, -math.pi, math.pi))
        v = self.speed * max(math.cos(err), 0.0)
        return min(v, float(np.linalg.norm(to_goal)) / 0.25 + 1e-3), omega

    def reset_batch(self, scene_infos) -> None:
        self.reset(scene_infos[0])

    def act_batch(self, observations, episode_ids):
        return [self.act(o) for o in observations]

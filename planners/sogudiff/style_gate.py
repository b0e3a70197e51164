"""The style gate: where no style can change the expert's plan, sample with the neutral style.

Every social term of the expert objective (prox, rear, side, ttc, cut, group; Sec. IV-A, Table I of
the cost terms) only sees pedestrians that come within the Hall social distance ``D_soc`` = 3.66 m
of the robot's path during the look-ahead ``T_look = D_soc / v_walk`` = 2.73 s (the plan and its
coasting tail), with the pedestrians at constant velocity. A path that starts at the robot's
position ``p_r`` is at most ``v_max t`` from it at time ``t``, so when every pedestrian j keeps

    min_{0 <= t <= T_look}  |p_j + v_j t - p_r| - v_max t  >=  D_soc,

every social term of every plan is zero and the expert's plan for any style is its neutral plan:
the style label carries no information in that step. The network, however, learns each style
token's average effect (for the pass axis a lateral bias in the robot's frame) and keeps applying
it after the pedestrians that justified it have gone, e.g. turning on the spot beside the goal.
With the gate on (``SoGuDiffPlanner(style_gate=True)``; off by default, the paper's planner) such a
step is sampled with the neutral style.

``f(t) = |r + u t| - v t`` is convex in t, and it is evaluated on the expert's own time grid
(``PLAN_DT`` = 0.05 s steps up to ``T_look``), so the test is exact on that grid.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from envs.types import Observation
from planners.sogudiff.conditioning import PLAN_DT
from planners.sogudiff.expert.constants import D_SOC, T_LOOK


def social_window_times(look_ahead: float = T_LOOK, dt: float = PLAN_DT) -> np.ndarray:
    """The grid ``0, dt, 2 dt, ..`` up to ``look_ahead`` [s] on which the window is tested."""
    return np.arange(int(np.floor(look_ahead / dt + 1e-9)) + 1) * dt


def in_social_window(observations: Sequence[Observation], v_max: float, radius: float = D_SOC,
                     look_ahead: float = T_LOOK) -> np.ndarray:
    """``[B]`` bool: True where some pedestrian may come within ``radius`` of a path the robot can drive
    within ``look_ahead`` (module docstring); False where no style can change the expert's plan."""
    if not (np.isfinite(v_max) and v_max >= 0):
        raise ValueError(f"v_max = {v_max!r}; allowed: a finite speed >= 0 [m/s]")
    t = social_window_times(look_ahead)
    out = np.zeros(len(observations), dtype=bool)
    for b, obs in enumerate(observations):
        peds = np.asarray(obs.pedestrians)[np.asarray(obs.pedestrian_mask, dtype=bool)]
        if not len(peds):
            continue
        rel = peds[None, :, :2] - obs.position[None, None, :] + t[:, None, None] * peds[None, :, 2:]  # [T, P, 2]
        reach = np.linalg.norm(rel, axis=2) - v_max * t[:, None]
        out[b] = bool(np.min(reach) < radius)
    return out

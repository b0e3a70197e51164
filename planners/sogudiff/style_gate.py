"""The style gate: where an axis cannot change the expert's plan, sample that axis at neutral.

The expert objective's social terms (paper Sec. IV-D and Table V, :mod:`planners.sogudiff.expert.cost`)
see pedestrians over the look-ahead ``T_look = D_soc / v_walk`` = 2.73 s (the plan and its coasting
tail), with the pedestrians at constant velocity. Several of them only see pedestrians near the robot's
path:

* prox and rear (the prox axis): a zone of radius ``D_prox(s) <= D_soc`` = 3.66 m around each pedestrian;
* side (the pass axis): pedestrians closer than ``D_soc``;
* group (the group axis): the robot within ``D_grp(s) <= D_soc`` of the segment between two members, who
  start less than ``D_soc`` apart and drift apart by at most ``dv_max T_look`` = 1.83 m, so the robot is
  then within ``R_GROUP = sqrt(D_soc^2 + ((D_soc + dv_max T_look) / 2)^2)`` = 4.58 m of the nearer member.

A path that starts at the robot's position ``p_r`` is at most ``v_max t`` from it at time ``t``, so when
every pedestrian j keeps

    min_{0 <= t <= T_look}  |p_j + v_j t - p_r| - v_max t  >=  R

(the *window distance* of the step is at least R), those terms are zero for every plan, and the axis'
label cannot change the expert's plan. The network, however, learns each style token's average effect
(for the pass axis a lateral bias in the robot's frame) and keeps applying it after the pedestrians that
justified it have gone, e.g. turning on the spot beside the goal. With the gate on
(``SoGuDiffPlanner(style_gate=True)``; off by default, the paper's planner) such an axis is sampled at 0.
The yield axis is never gated: its terms (ttc, cut) see any pedestrian on a collision course, at any
distance.

``f(t) = |r + u t| - v t`` is convex in t; it is evaluated on the plan's 0.05 s grid (``PLAN_DT``) from
0 to the last step within ``T_look`` (2.70 s; the expert's own grid runs from 0.05 s to 2.75 s).
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from envs.types import Observation
from planners.base import STYLE_AXES
from planners.sogudiff.conditioning import PLAN_DT
from planners.sogudiff.expert.constants import D_SOC, DV_MAX, T_LOOK

R_GROUP = math.hypot(D_SOC, (D_SOC + DV_MAX * T_LOOK) / 2.0)  #: 4.58 m (module docstring)
#: the window radius of each gated axis [m]; the yield axis is not gated
GATE_RADIUS = {"prox": D_SOC, "pass": D_SOC, "group": R_GROUP}


def social_window_times(look_ahead: float = T_LOOK, dt: float = PLAN_DT) -> np.ndarray:
    """The grid ``0, dt, 2 dt, ..`` up to ``look_ahead`` [s] on which the window is tested."""
    return np.arange(int(np.floor(look_ahead / dt + 1e-9)) + 1) * dt


def window_distance(observations: Sequence[Observation], v_max: float, look_ahead: float = T_LOOK) -> np.ndarray:
    """``[B]``: ``min_{t, j} |p_j + v_j t - p_r| - v_max t`` over the look-ahead (module docstring); inf without
    pedestrians."""
    if not (np.isfinite(v_max) and v_max >= 0):
        raise ValueError(f"v_max = {v_max!r}; allowed: a finite speed >= 0 [m/s]")
    t = social_window_times(look_ahead)
    out = np.full(len(observations), np.inf)
    for b, obs in enumerate(observations):
        peds = np.asarray(obs.pedestrians)[np.asarray(obs.pedestrian_mask, dtype=bool)]
        if len(peds):
            rel = peds[None, :, :2] - obs.position[None, None, :] + t[:, None, None] * peds[None, :, 2:]  # [T, P, 2]
            out[b] = float(np.min(np.linalg.norm(rel, axis=2) - v_max * t[:, None]))
    return out


def gate_style(style: np.ndarray, observations: Sequence[Observation], v_max: float) -> np.ndarray:
    """``style [B, 4]`` with each gated axis set to 0 in the steps whose window distance is at least the
    axis' radius (:data:`GATE_RADIUS`)."""
    out = np.array(style, copy=True)
    dist = window_distance(observations, v_max)
    for axis, radius in GATE_RADIUS.items():
        out[dist >= radius, STYLE_AXES.index(axis)] = 0.0
    return out

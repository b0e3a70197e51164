"""SoGuDiff candidate selector (paper Sec. IV-B, last paragraph).

The deployed selector does not use the social cost: each de-normalised candidate
tau (ego frame, metres, ``[T, 2]`` with T = 32 waypoints at 0.05 s) gets the reward

    R = -10 (C_dyn + C_static) - 1 smooth - 0.5 effort + 5 goal

* ``C_dyn = sum_{j,t} relu(r - ||tau_t - (p_j + v_j t dt)||)^2`` over the humans
  predicted at constant velocity, t = k dt for k = 0..T-1, r = 0.5 * 1.3 = 0.65 m;
* ``C_static``: the same sum over the 20 nearest occupied map cells within 5 m of the
  robot (static);
* ``smooth = mean_t (||tau_{t+1} - 2 tau_t + tau_{t-1}||^2)^1.5``;
* ``effort = mean_t (dx_t^2 + 3 dy_t^2)`` over the per-step displacements (ego frame);
* ``goal = (d_0 - d_{T-1}) + 0.5 mean_t (d_t - d_{t+1})``, d_t = ||tau_t - goal||.

The choice is the argmax of R among the safe candidates (C_dyn = C_static = 0), or
over all candidates if none is safe; ties go to the lowest index.
Everything is vectorised over candidates and over a batch of episodes
(:func:`select_batch`, padded pedestrians/cells with masks).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from envs.validation import check_fields
from planners.sogudiff.conditioning import PLAN_DT

__all__ = ["SelectorConfig", "candidate_terms", "select", "select_batch"]


@dataclass(frozen=True)
class SelectorConfig:
    """Constants of the candidate reward."""

    safety_radius: float = 0.65  # safety_radius 0.5 x 1.3
    dt: float = PLAN_DT
    w_collision: float = 10.0
    w_smooth: float = 1.0
    w_effort: float = 0.5
    w_goal: float = 5.0
    effort_lateral: float = 3.0
    goal_mean_weight: float = 0.5
    num_static: int = 20
    static_range: float = 5.0

    def __post_init__(self):
        check_fields(self, ("safety_radius", "dt", "static_range"))
        for name in ("w_collision", "w_smooth", "w_effort", "w_goal", "effort_lateral", "goal_mean_weight"):
            val = getattr(self, name)
            if not np.isfinite(val) or val < 0:
                raise ValueError(f"SelectorConfig.{name} must be finite and >= 0, got {val!r}")
        if isinstance(self.num_static, bool) or int(self.num_static) != self.num_static or self.num_static < 0:
            raise ValueError(f"SelectorConfig.num_static must be an integer >= 0, got {self.num_static!r}")


def _check(arr, name, ndim, last):
    a = np.asarray(arr, dtype=np.float64)
    if a.ndim != ndim or (last is not None and a.shape[-1] != last):
        raise ValueError(f"{name}: expected a {ndim}-d array with last dimension {last}, got shape {list(a.shape)}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: non-finite value at index {np.argwhere(~np.isfinite(a))[0].tolist()}")
    return a


def _nearest_cells(cells, mask, k, max_range):
    """Mask [B, K] keeping the k nearest valid cells within max_range of the origin."""
    d = np.hypot(cells[..., 0], cells[..., 1])
    valid = mask & (d <= max_range)
    if cells.shape[1] <= k:
        return valid
    d = np.where(valid, d, np.inf)
    order = np.argsort(d, axis=1, kind="stable")
    rank = np.empty_like(order)
    np.put_along_axis(rank, order, np.arange(cells.shape[1])[None, :].repeat(cells.shape[0], 0), axis=1)
    return valid & (rank < k)


def candidate_terms(candidates, goals, pedestrians, ped_mask, static_cells, static_mask,
                    config: SelectorConfig = SelectorConfig()):
    """The reward terms for a batch: dict of ``[B, N]`` arrays (c_dyn, c_static, smooth, effort, goal, reward).

    ``candidates [B, N, T, 2]``, ``goals [B, 2]``, ``pedestrians [B, M, 4]`` with
    ``ped_mask [B, M]``, ``static_cells [B, K, 2]`` with ``static_mask [B, K]``.
    """
    cfg = config
    c = candidates
    B, N, T, _ = c.shape
    r = cfg.safety_radius
    t = np.arange(T) * cfg.dt
    # humans at constant velocity: [B, M, T, 2]
    c_dyn = np.zeros((B, N))
    if pedestrians.shape[1]:
        ped_t = pedestrians[:, :, None, :2] + t[None, None, :, None] * pedestrians[:, :, None, 2:]
        diff = c[:, :, None, :, :] - ped_t[:, None, :, :, :]  # [B, N, M, T, 2]
        pen = np.maximum(r - np.sqrt(np.sum(diff * diff, axis=-1)), 0.0) ** 2
        c_dyn = np.sum(pen * ped_mask[:, None, :, None], axis=(2, 3))
    c_static = np.zeros((B, N))
    if static_cells.shape[1]:
        keep = _nearest_cells(static_cells, static_mask, cfg.num_static, cfg.static_range)
        diff = c[:, :, None, :, :] - static_cells[:, None, :, None, :]  # [B, N, K, T, 2]
        pen = np.maximum(r - np.sqrt(np.sum(diff * diff, axis=-1)), 0.0) ** 2
        c_static = np.sum(pen * keep[:, None, :, None], axis=(2, 3))
    d1 = np.diff(c, axis=2)  # [B, N, T-1, 2]
    d2 = np.diff(c, n=2, axis=2)  # [B, N, T-2, 2]
    smooth = np.mean(np.sum(d2 * d2, axis=-1) ** 1.5, axis=2) if T > 2 else np.zeros((B, N))
    effort = np.mean(d1[..., 0] ** 2 + cfg.effort_lateral * d1[..., 1] ** 2, axis=2)
    dg = np.hypot(c[..., 0] - goals[:, None, None, 0], c[..., 1] - goals[:, None, None, 1])  # [B, N, T]
    goal = (dg[..., 0] - dg[..., -1]) + cfg.goal_mean_weight * np.mean(dg[..., :-1] - dg[..., 1:], axis=2)
    reward = (-cfg.w_collision * (c_dyn + c_static) - cfg.w_smooth * smooth - cfg.w_effort * effort
              + cfg.w_goal * goal)
    return {"c_dyn": c_dyn, "c_static": c_static, "smooth": smooth, "effort": effort, "goal": goal,
            "reward": reward}


def select_batch(candidates, goals, pedestrians, ped_mask, static_cells, static_mask,
                 config: SelectorConfig = SelectorConfig()):
    """Batched selector: ``(index [B], rewards [B, N], safe [B, N])`` (see the module docstring)."""
    c = _check(candidates, "candidates", 4, 2)
    if c.shape[1] == 0 or c.shape[2] < 2:
        raise ValueError(f"candidates: need N >= 1 candidates of T >= 2 waypoints, got shape {list(c.shape)}")
    B = c.shape[0]
    g = _check(goals, "goals", 2, 2)
    peds = _check(pedestrians, "pedestrians", 3, 4)
    cells = _check(static_cells, "static_cells", 3, 2)
    pm = np.asarray(ped_mask, dtype=bool)
    sm = np.asarray(static_mask, dtype=bool)
    for name, arr, want in (("goals", g, (B, 2)), ("pedestrians", peds, (B, peds.shape[1], 4)),
                            ("ped_mask", pm, peds.shape[:2]), ("static_cells", cells, (B, cells.shape[1], 2)),
                            ("static_mask", sm, cells.shape[:2])):
        if arr.shape != tuple(want):
            raise ValueError(f"{name}: expected shape {list(want)}, got {list(arr.shape)}")
    terms = candidate_terms(c, g, peds, pm, cells, sm, config)
    reward = terms["reward"]
    safe = (terms["c_dyn"] == 0.0) & (terms["c_static"] == 0.0)
    any_safe = safe.any(axis=1)
    masked = np.where(safe, reward, -np.inf)
    index = np.where(any_safe, np.argmax(masked, axis=1), np.argmax(reward, axis=1))
    return index.astype(np.int64), reward, safe


def select(candidates, goal_ego, pedestrians_ego=None, static_cells=None, config: SelectorConfig = SelectorConfig()):
    """Pick the candidate to project: ``(index, rewards [N], safe [N])``.

    ``candidates [N, T, 2]`` (ego frame, metres), ``goal_ego [2]``, ``pedestrians_ego [M, 4]``
    (x, y, vx, vy; M may be 0 or None), ``static_cells [K, 2]`` occupied-cell centres
    (e.g. :func:`planners.sogudiff.projection.ocp.nearest_static_cells`; the 20 nearest within
    5 m are used).
    """
    c = _check(candidates, "candidates", 3, 2)
    peds = np.zeros((0, 4)) if pedestrians_ego is None or np.size(pedestrians_ego) == 0 else \
        _check(pedestrians_ego, "pedestrians_ego", 2, 4)
    cells = np.zeros((0, 2)) if static_cells is None or np.size(static_cells) == 0 else \
        _check(static_cells, "static_cells", 2, 2)
    g = _check(goal_ego, "goal_ego", 1, 2)
    idx, rew, safe = select_batch(c[None], g[None], peds[None], np.ones((1, peds.shape[0]), bool), cells[None],
                                  np.ones((1, cells.shape[0]), bool), config)
    return int(idx[0]), rew[0], safe[0]

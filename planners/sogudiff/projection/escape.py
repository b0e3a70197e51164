"""Escape fallback after a rejected projection (an extension, off by default; not in the paper).

The paper's rule (Sec. IV-C) answers a rejected projection with the controlled stop.  A
robot that stands in the path of a pedestrian who does not see it (our pedestrians ignore the
robot, as in CrowdNav) is then walked into: that is how most collisions of the style tables happen
(a group walking abreast at the robot, README "Table II on the whole geometric suite").  With
``SoGuDiffPlanner(escape_headings=H)`` such a step, where standing would not keep the clearance
(:func:`stop_rollout` comes closer than the 0.65 m clearance of the projection to a predicted obstacle), projects
``H`` escape references through the same OCP of eq. (3): straight lines from the robot at the
ego-frame headings of :func:`fan_headings`, accelerating from the carried-over speed at the largest
acceleration (:func:`escape_references`).  :func:`choose_escape` then keeps the plan with the largest
predicted separation (:func:`min_separation`, the constant-velocity obstacle tracks of the projection): an
accepted escape if there is one, otherwise the least-penetrating solution where it keeps a margin more
separation than the controlled stop would; if neither, the controlled stop.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Optional, Sequence

import numpy as np

from planners.sogudiff.projection.ocp import FeasibilityProjection, ProjectionConfig, ProjectionResult, obstacle_tracks
from planners.sogudiff.projection.qp import rk4_rollout

# a non-accepted escape is followed only if it keeps at least this much (m) more separation than stopping
ESCAPE_MARGIN = 0.05


def fan_headings(n: int) -> np.ndarray:
    """``n`` ego-frame headings (rad) evenly spaced over the circle, straight ahead first, then
    alternating left / right by increasing angle: 2 pi j / n wrapped to (-pi, pi]."""
    if isinstance(n, bool) or int(n) != n or n < 1:
        raise ValueError(f"fan_headings: n must be an integer >= 1, got {n!r}")
    n = int(n)
    psi = np.array([2 * math.pi * j / n for j in range(n)])
    psi = (psi + math.pi) % (2 * math.pi) - math.pi
    psi[np.isclose(psi, -math.pi)] = math.pi
    return psi[np.argsort(np.abs(psi) - 1e-9 * np.sign(psi), kind="stable")]


def escape_references(v0: float, headings: Sequence[float], config: ProjectionConfig = ProjectionConfig()
                      ) -> np.ndarray:
    """References ``[H, N+1, 2]`` (ego frame): from the origin along each heading psi, with arc length
    s(t) = v0 t + a t^2 / 2 up to v_max, then v_max t (a = accel_max; v0 clipped to [0, v_max])."""
    if not np.isfinite(v0):
        raise ValueError(f"escape_references: v0 must be finite, got {v0!r}")
    psi = np.asarray(headings, dtype=np.float64).reshape(-1)
    if not np.all(np.isfinite(psi)):
        raise ValueError("escape_references: headings must be finite")
    cfg = config
    v0 = min(max(float(v0), 0.0), cfg.v_max)
    t = np.arange(cfg.num_nodes) * cfg.dt
    t_full = (cfg.v_max - v0) / cfg.accel_max
    s_full = v0 * t_full + 0.5 * cfg.accel_max * t_full ** 2
    s = np.where(t < t_full, v0 * t + 0.5 * cfg.accel_max * t ** 2, s_full + cfg.v_max * (t - t_full))
    return s[None, :, None] * np.stack([np.cos(psi), np.sin(psi)], axis=1)[:, None, :]


def min_separation(states: np.ndarray, pedestrians_ego, static_cells_ego,
                   config: ProjectionConfig = ProjectionConfig()) -> float:
    """Smallest centre distance (m) between the robot positions of ``states [N+1, >= 2]`` at nodes
    1..N and the projection's obstacle slots (the nearest pedestrians at constant velocity, the nearest
    static cells) at the same times; ``inf`` without obstacles."""
    return _separation(states, _used_tracks(pedestrians_ego, static_cells_ego, config), config)


def _used_tracks(pedestrians_ego, static_cells_ego, config: ProjectionConfig) -> np.ndarray:
    """The occupied obstacle slots' centres ``[N+1, S', 2]`` of :func:`obstacle_tracks`."""
    obs, rad = obstacle_tracks(pedestrians_ego, static_cells_ego, config)
    return obs[:, rad > 0]


def _separation(states: np.ndarray, tracks: np.ndarray, config: ProjectionConfig) -> float:
    if tracks.shape[1] == 0:
        return math.inf
    X = np.asarray(states, dtype=np.float64)
    if X.ndim != 2 or X.shape[0] != config.num_nodes or X.shape[1] < 2:
        raise ValueError(f"min_separation: states must have shape [{config.num_nodes}, >= 2], got {X.shape}")
    d = np.hypot(X[1:, None, 0] - tracks[1:, :, 0], X[1:, None, 1] - tracks[1:, :, 1])
    return float(d.min())


def stop_rollout(v0: float, w0: float, config: ProjectionConfig = ProjectionConfig()) -> np.ndarray:
    """States ``[N+1, 5]`` of braking from (v0, w0) at the largest deceleration and yaw deceleration
    until standstill, then standing (the controlled stop continued over the horizon)."""
    if not (np.isfinite(v0) and np.isfinite(w0)):
        raise ValueError(f"stop_rollout: v0 and w0 must be finite, got {v0!r}, {w0!r}")
    cfg = config
    U = np.zeros((cfg.horizon_intervals, 2))
    v, w = float(v0), float(w0)
    for k in range(cfg.horizon_intervals):
        a = -math.copysign(min(cfg.accel_max, abs(v) / cfg.dt), v) if v else 0.0
        al = -math.copysign(min(cfg.alpha_max, abs(w) / cfg.dt), w) if w else 0.0
        U[k] = a, al
        v += a * cfg.dt
        w += al * cfg.dt
    return rk4_rollout(np.array([0.0, 0.0, 0.0, v0, w0]), U, cfg.dt, cfg.rk4_steps)


def choose_escape(projection: FeasibilityProjection, rejected: Optional[ProjectionResult], v0: float, w0: float,
                  pedestrians_ego, static_cells_ego, num_headings: int) -> Optional[ProjectionResult]:
    """The escape plan to follow after ``rejected``, or None for the controlled stop (module docstring).

    None at once where the controlled stop keeps the clearance (standing is then safe).  Contenders: the
    projections of the ``num_headings`` escape references and ``rejected`` itself,
    those whose solver succeeded with finite states.  An accepted contender with the largest
    :func:`min_separation` wins; failing that, the largest-separation contender if it beats the
    controlled stop's separation by :data:`ESCAPE_MARGIN`, returned marked accepted (reason
    ``"escape"``) so that its action is extracted.
    """
    cfg = projection.config
    tracks = _used_tracks(pedestrians_ego, static_cells_ego, cfg)  # shared by every contender below
    stop_sep = _separation(stop_rollout(v0, w0, cfg), tracks, cfg)
    if stop_sep >= cfg.clearance:
        return None
    contenders = [] if rejected is None else [rejected]
    for ref in escape_references(v0, fan_headings(num_headings), cfg):
        contenders.append(projection.solve(ref, v0, w0, pedestrians_ego, static_cells_ego))
    usable = [r for r in contenders
              if not r.reason.startswith("solver_status") and r.reason != "non_finite"]
    if not usable:
        return None
    sep = [_separation(r.states, tracks, cfg) for r in usable]
    accepted = [i for i, r in enumerate(usable) if r.accepted]
    if accepted:
        return usable[max(accepted, key=lambda i: sep[i])]
    best = int(np.argmax(sep))
    if sep[best] < stop_sep + ESCAPE_MARGIN:
        return None
    return dataclasses.replace(usable[best], accepted=True, reason="escape")

"""Episode metrics and their aggregation.

Every metric is a pure function of an :class:`envs.types.EpisodeLog`.  A log has
states at indices t = 0..T: ``robot_states[t] = (x, y, theta, v, omega)`` and the
pedestrian arrays hold the state at time ``t * dt``; index t < T is the state
recorded *before* the t-th action is applied, index T is the final state.

* Social metrics (MeanD, PSI, PSB, TCR, PCR, GSR) use the T pre-action states
  t = 0..T-1, as the original ("one state per 0.25 s step, each recorded before
  the action is applied").  A log with T = 0 has no such state: they are NaN.
* Path length sums the displacements over all T + 1 states; time to goal is
  ``global_time = T * dt``.  Both are NaN unless the episode succeeded.
* The robot velocity at t is ``v_t * (cos theta_t, sin theta_t)``; a pedestrian's
  velocity at t is ``ped_velocities[t]``.
* A pedestrian that is not in the scene at t (``EpisodeLog.ped_active[t, j]``
  False: a recorded pedestrian before it enters or after it leaves) does not exist
  for the metrics at that step: it is no one's nearest pedestrian (MeanD averages
  over the steps with someone in the scene), intrudes nowhere, has no TTC or
  corridor, has its PSB closest approach among the steps it is in the scene, and a
  pair is a GSR group when together on more than half of the steps where both are
  in the scene.  Without the mask (``None``) everyone is always present.

Hall's proxemic thresholds (from feet): intimate 1.5 ft = 0.4572 m,
personal 4 ft = 1.2192 m, social 12 ft = 3.6576 m.

:func:`aggregate` turns one row of :func:`episode_metrics` per episode into
per-group means with 95 % percentile bootstrap confidence intervals over scenes
("scene-resampled percentile bootstrap, 10,000 resamples").
"""

from __future__ import annotations

import math
import warnings
import zlib
from typing import Iterable, Sequence

import numpy as np
import pandas as pd

from envs.types import EpisodeLog, Outcome

# --- constants ------------------------------------------------
HALL_INTIMATE = 0.4572  #: D_int = 1.5 ft [m]
HALL_PERSONAL = 1.2192  #: D_per = 4 ft [m]
HALL_SOCIAL = 3.6576  #: D_soc = 12 ft [m]

PSB_MIN_SPEED = 0.1  #: robot and human must both move faster than this [m/s] (PSB)
PSB_MAX_ANGLE = math.radians(30.0)  #: |cos| >= cos 30 deg between the velocity directions (PSB)
TTC_THRESHOLD = 1.5  #: a time to D_int contact below this is a TTC infraction [s] (TCR)
CUTOFF_HORIZON = 1.5  #: length of a pedestrian's forward corridor, in seconds of its own motion (PCR)
CUTOFF_MIN_SPEED = 1e-3  #: only pedestrians faster than this have a corridor [m/s] (PCR)
GROUP_MAX_SPEED_DIFF = 0.67  #: co-motion gate ||v_i - v_j|| <= 0.67 m/s (GSR; = 1.34 / 2)
GROUP_MIN_TOGETHER = 0.5  #: a pair is a group if together on more than this fraction of steps (GSR)
GOAL_NEAR = 1.0  #: a robot this close to its goal [m] ... (goal circling)
GOAL_LINGER = 4.0  #: ... whose episode goes on for longer than this [s] has circled or lingered there

#: Keys of :func:`episode_metrics`, in order.
METRIC_COLUMNS = [
    "success", "timeout", "collision", "collision_agent", "collision_map", "error",
    "ttg", "pl", "mean_d", "psi", "psb", "tcr", "pcr", "gsr",
    "latency_median_ms", "latency_p95_ms", "num_steps",
]

#: Per-episode diagnostics written beside :data:`METRIC_COLUMNS`; optional in a results file (rows stored before a
#: diagnostic existed lack it, and aggregate to NaN).
DIAGNOSTIC_COLUMNS = ["goal_circling"]

#: Aggregated metric -> (episode column, scale, only over successful episodes).
AGGREGATE_METRICS = {
    "sr": ("success", 100.0, False),
    "tr": ("timeout", 100.0, False),
    "cr": ("collision", 100.0, False),
    "er": ("error", 100.0, False),
    "cr_agent": ("collision_agent", 100.0, False),
    "cr_map": ("collision_map", 100.0, False),
    "ttg": ("ttg", 1.0, True),
    "pl": ("pl", 1.0, True),
    "mean_d": ("mean_d", 1.0, False),
    "psi": ("psi", 100.0, False),
    "psb": ("psb", 1.0, False),
    "tcr": ("tcr", 100.0, False),
    "pcr": ("pcr", 100.0, False),
    "gsr": ("gsr", 100.0, False),
    "latency_median_ms": ("latency_median_ms", 1.0, False),
    "latency_p95_ms": ("latency_p95_ms", 1.0, False),
    "num_steps": ("num_steps", 1.0, False),
    "circ": ("goal_circling", 100.0, False),
}
#: Outcome rates: over every episode, errors included (SR + TR + CR + ER = 100 %).
OUTCOME_METRICS = ("sr", "tr", "cr", "er", "cr_agent", "cr_map")
#: Social metrics for which :func:`aggregate` counts the scenes where they are nonzero.
SOCIAL_METRICS = ("psi", "psb", "tcr", "pcr", "gsr")


# --- log access ----------------------------------------------------------------------------
def _check_log(log: EpisodeLog) -> int:
    """Validate the array shapes and values of ``log`` and return T (the number of steps).

    States and actions must be finite: a NaN or inf would make the NumPy
    definitions return NaN but the compiled pass of :func:`episode_metrics` skip
    the sample (``d < dmin`` is false for NaN), so a corrupt log is refused here,
    before any metric, naming the array and the first bad index.  Non-finite
    ``planner_latency`` entries are allowed (:func:`planner_latency` ignores them).
    """
    if not isinstance(log, EpisodeLog):
        raise ValueError(f"expected an envs.types.EpisodeLog, got {type(log).__name__}")
    if not (np.isfinite(log.dt) and log.dt > 0):
        raise ValueError(f"EpisodeLog.dt must be positive and finite, got {log.dt!r}")
    actions = np.asarray(log.actions)
    if actions.ndim != 2:
        raise ValueError(f"EpisodeLog.actions: expected shape (T, 2), got {actions.shape}")
    T = actions.shape[0]
    rs = np.asarray(log.robot_states)
    if rs.ndim != 2 or rs.shape != (T + 1, 5):
        raise ValueError(f"EpisodeLog.robot_states: expected shape ({T + 1}, 5) for T = {T} actions, got {rs.shape}")
    pp = np.asarray(log.ped_positions)
    if pp.ndim != 3 or pp.shape[0] != T + 1 or pp.shape[2] != 2:
        raise ValueError(f"EpisodeLog.ped_positions: expected shape ({T + 1}, N, 2), got {pp.shape}")
    pv = np.asarray(log.ped_velocities)
    if pv.shape != pp.shape:
        raise ValueError(f"EpisodeLog.ped_velocities: expected shape {pp.shape} (as ped_positions), got {pv.shape}")
    _check_finite((("robot_states", rs), ("ped_positions", pp), ("ped_velocities", pv), ("actions", actions)))
    try:
        Outcome(log.outcome)
    except ValueError:
        raise ValueError(f"EpisodeLog.outcome = {log.outcome!r} is not one of "
                         f"{[o.value for o in Outcome]}") from None
    return T


def _check_finite(arrays) -> None:
    """Raise ValueError naming ``EpisodeLog.<name>`` and the first non-finite entry of the first bad array of
    ``arrays`` ((name, array) pairs), if there is one."""
    from bench.metrics_kernel import first_non_finite

    floats = []
    for name, arr in arrays:
        try:
            floats.append(np.asarray(arr, dtype=np.float64))
        except (TypeError, ValueError):
            raise ValueError(f"EpisodeLog.{name}: expected a numeric array, got dtype {arr.dtype}") from None
    bad = first_non_finite(*floats)
    if bad >= 0:
        name, arr = arrays[bad][0], floats[bad]
        idx = tuple(int(i) for i in np.argwhere(~np.isfinite(arr))[0])
        raise ValueError(f"EpisodeLog.{name} has the non-finite value {float(arr[idx])!r} at index {idx}; "
                         f"metrics need finite states and actions (a corrupt log?)")


def _pre_action(log: EpisodeLog):
    """The T pre-action states: robot position (T, 2), robot velocity (T, 2), ped positions and velocities (T, N, 2)."""
    T = _check_log(log)
    rs = np.asarray(log.robot_states, dtype=np.float64)[:T]
    robot_pos = rs[:, :2]
    robot_vel = rs[:, 3:4] * np.stack([np.cos(rs[:, 2]), np.sin(rs[:, 2])], axis=1)
    ped_pos = np.asarray(log.ped_positions, dtype=np.float64)[:T]
    ped_vel = np.asarray(log.ped_velocities, dtype=np.float64)[:T]
    return robot_pos, robot_vel, ped_pos, ped_vel


def _pre_action_active(log: EpisodeLog) -> np.ndarray | None:
    """``ped_active`` over the T pre-action states (T, N), or None when the log has no mask (all present)."""
    if log.ped_active is None:
        return None
    T = _check_log(log)
    active = np.asarray(log.ped_active, dtype=bool)
    if active.shape != np.shape(log.ped_positions)[:2]:
        raise ValueError(f"EpisodeLog.ped_active: expected shape {np.shape(log.ped_positions)[:2]}, got {active.shape}")
    return active[:T]


def _masked(values: np.ndarray, active: np.ndarray | None, fill: float) -> np.ndarray:
    """``values`` (T, N) with ``fill`` where a pedestrian is not in the scene."""
    return values if active is None else np.where(active, values, fill)


def _distances(robot_pos: np.ndarray, ped_pos: np.ndarray) -> np.ndarray:
    """Centre-to-centre robot-pedestrian distances (T, N)."""
    return np.linalg.norm(ped_pos - robot_pos[:, None, :], axis=2)


# --- outcome and efficiency ----------------------------------------------------
def outcome_flags(log: EpisodeLog) -> dict:
    """Outcome indicators: SR/TR/CR count ReachGoal / Timeout / Collision episodes.

    ``collision`` is agent *or* map collision; both parts are also reported.  A log
    whose outcome is still ``running`` is not a finished episode: ValueError.
    """
    _check_log(log)
    outcome = Outcome(log.outcome)
    if outcome is Outcome.RUNNING:
        raise ValueError("EpisodeLog.outcome = 'running': metrics need a finished episode "
                         f"(one of {[o.value for o in Outcome if o is not Outcome.RUNNING]})")
    return {
        "success": outcome is Outcome.SUCCESS,
        "timeout": outcome is Outcome.TIMEOUT,
        "collision": outcome.is_collision,
        "collision_agent": outcome is Outcome.COLLISION,
        "collision_map": outcome is Outcome.COLLISION_MAP,
        "error": outcome is Outcome.ERROR,
    }


def time_to_goal(log: EpisodeLog) -> float:
    """TTG: ``global_time = T * dt`` of a successful episode, NaN otherwise."""
    if not outcome_flags(log)["success"]:
        return float("nan")
    return float(log.num_steps * log.dt)


def path_length(log: EpisodeLog) -> float:
    """PL: sum of the robot's displacements over all T + 1 states of a successful episode, else NaN."""
    if not outcome_flags(log)["success"]:
        return float("nan")
    return _path_length(log)


def _path_length(log: EpisodeLog) -> float:
    step = np.diff(np.asarray(log.robot_states, dtype=np.float64)[:, :2], axis=0)
    return float(np.sum(np.sqrt(step[:, 0] ** 2 + step[:, 1] ** 2)))


# --- social metrics ------------------------------------------------------------
def mean_min_distance(log: EpisodeLog) -> float:
    """MeanD (``mean_min_clearance_m``): mean over t of min_j ||p_r,t - p_j,t||.

    Centre-to-centre, no radius subtracted, pedestrians only.  NaN without
    pedestrians or pre-action states.
    """
    robot_pos, _, ped_pos, _ = _pre_action(log)
    if ped_pos.shape[0] == 0 or ped_pos.shape[1] == 0:
        return float("nan")
    nearest = _masked(_distances(robot_pos, ped_pos), _pre_action_active(log), np.inf).min(axis=1)
    nearest = nearest[np.isfinite(nearest)]  # steps with nobody in the scene have no nearest pedestrian
    return float(np.mean(nearest)) if nearest.size else float("nan")


def personal_space_intrusion(log: EpisodeLog) -> float:
    """PSI: fraction of steps with min_j ||p_r - p_j|| < D_per = 1.2192 m.

    0 without pedestrians; NaN without pre-action states.
    """
    robot_pos, _, ped_pos, _ = _pre_action(log)
    if ped_pos.shape[0] == 0:
        return float("nan")
    if ped_pos.shape[1] == 0:
        return 0.0
    d = _masked(_distances(robot_pos, ped_pos), _pre_action_active(log), np.inf)
    return float(np.mean(d.min(axis=1) < HALL_PERSONAL))


def passing_side_bias(log: EpisodeLog) -> float:
    """PSB: mean passing side over the qualifying pedestrians, NaN if none.

    For pedestrian j, t* = argmin_t d_j,t is its closest approach (first one on
    ties).  It qualifies if d* < D_soc = 3.6576 m, both speeds exceed 0.1 m/s and
    |cos| >= cos 30 deg between the robot's and its velocity directions at t*
    (head-on and overtaking encounters; crossings are skipped).  Its side is
    s_j = sign((p_r - p_j) . l_j) with l_j the pedestrian's unit left normal:
    +1 = the robot was on the pedestrian's left, the right-hand convention for
    head-on (pass on the right) and overtaking (overtake on the left) alike.
    """
    robot_pos, robot_vel, ped_pos, ped_vel = _pre_action(log)
    T, N = ped_pos.shape[:2]
    if T == 0 or N == 0:
        return float("nan")
    d = _masked(_distances(robot_pos, ped_pos), _pre_action_active(log), np.inf)
    t_star = np.argmin(d, axis=0)  # (N,)
    j = np.arange(N)
    d_star = d[t_star, j]
    vh = ped_vel[t_star, j]  # (N, 2)
    vr = robot_vel[t_star]  # (N, 2)
    sh = np.linalg.norm(vh, axis=1)
    sr = np.linalg.norm(vr, axis=1)
    moving = (sh > PSB_MIN_SPEED) & (sr > PSB_MIN_SPEED)
    with np.errstate(invalid="ignore", divide="ignore"):
        cos = np.einsum("ij,ij->i", vr, vh) / (sr * sh)
        left = np.stack([-vh[:, 1], vh[:, 0]], axis=1) / sh[:, None]
    qualifies = (d_star < HALL_SOCIAL) & moving & (np.abs(cos) >= math.cos(PSB_MAX_ANGLE))
    if not qualifies.any():
        return float("nan")
    rel = robot_pos[t_star] - ped_pos[t_star, j]
    side = np.sign(np.einsum("ij,ij->i", rel, left))
    return float(np.mean(side[qualifies]))


def time_to_contact(rel_pos: np.ndarray, rel_vel: np.ndarray, radius: float = HALL_INTIMATE) -> np.ndarray:
    """Time until ||rel_pos + rel_vel * tau|| = radius under constant velocities, for closing pairs.

    ``rel_pos = p_j - p_r``, ``rel_vel = v_j - v_r`` (arrays [..., 2]).  Closing
    means rel_vel . rel_pos < 0.  Returns the smallest non-negative root, 0 for a
    closing pair already within ``radius``, and inf for a receding pair or one
    that never comes within ``radius``.
    """
    b = np.einsum("...i,...i->...", rel_pos, rel_vel)
    a = np.einsum("...i,...i->...", rel_vel, rel_vel)
    c = np.einsum("...i,...i->...", rel_pos, rel_pos) - radius * radius
    closing = b < 0.0  # implies a > 0
    disc = b * b - a * c
    ttc = np.full(b.shape, np.inf)
    hits = closing & (c >= 0.0) & (disc >= 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        roots = (-b - np.sqrt(np.where(hits, disc, 0.0))) / np.where(hits, a, 1.0)
    ttc[hits] = roots[hits]
    ttc[closing & (c < 0.0)] = 0.0
    return ttc


def ttc_infraction_rate(log: EpisodeLog) -> float:
    """TCR: fraction of steps where the minimum TTC over all closing pedestrians is < 1.5 s.

    TTC is the time to a separation of D_int = 0.4572 m under constant current
    velocities (:func:`time_to_contact`).  0 without pedestrians; NaN without
    pre-action states.
    """
    robot_pos, robot_vel, ped_pos, ped_vel = _pre_action(log)
    T, N = ped_pos.shape[:2]
    if T == 0:
        return float("nan")
    if N == 0:
        return 0.0
    ttc = time_to_contact(ped_pos - robot_pos[:, None, :], ped_vel - robot_vel[:, None, :])
    ttc = _masked(ttc, _pre_action_active(log), np.inf)
    return float(np.mean(ttc.min(axis=1) < TTC_THRESHOLD))


def path_cutoff_rate(log: EpisodeLog) -> float:
    """PCR: fraction of steps where the robot is inside some moving pedestrian's forward corridor.

    Pedestrian j (speed > 1e-3 m/s, direction u_j) has the robot in its corridor
    when s_par = (p_r - p_j) . u_j lies in [0, speed * 1.5 s] and the
    perpendicular distance is < D_int = 0.4572 m.  0 without pedestrians; NaN
    without pre-action states.
    """
    robot_pos, _, ped_pos, ped_vel = _pre_action(log)
    T, N = ped_pos.shape[:2]
    if T == 0:
        return float("nan")
    if N == 0:
        return 0.0
    speed = np.linalg.norm(ped_vel, axis=2)  # (T, N)
    moving = speed > CUTOFF_MIN_SPEED
    with np.errstate(invalid="ignore", divide="ignore"):
        u = ped_vel / speed[..., None]
    rel = robot_pos[:, None, :] - ped_pos
    s_par = np.einsum("tni,tni->tn", rel, u)
    perp = np.abs(rel[..., 0] * u[..., 1] - rel[..., 1] * u[..., 0])
    inside = moving & (s_par >= 0.0) & (s_par <= speed * CUTOFF_HORIZON) & (perp < HALL_INTIMATE)
    inside = _masked(inside, _pre_action_active(log), False)
    return float(np.mean(inside.any(axis=1)))


def group_pairs(ped_pos: np.ndarray, ped_vel: np.ndarray, active: np.ndarray | None = None) -> np.ndarray:
    """Pedestrian pairs (i < j) that form a group, as an array (G, 2).

    A pair is "together" at a step when ||p_i - p_j|| < D_soc = 3.6576 m and
    ||v_i - v_j|| <= 0.67 m/s, and a group when together on more than 50 % of
    the steps (with ``active`` (T, N): of the steps where both are in the scene).
    Groups are found from motion, not from ``ped_group_ids``.
    """
    T, N = ped_pos.shape[:2]
    if T == 0 or N < 2:
        return np.zeros((0, 2), dtype=np.int64)
    i, j = np.triu_indices(N, k=1)
    dist = np.linalg.norm(ped_pos[:, i] - ped_pos[:, j], axis=2)
    dvel = np.linalg.norm(ped_vel[:, i] - ped_vel[:, j], axis=2)
    together = (dist < HALL_SOCIAL) & (dvel <= GROUP_MAX_SPEED_DIFF)
    if active is None:
        keep = together.mean(axis=0) > GROUP_MIN_TOGETHER
    else:
        both = (active[:, i] & active[:, j]).sum(axis=0)
        with np.errstate(invalid="ignore", divide="ignore"):
            keep = (both > 0) & ((together & active[:, i] & active[:, j]).sum(axis=0) / both > GROUP_MIN_TOGETHER)
    return np.stack([i[keep], j[keep]], axis=1)


def group_split_rate(log: EpisodeLog) -> float:
    """GSR: fraction of steps where the robot splits some group, NaN if there is no group.

    For a group pair (:func:`group_pairs`) the robot splits it at a step when its
    unclipped projection parameter u onto the segment p_i -> p_j lies in [0, 1]
    and its distance to the segment is < D_per = 1.2192 m.  A pair at the same
    point has no segment and is never split.
    """
    robot_pos, _, ped_pos, ped_vel = _pre_action(log)
    active = _pre_action_active(log)
    pairs = group_pairs(ped_pos, ped_vel, active)
    if len(pairs) == 0:
        return float("nan")
    a = ped_pos[:, pairs[:, 0]]  # (T, G, 2)
    seg = ped_pos[:, pairs[:, 1]] - a
    rel = robot_pos[:, None, :] - a
    length2 = np.einsum("tgi,tgi->tg", seg, seg)
    valid = length2 > 1e-12
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.einsum("tgi,tgi->tg", rel, seg) / np.where(valid, length2, 1.0)
    dist = np.linalg.norm(rel - u[..., None] * seg, axis=2)
    split = valid & (u >= 0.0) & (u <= 1.0) & (dist < HALL_PERSONAL)
    if active is not None:  # a group splits only while both members are in the scene
        split &= active[:, pairs[:, 0]] & active[:, pairs[:, 1]]
    return float(np.mean(split.any(axis=1)))


# --- runtime ---------------------------------------------------------------------------------
def goal_circling(log: EpisodeLog) -> float:
    """Goal circling: 1 when the robot came within ``GOAL_NEAR`` = 1 m of its goal and the episode then went on
    for more than ``GOAL_LINGER`` = 4 s, else 0.

    With t1 = min{t : ||p_t - g|| <= 1 m} over the states t = 0..T, the flag is 1[(T - t1) dt > 4 s].  A robot
    that arrives from 1 m away at walking speed needs well under 4 s; one that keeps a detour or circles the
    goal after the pedestrian that justified it has passed does not arrive in time, whether the episode then
    ends in a late success, a timeout or a collision.
    """
    _check_log(log)
    pos = np.asarray(log.robot_states, dtype=np.float64)[:, :2]
    near = np.flatnonzero(np.hypot(*(pos - np.asarray(log.goal, dtype=np.float64)[None, :]).T) <= GOAL_NEAR)
    return float(near.size > 0 and (log.num_steps - int(near[0])) * log.dt > GOAL_LINGER + 1e-9)


def planner_latency(log: EpisodeLog) -> tuple[float, float]:
    """Median and 95th percentile of the per-step planner latency, in milliseconds.

    Non-finite entries are ignored; (NaN, NaN) when none is left.  Every step of
    the episode counts: dropping warm-up calls (the original drops the first 10
    calls of a process) is the evaluator's job.
    """
    _check_log(log)
    lat = np.asarray(log.planner_latency, dtype=np.float64).reshape(-1) * 1e3
    lat = lat[np.isfinite(lat)]
    if lat.size == 0:
        return float("nan"), float("nan")
    lat.sort()
    return _sorted_percentile(lat, 50.0), _sorted_percentile(lat, 95.0)


def _sorted_percentile(x: np.ndarray, q: float) -> float:
    """``np.percentile(x, q)`` (linear interpolation) of an already sorted, non-empty array."""
    pos = (x.size - 1) * q / 100.0
    lo = int(math.floor(pos))
    hi = min(lo + 1, x.size - 1)
    return float(x[lo] + (x[hi] - x[lo]) * (pos - lo))


def episode_metrics(log: EpisodeLog) -> dict[str, float]:
    """All per-episode metrics as a flat dict with the keys of :data:`METRIC_COLUMNS` and :data:`DIAGNOSTIC_COLUMNS`.

    Same values as calling each metric function on ``log`` (up to summation order):
    the log is validated once and the six social metrics come from one compiled
    pass (:mod:`bench.metrics_kernel`).
    """
    from bench.metrics_kernel import social_metrics, social_metrics_active

    flags = outcome_flags(log)
    robot_pos, robot_vel, ped_pos, ped_vel = (np.ascontiguousarray(a) for a in _pre_action(log))
    args = (HALL_INTIMATE, HALL_PERSONAL, HALL_SOCIAL, PSB_MIN_SPEED, math.cos(PSB_MAX_ANGLE), TTC_THRESHOLD,
            CUTOFF_HORIZON, CUTOFF_MIN_SPEED, GROUP_MAX_SPEED_DIFF, GROUP_MIN_TOGETHER)
    active = _pre_action_active(log)
    if active is None:
        social = social_metrics(robot_pos, robot_vel, ped_pos, ped_vel, *args)
    else:
        social = social_metrics_active(robot_pos, robot_vel, ped_pos, ped_vel, np.ascontiguousarray(active), *args)
    latency_median, latency_p95 = planner_latency(log)
    success = flags["success"]
    out = {k: float(v) for k, v in flags.items()}
    out.update(
        ttg=float(log.num_steps * log.dt) if success else float("nan"),
        pl=_path_length(log) if success else float("nan"),
        **dict(zip(("mean_d", "psi", "psb", "tcr", "pcr", "gsr"), social)),
        latency_median_ms=latency_median, latency_p95_ms=latency_p95, num_steps=float(log.num_steps),
        goal_circling=goal_circling(log))
    return {k: out[k] for k in METRIC_COLUMNS + DIAGNOSTIC_COLUMNS}


# --- aggregation -----------------------------------------------------------------------------
def _key_text(key: tuple) -> str:
    parts = []
    for k in key:
        if isinstance(k, (float, np.floating)):
            parts.append("nan" if np.isnan(k) else repr(float(k)))
        elif isinstance(k, (np.integer,)):
            parts.append(str(int(k)))
        else:
            parts.append(str(k))
    return "|".join(parts)


def bootstrap_ratio_ci(sums: np.ndarray, counts: np.ndarray, n_boot: int, rng: np.random.Generator,
                       level: float = 95.0, chunk: int = 2000) -> tuple[np.ndarray, np.ndarray]:
    """Percentile bootstrap CI of ``sum(sums) / sum(counts)`` resampling the rows (scenes) with replacement.

    ``sums``, ``counts``: (S, M) per-scene sums and numbers of defined values of
    M metrics.  Each resample draws S scenes with replacement; its statistic is
    the pooled mean of the drawn scenes' episodes (NaN when none is defined).
    Vectorised: resample multiplicities (n_boot, S) times the per-scene sums.
    Returns (lo, hi), each (M,).
    """
    S, M = sums.shape
    stats = np.empty((n_boot, M))
    offsets = None
    for start in range(0, n_boot, chunk):
        b = min(chunk, n_boot - start)
        idx = rng.integers(0, S, size=(b, S))
        if offsets is None or offsets.shape[0] != b:
            offsets = (np.arange(b) * S)[:, None]
        weights = np.bincount((idx + offsets).ravel(), minlength=b * S).reshape(b, S).astype(np.float64)
        with np.errstate(invalid="ignore", divide="ignore"):
            stats[start:start + b] = (weights @ sums) / (weights @ counts)
    tail = (100.0 - level) / 2.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN columns
        lo, hi = np.nanpercentile(stats, [tail, 100.0 - tail], axis=0)
    return lo, hi


def aggregate(df: pd.DataFrame, by: Sequence[str], n_boot: int = 10000, seed: int = 0,
              scene_cols: Iterable[str] = ("suite", "index")) -> pd.DataFrame:
    """Per-group means with 95 % scene-bootstrap CIs.

    ``df`` holds one row per episode with the :data:`METRIC_COLUMNS` and the
    ``by`` columns (NaN keys form their own group).  An episode that ended in an
    error (``error`` = 1: the planner raised) is a failed episode: it counts in
    the outcome rates and in ``n_errors``, while its truncated log is left out of
    the other metrics.  Per group:

    * ``sr``/``tr``/``cr``/``er`` (and ``cr_agent``/``cr_map``): percent of all
      episodes that succeeded / timed out / collided / ended in an error, so
      SR + TR + CR + ER = 100;
    * ``ttg``/``pl``: mean over successful episodes;
    * every other metric: NaN-aware mean over the episodes without an error,
      PSI/TCR/PCR/GSR in percent as in the paper (PSB and GSR are NaN where
      undefined);
    * ``<m>_lo``/``<m>_hi``: 95 % percentile bootstrap CI.  A scene is the set of
      rows sharing ``scene_cols`` (each row is its own scene when a column is
      missing); a resample draws the group's scenes with replacement and pools
      their episodes, so one row per scene is the plain row bootstrap.  The
      generator is seeded from ``seed`` and the group key, so a group's CI does not
      depend on which other groups are present;
    * ``n_episodes`` (all rows, errors included), ``n_errors``, ``n_faults``
      (episodes whose planner recovered from an exception of its own: column
      ``faults`` > 0, 0 when the column is missing), ``n_scenes`` and
      ``n_nonzero_<m>``: scenes where social metric m is nonzero in some episode.
    """
    by = list(by)
    if not isinstance(df, pd.DataFrame):
        raise ValueError(f"aggregate: df must be a pandas DataFrame, got {type(df).__name__}")
    missing = [c for c in by if c not in df.columns]
    if missing:
        raise ValueError(f"aggregate: group column(s) {missing} not in the data (columns: {list(df.columns)})")
    missing = [c for c in METRIC_COLUMNS if c not in df.columns]
    if missing:
        raise ValueError(f"aggregate: metric column(s) {missing} missing; expected all of {METRIC_COLUMNS}")
    if int(n_boot) < 1:
        raise ValueError(f"aggregate: n_boot must be >= 1, got {n_boot!r}")
    scene_cols = [c for c in scene_cols]
    if any(c not in df.columns for c in scene_cols):
        scene_cols = []

    names = list(AGGREGATE_METRICS)
    values = np.empty((len(df), len(names)))
    success = df["success"].to_numpy(dtype=np.float64)
    for k, (col, scale, success_only) in enumerate(AGGREGATE_METRICS.values()):
        v = (df[col].to_numpy(dtype=np.float64) if col in df.columns else np.full(len(df), np.nan)) * scale
        if success_only:
            v = np.where(success == 1.0, v, np.nan)
        values[:, k] = v
    is_error = np.nan_to_num(df["error"].to_numpy(dtype=np.float64), nan=0.0) != 0.0
    outcome_idx = [names.index(m) for m in OUTCOME_METRICS]
    rest = np.ones(len(names), dtype=bool)
    rest[outcome_idx] = False
    values[np.ix_(is_error, rest)] = np.nan  # an error's truncated log enters only the outcome rates
    faulty = (np.nan_to_num(pd.to_numeric(df["faults"], errors="coerce").to_numpy(dtype=np.float64), nan=0.0) > 0
              if "faults" in df.columns else np.zeros(len(df), dtype=bool))
    if scene_cols:
        scene_code = pd.MultiIndex.from_frame(df[scene_cols].astype(str)).factorize(sort=True)[0] \
            if len(scene_cols) > 1 else pd.factorize(df[scene_cols[0]].astype(str), sort=True)[0]
    else:
        scene_code = np.arange(len(df))
    scene_code = np.asarray(scene_code)
    social_idx = [names.index(m) for m in SOCIAL_METRICS]

    if by:
        groups = df.groupby(by, dropna=False, sort=True).indices
        items = sorted(groups.items(), key=lambda kv: tuple(_sort_key(x) for x in kv[0]))
    else:
        items = [((), np.arange(len(df)))]

    rows = []
    for key, idx in items:
        key = key if isinstance(key, tuple) else (key,)
        idx = np.asarray(idx)
        row = dict(zip(by, key))
        vals = values[idx]
        codes, scene_of_row = np.unique(scene_code[idx], return_inverse=True)
        S = len(codes)
        defined = np.isfinite(vals)
        sums = np.zeros((S, len(names)))
        counts = np.zeros((S, len(names)))
        np.add.at(sums, scene_of_row, np.where(defined, vals, 0.0))
        np.add.at(counts, scene_of_row, defined.astype(np.float64))
        with np.errstate(invalid="ignore", divide="ignore"):
            mean = sums.sum(axis=0) / counts.sum(axis=0)
        if S > 0:
            rng = np.random.default_rng([int(seed) & 0xFFFFFFFF, zlib.crc32(_key_text(key).encode())])
            lo, hi = bootstrap_ratio_ci(sums, counts, int(n_boot), rng)
        else:
            lo = hi = np.full(len(names), np.nan)
        for k, m in enumerate(names):
            row[m], row[f"{m}_lo"], row[f"{m}_hi"] = float(mean[k]), float(lo[k]), float(hi[k])
        row["n_episodes"] = int(len(idx))
        row["n_errors"] = int(is_error[idx].sum())
        row["n_faults"] = int(faulty[idx].sum())
        row["n_scenes"] = int(S)
        nonzero = np.zeros((S, len(social_idx)), dtype=bool)
        np.logical_or.at(nonzero, scene_of_row, defined[:, social_idx] & (vals[:, social_idx] != 0.0))
        for k, m in enumerate(SOCIAL_METRICS):
            row[f"n_nonzero_{m}"] = int(nonzero[:, k].sum())
        rows.append(row)
    columns = by + [c for m in names for c in (m, f"{m}_lo", f"{m}_hi")] + \
        ["n_episodes", "n_errors", "n_faults", "n_scenes"] + [f"n_nonzero_{m}" for m in SOCIAL_METRICS]
    return pd.DataFrame(rows, columns=columns)


def _sort_key(value):
    """Total order for group keys mixing numbers, strings and NaN (NaN last)."""
    if value is None or (isinstance(value, (float, np.floating)) and np.isnan(value)):
        return (2, 0.0, "")
    if isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool):
        return (0, float(value), "")
    return (1, 0.0, str(value))

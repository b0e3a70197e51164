"""The six social metrics of one episode in one compiled pass (used by :func:`bench.metrics.episode_metrics`).

:mod:`bench.metrics` holds the readable NumPy definitions (MeanD, PSI, PSB, TCR,
PCR, GSR) and their known-answer tests; this kernel
computes the same quantities with the same constants, tie-breaking and NaN rules
(which metric is NaN when there is no pre-action state, no pedestrian, no
qualifying pass or no group) in a single loop over the log, because the
evaluator computes them after every episode and per-call NumPy overhead
dominated for logs of a few dozen steps (`python -m bench.perf overhead`).
``tests/test_metrics.py`` checks that both give identical values on simulated and
hand-built episodes, edge cases included.

Inputs must be finite.  The comparisons here are false for NaN, so a NaN sample
would be skipped (MeanD inf, PSB from the other samples) where the NumPy
definitions propagate it; :func:`bench.metrics._check_log` therefore refuses a
log with a non-finite state before either path runs, and this kernel raises
ValueError on non-finite input of its own, for direct callers.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def first_non_finite(robot_states, ped_positions, ped_velocities, actions):
    """Position (0-3) of the first of the four arrays that holds a NaN or inf, -1 when all are finite.

    The fast path of :func:`bench.metrics._check_log`, which runs on every metric call: one compiled pass
    instead of four NumPy reductions; the caller locates the bad entry with NumPy for its message."""
    for x in robot_states.flat:
        if not math.isfinite(x):
            return 0
    for x in ped_positions.flat:
        if not math.isfinite(x):
            return 1
    for x in ped_velocities.flat:
        if not math.isfinite(x):
            return 2
    for x in actions.flat:
        if not math.isfinite(x):
            return 3
    return -1


@njit(cache=True)
def social_metrics(robot_pos, robot_vel, ped_pos, ped_vel, d_int, d_per, d_soc, psb_min_speed, psb_cos,
                   ttc_threshold, cutoff_horizon, cutoff_min_speed, group_max_dv, group_min_together):
    """(MeanD, PSI, PSB, TCR, PCR, GSR) of the T pre-action states: ``robot_pos``/``robot_vel`` (T, 2),
    ``ped_pos``/``ped_vel`` (T, N, 2), finite float64 (ValueError otherwise), every pedestrian present at
    every step.  Formulas: the docstrings of :mod:`bench.metrics`."""
    active = np.ones((ped_pos.shape[0], ped_pos.shape[1]), np.bool_)
    return social_metrics_active(robot_pos, robot_vel, ped_pos, ped_vel, active, d_int, d_per, d_soc,
                                 psb_min_speed, psb_cos, ttc_threshold, cutoff_horizon, cutoff_min_speed,
                                 group_max_dv, group_min_together)


@njit(cache=True)
def social_metrics_active(robot_pos, robot_vel, ped_pos, ped_vel, active, d_int, d_per, d_soc, psb_min_speed,
                          psb_cos, ttc_threshold, cutoff_horizon, cutoff_min_speed, group_max_dv,
                          group_min_together):
    """:func:`social_metrics` with ``active`` (T, N) bool: pedestrian j exists at step t only where
    ``active[t, j]`` (the rules of :mod:`bench.metrics` for pedestrians that enter and leave)."""
    T = robot_pos.shape[0]
    N = ped_pos.shape[1]
    nan = np.nan
    for t in range(T):
        for k in range(2):
            if not (math.isfinite(robot_pos[t, k]) and math.isfinite(robot_vel[t, k])):
                raise ValueError("social_metrics: non-finite robot position or velocity; the inputs must be finite")
            for j in range(N):
                if not (math.isfinite(ped_pos[t, j, k]) and math.isfinite(ped_vel[t, j, k])):
                    raise ValueError("social_metrics: non-finite pedestrian position or velocity; the inputs must "
                                     "be finite")
    if T == 0:
        return nan, nan, nan, nan, nan, nan
    if N == 0:
        return nan, 0.0, nan, 0.0, 0.0, nan

    # MeanD, PSI, TCR, PCR: one pass over (t, j); PSB needs the per-pedestrian closest approach
    sum_min = 0.0
    n_mean = 0
    n_psi = 0
    n_tcr = 0
    n_pcr = 0
    best_d = np.full(N, np.inf)
    best_t = np.zeros(N, np.int64)
    r2 = d_int * d_int
    for t in range(T):
        rx, ry = robot_pos[t, 0], robot_pos[t, 1]
        vrx, vry = robot_vel[t, 0], robot_vel[t, 1]
        dmin = np.inf
        ttc_min = np.inf
        inside_any = False
        for j in range(N):
            if not active[t, j]:
                continue
            px, py = ped_pos[t, j, 0], ped_pos[t, j, 1]
            vx, vy = ped_vel[t, j, 0], ped_vel[t, j, 1]
            dx, dy = px - rx, py - ry
            d = math.sqrt(dx * dx + dy * dy)
            if d < dmin:
                dmin = d
            if d < best_d[j]:
                best_d[j] = d
                best_t[j] = t
            # time to contact at D_int, rel_pos = p_j - p_r, rel_vel = v_j - v_r
            wx, wy = vx - vrx, vy - vry
            b = dx * wx + dy * wy
            if b < 0.0:
                c = dx * dx + dy * dy - r2
                if c < 0.0:
                    ttc = 0.0
                else:
                    a = wx * wx + wy * wy
                    disc = b * b - a * c
                    ttc = (-b - math.sqrt(disc)) / a if disc >= 0.0 else np.inf
                if ttc < ttc_min:
                    ttc_min = ttc
            # forward corridor of a moving pedestrian
            speed = math.sqrt(vx * vx + vy * vy)
            if speed > cutoff_min_speed and not inside_any:
                ux, uy = vx / speed, vy / speed
                qx, qy = -dx, -dy  # p_r - p_j
                s_par = qx * ux + qy * uy
                perp = abs(qx * uy - qy * ux)
                if s_par >= 0.0 and s_par <= speed * cutoff_horizon and perp < d_int:
                    inside_any = True
        if dmin < np.inf:
            sum_min += dmin
            n_mean += 1
        if dmin < d_per:
            n_psi += 1
        if ttc_min < ttc_threshold:
            n_tcr += 1
        if inside_any:
            n_pcr += 1
    mean_d = sum_min / n_mean if n_mean > 0 else nan
    psi = n_psi / T
    tcr = n_tcr / T
    pcr = n_pcr / T

    # PSB: one side per qualifying pedestrian at its closest approach
    side_sum = 0.0
    n_side = 0
    for j in range(N):
        t = best_t[j]
        if not best_d[j] < d_soc:
            continue
        vx, vy = ped_vel[t, j, 0], ped_vel[t, j, 1]
        vrx, vry = robot_vel[t, 0], robot_vel[t, 1]
        sh = math.sqrt(vx * vx + vy * vy)
        sr = math.sqrt(vrx * vrx + vry * vry)
        if not (sh > psb_min_speed and sr > psb_min_speed):
            continue
        cos = (vrx * vx + vry * vy) / (sr * sh)
        if not abs(cos) >= psb_cos:
            continue
        relx = robot_pos[t, 0] - ped_pos[t, j, 0]
        rely = robot_pos[t, 1] - ped_pos[t, j, 1]
        s = (relx * (-vy) + rely * vx) / sh
        side_sum += 1.0 if s > 0.0 else (-1.0 if s < 0.0 else 0.0)
        n_side += 1
    psb = side_sum / n_side if n_side > 0 else nan

    # GSR: groups from motion, then steps where the robot is between the members of a group
    if N < 2:
        return mean_d, psi, psb, tcr, pcr, nan
    n_pairs = N * (N - 1) // 2
    pi = np.empty(n_pairs, np.int64)
    pj = np.empty(n_pairs, np.int64)
    k = 0
    for i in range(N):
        for j in range(i + 1, N):
            together = 0
            both = 0
            for t in range(T):
                if not (active[t, i] and active[t, j]):
                    continue
                both += 1
                dx = ped_pos[t, i, 0] - ped_pos[t, j, 0]
                dy = ped_pos[t, i, 1] - ped_pos[t, j, 1]
                ex = ped_vel[t, i, 0] - ped_vel[t, j, 0]
                ey = ped_vel[t, i, 1] - ped_vel[t, j, 1]
                if math.sqrt(dx * dx + dy * dy) < d_soc and math.sqrt(ex * ex + ey * ey) <= group_max_dv:
                    together += 1
            if both > 0 and together / both > group_min_together:
                pi[k] = i
                pj[k] = j
                k += 1
    n_groups = k
    if n_groups == 0:
        return mean_d, psi, psb, tcr, pcr, nan
    n_split = 0
    for t in range(T):
        rx, ry = robot_pos[t, 0], robot_pos[t, 1]
        for g in range(n_groups):
            if not (active[t, pi[g]] and active[t, pj[g]]):
                continue
            ax, ay = ped_pos[t, pi[g], 0], ped_pos[t, pi[g], 1]
            sx, sy = ped_pos[t, pj[g], 0] - ax, ped_pos[t, pj[g], 1] - ay
            length2 = sx * sx + sy * sy
            if not length2 > 1e-12:
                continue
            qx, qy = rx - ax, ry - ay
            u = (qx * sx + qy * sy) / length2
            ox, oy = qx - u * sx, qy - u * sy
            if u >= 0.0 and u <= 1.0 and math.sqrt(ox * ox + oy * oy) < d_per:
                n_split += 1
                break
    return mean_d, psi, psb, tcr, pcr, n_split / T

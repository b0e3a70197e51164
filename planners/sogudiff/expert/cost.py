"""The SoGuDiff expert objective: Hall ladder, social terms, goal term, hard constraints.

Paper Sec. IV-D and Table V (social cost terms and the style axis governing each);
the paper's constants and formulas (constants, the Hall ladder, the geometry, the six
social terms, the total objective).

Frames and conventions
----------------------
Everything is in the robot's ego frame at planning time: the robot starts at the
origin heading +x, ``x0 = (0, 0, 0, v0, w0)``.

* ``states [B, H, 5]`` are rollout states ``(x, y, theta, v, omega)`` at plan steps
  1..H (time ``k * dt``, ``k = 1..H``), as returned by :func:`rollout`; x0 is not
  included.  H = 32, dt = 0.05 s.
* ``peds [M, 4]`` are the pedestrians ``(x, y, vx, vy)`` at t = 0 (M may be 0);
  pedestrian j is at ``p_j + v_j * k * dt`` at step k (constant velocity).
  Padded slots are simply left out: the paper's "padding gets d = 1e6" makes a
  padded slot contribute exactly zero to every term, which is the same as
  dropping it.
* ``occupancy [50, 50]`` (optional) is an ego-frame crop with 0.2 m cells, robot
  at the grid centre, ``grid[row, col]``, row <-> y, col <-> x, nonzero = occupied.
  Cell (row, col) covers ``x in [(col - 25) * 0.2, (col - 24) * 0.2)`` and the same
  for y with row; its centre is ``((col - 25 + 0.5) * 0.2, (row - 25 + 0.5) * 0.2)``.
  A point maps to ``col = floor(x / 0.2 + 25)``, ``row = floor(y / 0.2 + 25)``.
  This is the convention of ``envs.simulator.local_map`` (and of
  ``envs.types.OccupancyMap`` with origin (-5, -5)); the robot at (0, 0) sits on
  the corner shared by cells (24..25, 24..25).  Fields defined on cell centres
  (clearance, geodesic distance) are sampled bilinearly between the four
  surrounding centres.

The social window is the H = 32 plan steps followed by a K_TAIL = 23-step
constant-velocity coasting tail (55 steps, 2.75 s, about T_LOOK = D_soc / 1.34).

Total objective::

    J = J_goal + 4 * (g_prox + g_rear + g_side + g_ttc + g_cut + g_group) + 0.05 * g_smooth

and J = +inf for a candidate that violates a hard constraint (d < 0.5 m to a
pedestrian at a plan step, map clearance < 0.25 m, non-finite geodesic distance).

The fast path is a set of numba kernels (``cache=True``); a plain-numpy
implementation of the same formulas (``social_terms(..., backend="numpy")``) is
kept as the readable reference and is tested against the kernels.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from planners.base import STYLE_AXES, validate_style
from planners.sogudiff.conditioning import HORIZON, MAP_CELLS, MAP_RES
from planners.sogudiff.conditioning import PLAN_DT as DT
from planners.sogudiff.expert.constants import (V_MAX, A_MAX, W_MAX, ALPHA_MAX, R_C, D_INT, D_PER, D_SOC, RHO_DN,
                                                RHO_UP, V_WALK, COS_PSI, DV_MAX, V_MIN, LAMBDA_SMOOTH, W_SOCIAL, T_LOOK,
                                                K_TAIL, W_ZONE, PROG_MAX, JERK_MAX, AJERK_MAX, MAP_CLEARANCE, D_SAFE,
                                                SOCIAL_TERMS)
from planners.sogudiff.expert.fields import EgoMap, GoalField, check_peds

__all__ = [
    "STYLE_AXES", "DT", "HORIZON", "V_MAX", "A_MAX", "W_MAX", "ALPHA_MAX", "R_C", "D_INT", "D_PER", "D_SOC",
    "RHO_DN", "RHO_UP", "V_WALK", "COS_PSI", "DV_MAX", "V_MIN", "LAMBDA_SMOOTH", "W_SOCIAL", "T_LOOK",
    "K_TAIL", "W_ZONE", "PROG_MAX", "JERK_MAX", "AJERK_MAX", "MAP_CELLS", "MAP_RES", "MAP_CLEARANCE",
    "SOCIAL_TERMS", "hall_distance", "anticipation_time", "StyleScales", "style_scales", "rollout",
    "social_terms", "smoothness", "goal_cost", "hard_feasible", "CostBreakdown",
    "evaluate", "total_cost", "min_ped_distance",
]

# --------------------------------------------------------------------------------------
# Hall ladder
# --------------------------------------------------------------------------------------
def hall_distance(s):
    """Hall ladder D(s): ``1.22 * 2.44**s`` for s <= 0, ``1.22 * 3.0**s`` for s > 0.

    Log-linear interpolation between Hall's intimate (R_c = 0.5 m at s = -1),
    personal (1.22 m at s = 0) and social (3.66 m at s = +1) distances; s is
    clipped to [-1, 1].  Scalar in, float out; array in, array out.
    """
    s_arr = np.clip(np.asarray(s, dtype=np.float64), -1.0, 1.0)
    out = D_PER * np.where(s_arr <= 0.0, RHO_DN ** s_arr, RHO_UP ** s_arr)
    return float(out) if out.ndim == 0 else out


def anticipation_time(s):
    """Anticipation horizon tau_a(s) = D(s) / 1.34 s, used by g_ttc and g_cut."""
    d = hall_distance(s)
    return d / V_WALK


@dataclass(frozen=True)
class StyleScales:
    """The single interpretable scale each style axis moves.

    d_prox: zone radius around each person (g_prox, g_rear); tau_a: anticipation
    time (g_ttc, g_cut); s_pass: signed passing weight (g_side); d_group: group
    membership threshold and formation-zone radius (g_group).
    """

    d_prox: float
    tau_a: float
    s_pass: float
    d_group: float

    @property
    def prox_width(self) -> float:
        return max(self.d_prox - R_C, W_ZONE)

    @property
    def group_width(self) -> float:
        return max(self.d_group - R_C, W_ZONE)


def style_scales(style) -> StyleScales:
    """Map a style vector (validated with :func:`planners.base.validate_style`) to its scales."""
    s = validate_style(style)
    return StyleScales(d_prox=hall_distance(s[0]), tau_a=anticipation_time(s[2]), s_pass=float(s[1]),
                       d_group=hall_distance(s[3]))


# --------------------------------------------------------------------------------------
# input checks
# --------------------------------------------------------------------------------------
def _check_states(states) -> np.ndarray:
    arr = np.asarray(states, dtype=np.float64)
    if arr.ndim != 3 or arr.shape[2] != 5:
        raise ValueError(f"states: expected shape [B, H, 5], got {arr.shape}")
    return np.ascontiguousarray(arr)


def _check_x0(x0) -> np.ndarray:
    arr = np.asarray(x0, dtype=np.float64).reshape(-1)
    if arr.shape != (5,) or not np.all(np.isfinite(arr)):
        raise ValueError(f"x0: expected 5 finite values (x, y, theta, v, omega), got {np.asarray(x0).tolist()!r}")
    return arr


# --------------------------------------------------------------------------------------
# robot model
# --------------------------------------------------------------------------------------
@njit(cache=True, fastmath=True)
def _rollout_kernel(x0, controls, dt, out):
    B, H = controls.shape[0], controls.shape[1]
    two_pi = 2.0 * math.pi
    for b in range(B):
        x, y, th, v, w = x0[0], x0[1], x0[2], x0[3], x0[4]
        for t in range(H):
            a = min(max(controls[b, t, 0], -A_MAX), A_MAX)
            al = min(max(controls[b, t, 1], -ALPHA_MAX), ALPHA_MAX)
            v1 = min(max(v + a * dt, 0.0), V_MAX)
            w1 = min(max(w + al * dt, -W_MAX), W_MAX)
            vm = 0.5 * (v + v1)
            hm = th + 0.5 * w1 * dt
            x += vm * math.cos(hm) * dt
            y += vm * math.sin(hm) * dt
            th = th + w1 * dt
            th = (th + math.pi) - two_pi * math.floor((th + math.pi) / two_pi) - math.pi
            v = v1
            w = w1
            out[b, t, 0] = x
            out[b, t, 1] = y
            out[b, t, 2] = th
            out[b, t, 3] = v
            out[b, t, 4] = w


def rollout(x0, controls, dt: float = DT) -> np.ndarray:
    """The expert's midpoint unicycle model, vectorised over candidates.

    ``controls [B, H, 2]`` are (a, alpha), clipped to |a| <= 1.5, |alpha| <= pi.
    Per step: ``v' = clip(v + a dt, 0, 1)``, ``w' = clip(w + alpha dt, -pi, pi)``;
    the robot moves with the midpoint speed (v + v')/2 along ``theta + w' dt / 2``;
    ``theta <- wrap(theta + w' dt)`` to [-pi, pi).  Returns the states
    ``[B, H, 5]`` at steps 1..H (x0 not included).
    """
    x0 = _check_x0(x0)
    u = np.asarray(controls, dtype=np.float64)
    if u.ndim != 3 or u.shape[2] != 2:
        raise ValueError(f"controls: expected shape [B, H, 2] (a, alpha), got {u.shape}")
    if not np.all(np.isfinite(u)):
        raise ValueError("controls: contains a non-finite value")
    if not (np.isfinite(dt) and dt > 0):
        raise ValueError(f"dt must be positive and finite, got {dt!r}")
    out = np.empty(u.shape[:2] + (5,))
    _rollout_kernel(x0, np.ascontiguousarray(u), float(dt), out)
    return out


# --------------------------------------------------------------------------------------
# / 3.4 social terms: numpy reference (readable spec)
# --------------------------------------------------------------------------------------
def social_window(states: np.ndarray, k_tail: int, dt: float):
    """Robot positions and velocities over the social window: plan steps then the coasting tail.

    Tail: the robot keeps its terminal heading and speed and moves in a
    straight line.  Returns px, py, vx, vy of shape [B, H + k_tail] and the step
    times [H + k_tail].
    """
    B, H, _ = states.shape
    k = np.arange(1, k_tail + 1) * dt
    th_T, v_T = states[:, -1, 2], states[:, -1, 3]
    cx, cy = np.cos(th_T), np.sin(th_T)
    px = np.concatenate([states[:, :, 0], states[:, -1:, 0] + (v_T * cx)[:, None] * k], axis=1)
    py = np.concatenate([states[:, :, 1], states[:, -1:, 1] + (v_T * cy)[:, None] * k], axis=1)
    vx = np.concatenate([states[:, :, 3] * np.cos(states[:, :, 2]), np.repeat((v_T * cx)[:, None], k_tail, 1)], 1)
    vy = np.concatenate([states[:, :, 3] * np.sin(states[:, :, 2]), np.repeat((v_T * cy)[:, None], k_tail, 1)], 1)
    times = np.arange(1, H + k_tail + 1) * dt
    return px, py, vx, vy, times


def prox_severity(d, d_prox):
    """g_prox severity: ``zone = clip((D_prox - d) / max(D_prox - R_c, 0.72), 0, 1)``.

    g_prox = mean_t max_j zone.  Zero at s_prox = -1 (D_prox = R_c) for every
    trajectory with d >= R_c.
    """
    return np.clip((d_prox - d) / max(d_prox - R_C, W_ZONE), 0.0, 1.0)


def rear_severity(rel_par, d, moving, zone):
    """g_rear severity: ``b_rear * zone`` with ``b_rear = clip(-(rel . h_j) / d, 0, 1) * moving_j``.

    b_rear is 1 directly behind a walking pedestrian.  g_rear = mean_t max_j.
    """
    return np.clip(-rel_par / d, 0.0, 1.0) * moving * zone


def side_severity(sigma, d, gate_dir, s_pass):
    """g_side severity: ``side_gate * hinge``.

    ``hinge = clip((R_c - sign(s_pass) * sigma) / (2 R_c), 0, 1)`` (0.5 at sigma = 0;
    sigma = rel . l_j, positive when the robot is on the pedestrian's left, which is
    the right-hand convention for s_pass > 0); ``side_gate = [d < 3.66] * moving_j *
    [|h_r0 . h_j| >= cos 45 deg]`` with the robot's initial heading h_r0 = +x
    (``gate_dir`` holds the last two factors).  g_side = |s_pass| * mean_t max_j.
    """
    if s_pass == 0.0:
        return np.zeros_like(sigma)
    hinge = np.clip((R_C - math.copysign(1.0, s_pass) * sigma) / (2.0 * R_C), 0.0, 1.0)
    return (d < D_SOC) * gate_dir * hinge


def time_to_contact(rx, ry, vrx, vry):
    """Time to contact at R_c for relative position rel and velocity v_rel.

    A = |v_rel|^2, B = 2 rel . v_rel, C = |rel|^2 - R_c^2, disc = B^2 - 4AC;
    tau = 0 if C <= 0; else (-B - sqrt(disc)) / (2A) if A > 1e-8, B < 0 and
    disc >= 0; else +inf.
    """
    A = vrx * vrx + vry * vry
    Bq = 2.0 * (rx * vrx + ry * vry)
    C = rx * rx + ry * ry - R_C * R_C
    disc = Bq * Bq - 4.0 * A * C
    ok = (A > 1e-8) & (Bq < 0.0) & (disc >= 0.0)
    tau = np.where(ok, (-Bq - np.sqrt(np.maximum(disc, 0.0))) / (2.0 * np.maximum(A, 1e-8)), np.inf)
    return np.where(C <= 0.0, 0.0, tau)


def ttc_severity(tau, tau_a):
    """g_ttc severity (power law, exponent 2, after Karamouzas et al. 2014): ``(1 + tau / tau_a)^-2``.

    tau = inf (no contact ahead) gives 0.  g_ttc = mean_t max_j.
    """
    with np.errstate(invalid="ignore", over="ignore"):
        sev = (1.0 + tau / tau_a) ** -2.0
    return np.where(np.isfinite(tau), sev, 0.0)


def cut_severity(rel_par, sigma, vr_par, speed, moving, tau_a):
    """g_cut per-step severity inside a walker's forward capsule.

    ``inside = [0 < s_par < |v_j| tau_a]`` with s_par = rel . h_j;
    ``lat = clip(1 - |sigma| / 1.22, 0, 1)``; ``block = clip(1 - (v_r . h_j) / |v_j|, 0, 1)``;
    severity = inside * lat * block * moving_j.  Returns (severity, inside * moving).
    g_cut = (sum over active steps of max_j severity) / (number of active steps), where
    a step is active when some moving pedestrian has the robot inside (0 if none).
    """
    inside = (rel_par > 0.0) & (rel_par < speed * tau_a) & (moving > 0)
    lat = np.clip(1.0 - np.abs(sigma) / D_PER, 0.0, 1.0)
    block = np.clip(1.0 - vr_par / np.maximum(speed, 1e-9), 0.0, 1.0)
    return inside * lat * block * moving, inside.astype(np.float64)


def group_severity(u, d_seg, d_group):
    """g_group severity: ``member * 4u(1-u) * clip((D_grp - d_seg) / max(D_grp - R_c, 0.72), 0, 1)``.

    u is the robot's clipped projection parameter on the segment p_i -> p_j and
    d_seg its distance to the segment; the interior factor is 0 beyond either end.
    Membership ([sep0 < D_grp] among co-moving pairs) is applied by the caller.
    g_group = mean_t max_pairs.
    """
    pen = np.clip((d_group - d_seg) / max(d_group - R_C, W_ZONE), 0.0, 1.0)
    return 4.0 * u * (1.0 - u) * pen


def group_pairs(peds: np.ndarray, d_group: float = D_SOC) -> np.ndarray:
    """Pairs (i < j) forming a group: at t = 0, sep0 < min(3.66, D_grp) and |v_i - v_j| <= 0.67.

    Returns an int array [P, 2].
    """
    M = peds.shape[0]
    out = []
    for i in range(M):
        for j in range(i + 1, M):
            sep0 = math.hypot(peds[j, 0] - peds[i, 0], peds[j, 1] - peds[i, 1])
            dv = math.hypot(peds[j, 2] - peds[i, 2], peds[j, 3] - peds[i, 3])
            if sep0 < D_SOC and dv <= DV_MAX and sep0 < d_group:
                out.append((i, j))
    return np.asarray(out, dtype=np.int64).reshape(-1, 2)


def _ped_frames(peds: np.ndarray):
    """Per-pedestrian speed, unit heading h_j (0 when stationary), moving flag and the side-gate direction factor."""
    speed = np.hypot(peds[:, 2], peds[:, 3])
    moving = (speed > V_MIN).astype(np.float64)
    safe = np.where(speed > 1e-12, speed, 1.0)
    hx = np.where(speed > 1e-12, peds[:, 2] / safe, 0.0)
    hy = np.where(speed > 1e-12, peds[:, 3] / safe, 0.0)
    gate_dir = moving * (np.abs(hx) >= COS_PSI - 1e-12)  # |h_r0 . h_j| with h_r0 = +x
    return speed, hx, hy, moving, gate_dir


def _social_terms_numpy(states, peds, sc: StyleScales, k_tail: int, dt: float) -> np.ndarray:
    B = states.shape[0]
    out = np.zeros((6, B))
    M = peds.shape[0]
    if M == 0:
        return out
    px, py, vx, vy, times = social_window(states, k_tail, dt)  # [B, T]
    pjx = peds[None, :, 0] + peds[None, :, 2] * times[:, None]  # [T, M]
    pjy = peds[None, :, 1] + peds[None, :, 3] * times[:, None]
    speed, hx, hy, moving, gate_dir = _ped_frames(peds)
    rx = px[:, :, None] - pjx[None]  # [B, T, M]
    ry = py[:, :, None] - pjy[None]
    d = np.maximum(np.hypot(rx, ry), 1e-4)
    rel_par = rx * hx + ry * hy
    sigma = -rx * hy + ry * hx  # rel . l_j, l_j = (-hy, hx)
    zone = prox_severity(d, sc.d_prox)
    out[0] = zone.max(axis=2).mean(axis=1)
    out[1] = rear_severity(rel_par, d, moving, zone).max(axis=2).mean(axis=1)
    out[2] = abs(sc.s_pass) * side_severity(sigma, d, gate_dir, sc.s_pass).max(axis=2).mean(axis=1)
    vrx = vx[:, :, None] - peds[None, None, :, 2]
    vry = vy[:, :, None] - peds[None, None, :, 3]
    tau = time_to_contact(rx, ry, vrx, vry)
    out[3] = ttc_severity(tau, sc.tau_a).max(axis=2).mean(axis=1)
    vr_par = vx[:, :, None] * hx + vy[:, :, None] * hy
    sev, inside = cut_severity(rel_par, sigma, vr_par, speed, moving, sc.tau_a)
    active = inside.max(axis=2) > 0
    n_act = active.sum(axis=1)
    out[4] = np.where(n_act > 0, (sev.max(axis=2) * active).sum(axis=1) / np.maximum(n_act, 1), 0.0)
    pairs = group_pairs(peds, sc.d_group)
    if len(pairs):
        i, j = pairs[:, 0], pairs[:, 1]
        ax, ay = pjx[:, i][None], pjy[:, i][None]  # [1, T, P]
        ex, ey = pjx[:, j][None] - ax, pjy[:, j][None] - ay
        qx, qy = px[:, :, None] - ax, py[:, :, None] - ay
        u = np.clip((qx * ex + qy * ey) / np.maximum(ex * ex + ey * ey, 1e-12), 0.0, 1.0)
        d_seg = np.hypot(qx - u * ex, qy - u * ey)
        out[5] = group_severity(u, d_seg, sc.d_group).max(axis=2).mean(axis=1)
    return out


# --------------------------------------------------------------------------------------
# / 3.4 social terms: numba kernel (same formulas, fused, SIMD over candidates)
# --------------------------------------------------------------------------------------
_CHUNK = 256


@njit(cache=True, fastmath=True)
def _social_kernel(states, peds, pairs, d_prox, prox_w, tau_a, s_pass, d_grp, grp_w, k_tail, dt, out, min_d):
    """out[6, B] = (prox, rear, side, ttc, cut, group); min_d[B] = min centre distance over plan steps."""
    B, H = states.shape[0], states.shape[1]
    M = peds.shape[0]
    P = pairs.shape[0]
    T = H + k_tail
    # pedestrian tracks and frames (shared by all candidates)
    pjx = np.empty((T, M))
    pjy = np.empty((T, M))
    for t in range(T):
        tt = (t + 1) * dt
        for j in range(M):
            pjx[t, j] = peds[j, 0] + peds[j, 2] * tt
            pjy[t, j] = peds[j, 1] + peds[j, 3] * tt
    spd = np.empty(M)
    hx = np.empty(M)
    hy = np.empty(M)
    mov = np.empty(M)
    gate = np.empty(M)
    for j in range(M):
        s = math.sqrt(peds[j, 2] ** 2 + peds[j, 3] ** 2)
        spd[j] = s
        if s > 1e-12:
            hx[j] = peds[j, 2] / s
            hy[j] = peds[j, 3] / s
        else:
            hx[j] = 0.0
            hy[j] = 0.0
        mov[j] = 1.0 if s > V_MIN else 0.0
        gate[j] = mov[j] if abs(hx[j]) >= COS_PSI - 1e-12 else 0.0
    sgn = 1.0 if s_pass > 0 else -1.0
    w_side = abs(s_pass)
    cap_len = np.empty(M)
    inv_spd = np.empty(M)
    for j in range(M):
        cap_len[j] = spd[j] * tau_a
        inv_spd[j] = 1.0 / max(spd[j], 1e-9)
    rc2 = R_C * R_C
    inv_prox_w = 1.0 / prox_w
    inv_grp_w = 1.0 / grp_w
    CH = _CHUNK
    rx_ = np.empty((T, CH))
    ry_ = np.empty((T, CH))
    rvx_ = np.empty((T, CH))
    rvy_ = np.empty((T, CH))
    acc = np.empty((6, CH))
    nact = np.empty(CH)
    mx = np.empty((6, CH))
    act = np.empty(CH)
    md2 = np.empty(CH)
    for b0 in range(0, B, CH):
        n = min(CH, B - b0)
        # robot window: plan states, then the constant-velocity tail
        for i in range(n):
            b = b0 + i
            for t in range(H):
                th = states[b, t, 2]
                v = states[b, t, 3]
                rx_[t, i] = states[b, t, 0]
                ry_[t, i] = states[b, t, 1]
                rvx_[t, i] = v * math.cos(th)
                rvy_[t, i] = v * math.sin(th)
            for k in range(k_tail):
                t = H + k
                rvx_[t, i] = rvx_[H - 1, i]
                rvy_[t, i] = rvy_[H - 1, i]
                rx_[t, i] = rx_[H - 1, i] + rvx_[H - 1, i] * (k + 1) * dt
                ry_[t, i] = ry_[H - 1, i] + rvy_[H - 1, i] * (k + 1) * dt
        for i in range(n):
            for q in range(6):
                acc[q, i] = 0.0
            nact[i] = 0.0
            md2[i] = 1e300
        for t in range(T):
            for i in range(n):
                for q in range(6):
                    mx[q, i] = 0.0
                act[i] = 0.0
            if t < H:
                for j in range(M):
                    ox = pjx[t, j]
                    oy = pjy[t, j]
                    for i in range(n):
                        dx = rx_[t, i] - ox
                        dy = ry_[t, i] - oy
                        md2[i] = min(md2[i], dx * dx + dy * dy)
            for j in range(M):
                ox = pjx[t, j]
                oy = pjy[t, j]
                vjx = peds[j, 2]
                vjy = peds[j, 3]
                hxj = hx[j]
                hyj = hy[j]
                movj = mov[j]
                gj = gate[j]
                capj = cap_len[j]
                ivj = inv_spd[j]
                for i in range(n):
                    rx = rx_[t, i] - ox
                    ry = ry_[t, i] - oy
                    d2 = rx * rx + ry * ry
                    d = max(math.sqrt(d2), 1e-4)
                    inv_d = 1.0 / d
                    rel_par = rx * hxj + ry * hyj
                    sigma = ry * hxj - rx * hyj
                    # prox / rear
                    zone = min(max((d_prox - d) * inv_prox_w, 0.0), 1.0)
                    brear = min(max(-rel_par * inv_d, 0.0), 1.0) * movj
                    mx[0, i] = max(mx[0, i], zone)
                    mx[1, i] = max(mx[1, i], brear * zone)
                    # side
                    hinge = min(max((R_C - sgn * sigma) * (0.5 / R_C), 0.0), 1.0)
                    g_on = gj if d < D_SOC else 0.0
                    mx[2, i] = max(mx[2, i], g_on * hinge)
                    # ttc
                    vrx = rvx_[t, i] - vjx
                    vry = rvy_[t, i] - vjy
                    A = vrx * vrx + vry * vry
                    Bq = 2.0 * (rx * vrx + ry * vry)
                    C = d2 - rc2
                    disc = Bq * Bq - 4.0 * A * C
                    # (1 + tau / tau_a)^-2 with tau = num / (2A), written with a single division
                    num = -Bq - math.sqrt(max(disc, 0.0))
                    den = 2.0 * max(A, 1e-8) * tau_a
                    q = den / max(den + num, 1e-12)
                    sev = q * q
                    sev = sev if A > 1e-8 else 0.0
                    sev = sev if Bq < 0.0 else 0.0
                    sev = sev if disc >= 0.0 else 0.0
                    sev = 1.0 if C <= 0.0 else sev
                    mx[3, i] = max(mx[3, i], sev)
                    # cut
                    inside = movj if rel_par > 0.0 else 0.0
                    inside = inside if rel_par < capj else 0.0
                    lat = min(max(1.0 - abs(sigma) * (1.0 / D_PER), 0.0), 1.0)
                    vr_par = rvx_[t, i] * hxj + rvy_[t, i] * hyj
                    block = min(max(1.0 - vr_par * ivj, 0.0), 1.0)
                    mx[4, i] = max(mx[4, i], inside * lat * block)
                    act[i] = max(act[i], inside)
            for p in range(P):
                a_i = pairs[p, 0]
                a_j = pairs[p, 1]
                ax = pjx[t, a_i]
                ay = pjy[t, a_i]
                ex = pjx[t, a_j] - ax
                ey = pjy[t, a_j] - ay
                inv_e2 = 1.0 / max(ex * ex + ey * ey, 1e-12)
                for i in range(n):
                    qx = rx_[t, i] - ax
                    qy = ry_[t, i] - ay
                    u = min(max((qx * ex + qy * ey) * inv_e2, 0.0), 1.0)
                    dx = qx - u * ex
                    dy = qy - u * ey
                    dseg = math.sqrt(dx * dx + dy * dy)
                    pen = min(max((d_grp - dseg) * inv_grp_w, 0.0), 1.0)
                    mx[5, i] = max(mx[5, i], 4.0 * u * (1.0 - u) * pen)
            for i in range(n):
                acc[0, i] += mx[0, i]
                acc[1, i] += mx[1, i]
                acc[2, i] += mx[2, i]
                acc[3, i] += mx[3, i]
                acc[4, i] += mx[4, i] * act[i]
                acc[5, i] += mx[5, i]
                nact[i] += act[i]
        for i in range(n):
            b = b0 + i
            out[0, b] = acc[0, i] / T
            out[1, b] = acc[1, i] / T
            out[2, b] = w_side * acc[2, i] / T if s_pass != 0.0 else 0.0
            out[3, b] = acc[3, i] / T
            out[4, b] = acc[4, i] / nact[i] if nact[i] > 0 else 0.0
            out[5, b] = acc[5, i] / T
            min_d[b] = math.sqrt(md2[i]) if M > 0 else np.inf


def _social_fast(states, peds, sc: StyleScales, k_tail: int, dt: float):
    B = states.shape[0]
    out = np.zeros((6, B))
    min_d = np.full(B, np.inf)
    if peds.shape[0] == 0 or B == 0:
        return out, min_d
    pairs = group_pairs(peds, sc.d_group)
    _social_kernel(states, peds, pairs, sc.d_prox, sc.prox_width, sc.tau_a, sc.s_pass, sc.d_group,
                   sc.group_width, int(k_tail), float(dt), out, min_d)
    return out, min_d


def social_terms(states, peds, style, *, k_tail: int = K_TAIL, dt: float = DT, backend: str = "numba") -> dict:
    """The six social terms of Table V, each a [B] array in [0, 1].

    Every term is a mean over the social window (H plan steps + ``k_tail``
    coasting steps) of a max over pedestrians (or pairs) of a severity in [0, 1];
    see :func:`prox_severity`, :func:`rear_severity`, :func:`side_severity`,
    :func:`ttc_severity`, :func:`cut_severity` (mean over active steps only) and
    :func:`group_severity` for the formulas.  ``style`` is a 4-vector or mapping
    (prox, pass, yield, group) in [-1, 1]^4.  ``backend`` is "numba" (fast) or
    "numpy" (the reference).
    """
    sc = style_scales(style)
    states = _check_states(states)
    peds = check_peds(peds)
    if backend == "numba":
        arr, _ = _social_fast(states, peds, sc, k_tail, dt)
    elif backend == "numpy":
        arr = _social_terms_numpy(states, peds, sc, k_tail, dt)
    else:
        raise ValueError(f"backend = {backend!r}; allowed: 'numba', 'numpy'")
    return {name: arr[q] for q, name in enumerate(SOCIAL_TERMS)}


@njit(cache=True, fastmath=True)
def _min_ped_distance_kernel(states, peds, dt, out):
    B, H = states.shape[0], states.shape[1]
    M = peds.shape[0]
    for b in range(B):
        m = 1e300
        for t in range(H):
            tt = (t + 1) * dt
            for j in range(M):
                dx = states[b, t, 0] - (peds[j, 0] + peds[j, 2] * tt)
                dy = states[b, t, 1] - (peds[j, 1] + peds[j, 3] * tt)
                m = min(m, dx * dx + dy * dy)
        out[b] = math.sqrt(m)


def min_ped_distance(states, peds, dt: float = DT) -> np.ndarray:
    """Minimum robot-pedestrian centre distance over the plan steps 1..H ([B]; +inf with no pedestrians)."""
    states = _check_states(states)
    peds = check_peds(peds)
    out = np.full(states.shape[0], np.inf)
    if peds.shape[0]:
        _min_ped_distance_kernel(states, peds, float(dt), out)
    return out


# --------------------------------------------------------------------------------------
# smoothness
# --------------------------------------------------------------------------------------
@njit(cache=True, fastmath=True)
def _smoothness_kernel(states, v0, w0, dt, out):
    B, H = states.shape[0], states.shape[1]
    inv = 1.0 / (dt * dt)
    n = H - 1
    for b in range(B):
        vp2, vp1 = v0, states[b, 0, 3]
        wp2, wp1 = w0, states[b, 0, 4]
        sj = 0.0
        sa = 0.0
        for t in range(1, H):
            v = states[b, t, 3]
            w = states[b, t, 4]
            sj += min(abs(v - 2.0 * vp1 + vp2) * inv / JERK_MAX, 1.0)
            sa += min(abs(w - 2.0 * wp1 + wp2) * inv / AJERK_MAX, 1.0)
            vp2, vp1 = vp1, v
            wp2, wp1 = wp1, w
        out[b] = 0.5 * sj / n + 0.5 * sa / n if n > 0 else 0.0


def smoothness(states, x0, dt: float = DT) -> np.ndarray:
    """g_smooth, plan steps only, from the rollout states.

    With x0 prepended, a_t = (v_t - v_{t-1}) / dt and alpha_t = (w_t - w_{t-1}) / dt;
    jerk = (a_t - a_{t-1}) / dt and angular jerk likewise (H - 1 values each).
    ``g_smooth = 0.5 mean clip(|jerk| / 60, 0, 1) + 0.5 mean clip(|angular jerk| / 125.7, 0, 1)``
    (60 = 2 A_MAX / dt, 125.7 = 2 ALPHA_MAX / dt).
    """
    states = _check_states(states)
    x0 = _check_x0(x0)
    out = np.zeros(states.shape[0])
    if states.shape[1] >= 2:
        _smoothness_kernel(states, float(x0[3]), float(x0[4]), float(dt), out)
    return out


# --------------------------------------------------------------------------------------
# the goal term, hard constraints and the total objective
# --------------------------------------------------------------------------------------
def goal_cost(states, field: GoalField, x0=(0.0, 0.0, 0.0, 0.0, 0.0)) -> np.ndarray:
    """J_goal = 1 - sum_{t=1..H} (delta_0 - delta_t) / 26.4.

    0 for an ideal run at maximum speed from the first step, 1 for a stall; +inf
    where delta is not finite (unreachable).  ``delta_0`` is taken at x0.
    """
    states = _check_states(states)
    x0 = _check_x0(x0)
    d0 = float(field.distance(x0[None, :2])[0])
    dt_ = field.distance(states[:, :, :2])
    with np.errstate(invalid="ignore"):
        j = 1.0 - (d0 - dt_).sum(axis=1) / PROG_MAX
    return np.where(np.isfinite(j), j, np.inf)


def hard_feasible(states, peds, occupancy=None, dt: float = DT) -> np.ndarray:
    """Hard constraints: d >= 0.5 m to every pedestrian at plan steps 1..H and map clearance >= 0.25 m.

    ``occupancy`` is None, a [50, 50] crop, an :class:`EgoMap` or a :class:`GoalField`.
    (The third constraint, a finite geodesic distance, is applied in :func:`evaluate`.)
    """
    states = _check_states(states)
    ok = min_ped_distance(states, peds, dt) >= D_SAFE
    em = EgoMap.coerce(occupancy)
    if em is not None:
        ok &= em.clearance_at(states[:, :, :2]).min(axis=1) >= MAP_CLEARANCE
    return ok


@dataclass
class CostBreakdown:
    """Per-candidate objective: ``total [B]`` (inf where infeasible), ``terms`` (name -> [B]), ``feasible [B]``."""

    total: np.ndarray
    terms: dict
    feasible: np.ndarray


def evaluate(states, peds, style, field: GoalField, x0=(0.0, 0.0, 0.0, 0.0, 0.0), *, dt: float = DT,
             k_tail: int = K_TAIL, check_map: bool = True) -> CostBreakdown:
    """The total expert objective with its terms.

    ``J = J_goal + 4 * (g_prox + g_rear + g_side + g_ttc + g_cut + g_group) + 0.05 * g_smooth``;
    J = +inf where d < 0.5 m to a pedestrian at a plan step, the map clearance
    is < 0.25 m, or the geodesic distance is not finite.  The map is the
    field's (``field.ego_map``).  ``check_map=False`` skips the clearance test for
    candidates already filtered.
    """
    sc = style_scales(style)
    states = _check_states(states)
    peds = check_peds(peds)
    x0 = _check_x0(x0)
    soc, min_d = _social_fast(states, peds, sc, k_tail, dt)
    terms = {name: soc[q] for q, name in enumerate(SOCIAL_TERMS)}
    terms["goal"] = goal_cost(states, field, x0)
    terms["smooth"] = smoothness(states, x0, dt)
    feasible = (min_d >= D_SAFE) & np.isfinite(terms["goal"])
    if check_map and field.ego_map is not None:
        feasible &= field.ego_map.clearance_at(states[:, :, :2]).min(axis=1) >= MAP_CLEARANCE
    with np.errstate(invalid="ignore"):
        total = terms["goal"] + W_SOCIAL * soc.sum(axis=0) + LAMBDA_SMOOTH * terms["smooth"]
    total = np.where(feasible, total, np.inf)
    return CostBreakdown(total=total, terms=terms, feasible=feasible)


def total_cost(states, peds, style, field: GoalField, x0=(0.0, 0.0, 0.0, 0.0, 0.0), **kwargs) -> np.ndarray:
    """J [B] of :func:`evaluate` (+inf where a hard constraint is violated)."""
    return evaluate(states, peds, style, field, x0, **kwargs).total

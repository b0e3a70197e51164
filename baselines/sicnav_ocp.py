"""SICNav's bilevel MPC as one CasADi NLP, built once, solved many times.

Upper level: the robot's unicycle MPC over ``K`` steps of ``dt`` (default 4 x 0.25 s).
The robot state is ``(x, y, theta)``, the inputs ``u_k = (v_k, omega_k)`` and the
dynamics are the simulator's (:func:`envs.robot.unicycle_step`: the SICNav paper's unicycle with the
turn applied first)::

    theta_{k+1} = theta_k + dt omega_k
    x_{k+1} = x_k + dt v_k cos(theta_{k+1}),   y_{k+1} = y_k + dt v_k sin(theta_{k+1})

Input bounds and the per-step change limits ``|v_k - v_{k-1}| <= dv``,
``|omega_k - omega_{k-1}| <= domega`` (with ``v_{-1}, omega_{-1}`` the current ones)
are hard linear constraints (always feasible).  Collision constraints are soft:
for every step ``k = 1..K`` and pedestrian ``i``
``d_ik^2 + s >= (r_r + r_i + buffer)^2``, where ``d_ik`` is the smallest distance
over the step's straight-line motions of both (``swept_collision``, the simulator's
collision test; otherwise the end-of-step distance ``|p_r^k - p_i^k|`` of the
original), and for every static segment slot ``|p_r^k - seg|^2 + s >= (r_r + buffer)^2``
(a capsule), each slack ``s >= 0`` penalised by ``w1 s + w2 s^2``.  Cost ("point_stab")::

    sum_{k=1}^{K-1} 0.5 q |p_r^k - g|^2 + 0.5 q_T |p_r^K - g|^2 + sum_k 0.5 r omega_k^2 + slack penalties

Lower level (``human_model="kkt"``): pedestrian ``i``'s velocity at step ``k`` is the
solution of its ORCA choice written as a small QP::

    min_{v, xi}  |v - v_pref|^2 + w_xi xi^2
    s.t.  g_l = det(d_l, q_l - v) - xi <= 0   for every agent half-plane l (other pedestrians, robot)
          g_o = det(d_o, q_o - v)      <= 0   for every static-obstacle half-plane o (hard)
          g_s = |v|^2 - v_max^2        <= 0

where ``(q_l, d_l)`` is :func:`agent_orca_line_sym` (the symbolic twin of
:func:`envs.orca.agent_orca_line`) of the predicted positions and velocities at step
``k``, ``v_pref = (g_i - p_i^k) / max(|g_i - p_i^k|, 1)`` (CrowdNav's rule, as the
simulator's pedestrians), and a half-plane is dropped when the neighbour is farther
than ``neighbor_dist`` (RVO2's neighbour range; ``max_neighbors`` = 10 is never
binding with at most 10 observed pedestrians).  The QP is convex, so it is replaced
by its KKT conditions: decision variables ``(v, xi, lambda_l, mu)`` with

* stationarity ``2 (v - v_pref) + sum_l lambda_l (d_l,y, -d_l,x) + 2 mu v = 0`` and
  ``2 w_xi xi - sum_{agent l} lambda_l = 0``;
* complementarity with relaxation ``rho``, either ``complementarity="fb"`` (default):
  the smoothed Fischer-Burmeister equation ``lambda - g - sqrt(lambda^2 + g^2 + 2 rho) = 0``,
  which holds iff ``lambda > 0, -g > 0, lambda (-g) = rho`` (the SICNav paper's "lambda g = rho"
  with dual and primal feasibility, as one smooth equation; no bounds needed); or
  ``"relaxed"``: ``g <= 0``, ``lambda >= 0`` and ``-lambda g <= rho``.

The pedestrians' velocities at step 0 depend only on the current state (positions and
velocities of everybody, the robot's included), not on the plan; they are computed
exactly with :func:`envs.orca.orca_velocities` and enter as parameters, so the KKT
block covers steps ``1..K-1``.  Pedestrian positions are ``p^{k+1} = p^k + dt v^k``.
The large shared slack weight ``w_xi`` makes the QP approximate RVO2's
linearProgram3 (smallest largest violation) when the half-planes are infeasible;
when they are feasible the QP's optimum differs from linearProgram2's by
``violation / (1 + w_xi)`` along an active line (the slack absorbs that share).

Pedestrian-pedestrian half-planes (``ped_lines``): ``"symbolic"`` builds every line
from the predicted states (the original; the Hessian then has ~7e5 instructions for
10 pedestrians and a solve takes ~200-400 ms); ``"frozen"`` (default) takes them from
the numeric ORCA response to the warm-start plan (parameters ``ped_plines``), while the
robot's half-plane in every pedestrian's problem stays symbolic, so the pedestrians'
reaction to the plan is still exact to first order; the lines between pedestrians are
exact at the warm start (and at step 1 in any case, where they do not depend on the plan).

``human_model="given"``: the pedestrians' positions ``p^1..p^K`` are parameters (a
numeric ORCA rollout without the robot, or constant velocity): a plain MPC.

Static half-planes of the pedestrians (``n_ped_obstacle_lines`` slots per pedestrian
and step) are numeric parameters computed by :mod:`envs.orca` at the warm-start
rollout's states; they are not re-derived symbolically (a simplification: RVO2's
obstacle-line algorithm has many branches and the lines barely move over 1 s).

Solver: IPOPT (MUMPS) with an iteration cap.  The ORCA geometry has kinks (branch
switches), where the dual infeasibility need not vanish, so IPOPT's "acceptable"
test looks only at the constraint violation, the complementarity and the objective
change; an iterate stopped by the cap is accepted when its largest constraint
violation is below ``accept_violation`` (``OcpResult.capped``).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Optional

import casadi as ca
import numpy as np

from envs.types import RobotLimits

#: Replaces a masked-off inequality ``g <= 0`` (always satisfied; complementarity forces lambda = 0).
INACTIVE_G = -1.0
#: How the pedestrian-pedestrian half-planes of the lower level are built (see SicnavOCP).
PED_LINE_MODES = ("symbolic", "frozen")
#: Guard inside square roots (the branch is masked when it would be negative).
SQRT_EPS = 1e-12


# ---------------------------------------------------------------------------------------------
# Symbolic ORCA half-plane (twin of envs.orca.agent_orca_line)
# ---------------------------------------------------------------------------------------------


def _det(a, b):
    return a[0] * b[1] - a[1] * b[0]


def agent_orca_line_sym(rel_position, rel_velocity, own_velocity, combined_radius, time_horizon: float,
                        dt: float):
    """CasADi version of :func:`envs.orca.agent_orca_line` (RVO2 ``Agent.cpp``, the agent-agent lines).

    Same inputs and definitions (``p = p_B - p_A``, ``v = v_A - v_B``, ``R``, ``tau``,
    ``dt``; ``tau`` and ``dt`` may be numbers or symbols); every branch (cut-off
    circle, left / right leg, overlap with horizon ``dt``) is written with ``if_else``
    so the result is piecewise differentiable in the positions and velocities.  Inputs are
    2-vectors of ``SX``/``MX``/``DM`` (or numpy) and a scalar ``R``; returns ``(point, direction)``
    as 2x1 CasADi vectors.
    The overlap case's degenerate ``w = 0`` falls back to ``-p / |p|`` as in the
    numpy reference.
    """
    p = ca.vcat([rel_position[0], rel_position[1]])
    v = ca.vcat([rel_velocity[0], rel_velocity[1]])
    va = ca.vcat([own_velocity[0], own_velocity[1]])
    R = combined_radius
    tau = time_horizon
    dist_sq = ca.dot(p, p)
    R_sq = R * R

    # -- no overlap: cut-off circle or legs (horizon tau) --
    w = v - p / tau
    w_len_sq = ca.dot(w, w)
    dot1 = ca.dot(w, p)
    w_len = ca.sqrt(ca.fmax(w_len_sq, SQRT_EPS))
    unit_w = w / w_len
    dir_cut = ca.vcat([unit_w[1], -unit_w[0]])
    u_cut = (R / tau - w_len) * unit_w
    use_cut = ca.logic_and(dot1 < 0, dot1 * dot1 > R_sq * w_len_sq)

    leg = ca.sqrt(ca.fmax(dist_sq - R_sq, SQRT_EPS))
    safe_dsq = ca.fmax(dist_sq, SQRT_EPS)
    dir_left = ca.vcat([p[0] * leg - p[1] * R, p[0] * R + p[1] * leg]) / safe_dsq
    dir_right = -ca.vcat([p[0] * leg + p[1] * R, -p[0] * R + p[1] * leg]) / safe_dsq
    dir_leg = ca.if_else(_det(p, w) > 0, dir_left, dir_right)
    u_leg = ca.dot(v, dir_leg) * dir_leg - v

    dir_free = ca.if_else(use_cut, dir_cut, dir_leg)
    u_free = ca.if_else(use_cut, u_cut, u_leg)

    # -- overlap: cut-off circle of horizon dt --
    w2 = v - p / dt
    w2_len_sq = ca.dot(w2, w2)
    w2_len = ca.sqrt(ca.fmax(w2_len_sq, SQRT_EPS))
    p_len = ca.sqrt(safe_dsq)
    unit_w2 = ca.if_else(w2_len_sq > 1e-24, w2 / w2_len,
                         ca.if_else(dist_sq > 0, -p / p_len, ca.DM([1.0, 0.0])))
    dir_ovl = ca.vcat([unit_w2[1], -unit_w2[0]])
    u_ovl = (R / dt - w2_len) * unit_w2

    overlap = dist_sq <= R_sq
    direction = ca.if_else(overlap, dir_ovl, dir_free)
    u = ca.if_else(overlap, u_ovl, u_free)
    return va + 0.5 * u, direction


def make_orca_line_function() -> ca.Function:
    """``f(p, v, va, R, tau, dt) -> (point, direction)`` as a CasADi Function (tests, numerics)."""
    p, v, va = ca.SX.sym("p", 2), ca.SX.sym("v", 2), ca.SX.sym("va", 2)
    R, tau, dt = ca.SX.sym("R"), ca.SX.sym("tau"), ca.SX.sym("dt")
    point, direction = agent_orca_line_sym(p, v, va, R, tau, dt)
    return ca.Function("agent_orca_line", [p, v, va, R, tau, dt], [point, direction])


# ---------------------------------------------------------------------------------------------
# The NLP
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class OcpSettings:
    """Constants baked into one built NLP (validated by :class:`baselines.sicnav.SicnavConfig`)."""

    horizon: int = 4
    dt: float = 0.25
    # the defaults are those of envs.types.RobotLimits at dt = 0.25 s; SicnavConfig.ocp_settings derives them
    # from the scene's limits
    v_min: float = RobotLimits.v_min
    v_max: float = RobotLimits.v_max
    omega_max: float = RobotLimits.omega_max
    dv_max: float = RobotLimits.accel_max * 0.25  # per step (1.5 m/s^2 x 0.25 s)
    domega_max: float = RobotLimits.alpha_max * 0.25  # per step (pi rad/s^2 x 0.25 s)
    goal_weight: float = 1.0
    terminal_goal_weight: float = 100.0
    omega_weight: float = 0.1
    slack_weight_l1: float = 1e4
    slack_weight_l2: float = 1e6
    collision_buffer: float = 0.03  # the SICNav paper's 0.02 buffer + 0.01
    swept_collision: bool = True  # pedestrian discs on the swept motion of each step (the simulator's test)
    orca_time_horizon: float = 2.0
    orca_neighbor_dist: float = 10.0
    orca_radius_margin: float = 0.01
    orca_slack_weight: float = 1e4
    complementarity_relax: float = 1e-8
    complementarity: str = "fb"  # "fb": smoothed Fischer-Burmeister; "relaxed": g <= 0, lambda >= 0, -lambda g <= rho
    max_iter: int = 40
    tol: float = 1e-6
    #: "acceptable" = primal feasible (constraint violation), complementarity and objective settled for
    #: ``acceptable_iter`` iterations, whatever the dual infeasibility (the ORCA geometry has kinks).
    acceptable_constr_viol_tol: float = 1e-5
    acceptable_obj_change_tol: float = 1e-3
    acceptable_iter: int = 3
    #: an iterate left by the iteration cap is accepted when its constraint violation is below this
    accept_violation: float = 1e-4
    max_cpu_time: float = 1e6


class _Layout:
    """Named slices of a flat vector (decision variables or parameters)."""

    def __init__(self):
        self.size = 0
        self.slices: dict[str, tuple[slice, tuple]] = {}

    def add(self, name: str, shape: tuple) -> None:
        n = int(np.prod(shape)) if len(shape) else 1
        self.slices[name] = (slice(self.size, self.size + n), tuple(shape))
        self.size += n

    def view(self, vec, name: str):
        """The flat slice ``vec[name]`` (row-major order of its shape)."""
        sl, _ = self.slices[name]
        return vec[sl.start:sl.stop]

    def pack(self, values: dict) -> np.ndarray:
        out = np.zeros(self.size)
        for name, (sl, shape) in self.slices.items():
            if values.get(name) is not None and sl.stop > sl.start:
                out[sl] = np.asarray(values[name], dtype=np.float64).reshape(-1)
        return out

    def unpack(self, vec, name: str) -> np.ndarray:
        sl, shape = self.slices[name]
        return np.asarray(vec[sl], dtype=np.float64).reshape(shape)


@dataclass
class OcpResult:
    """One solve: the decision vector, the robot plan and the status."""

    x: np.ndarray
    controls: np.ndarray  # (K, 2) v, omega
    robot_xy: np.ndarray  # (K, 2) planned positions at steps 1..K
    ped_xy: np.ndarray  # (H, K, 2) predicted pedestrian positions at steps 1..K
    success: bool
    status: str
    iterations: int
    solve_ms: float
    solve_cpu_ms: float
    max_slack: float
    objective: float
    violation: float = 0.0  # largest constraint / bound violation of x
    capped: bool = False  # stopped by the iteration cap but accepted (violation <= accept_violation)


class SicnavOCP:
    """The SICNav NLP for ``n_humans`` pedestrians, ``n_segments`` static segment slots.

    ``human_model`` is ``"kkt"`` (bilevel: the pedestrians' ORCA QPs, with the robot as
    one of their neighbours, replaced by KKT conditions) or ``"given"`` (pedestrian
    positions are parameters).  ``n_ped_obstacle_lines`` is the number of static
    half-plane slots per pedestrian and KKT step.  Build once (a few hundred ms),
    then call :meth:`solve` with new parameters every step.
    """

    def __init__(self, settings: OcpSettings, n_humans: int, n_segments: int = 0, human_model: str = "kkt",
                 n_ped_obstacle_lines: int = 0, ped_lines: str = "symbolic", solver: str = "ipopt"):
        if human_model not in ("kkt", "given"):
            raise ValueError(f"human_model must be 'kkt' or 'given', got {human_model!r}")
        if ped_lines not in PED_LINE_MODES:
            raise ValueError(f"ped_lines must be one of {PED_LINE_MODES}, got {ped_lines!r}")
        self.frozen = ped_lines == "frozen"
        self.ped_lines = ped_lines
        if int(n_humans) < 0 or int(n_segments) < 0 or int(n_ped_obstacle_lines) < 0:
            raise ValueError("n_humans, n_segments and n_ped_obstacle_lines must be >= 0")
        self.s = settings
        self.H = int(n_humans)
        self.S = int(n_segments)
        self.M = int(n_ped_obstacle_lines) if human_model == "kkt" else 0
        self.K = int(settings.horizon)
        self.human_model = human_model
        self.kkt = human_model == "kkt" and self.H > 0 and self.K > 1
        self.L = self.H + self.M  # half-planes per pedestrian: H-1 others + robot + M static
        t0 = time.perf_counter()
        self._build(solver)
        self.build_s = time.perf_counter() - t0

    # -- layout ---------------------------------------------------------------------------
    def _layouts(self):
        H, K, S, M, L = self.H, self.K, self.S, self.M, self.L
        P = _Layout()
        P.add("x0", (5,))  # x, y, theta, v, omega (current)
        P.add("goal", (2,))
        P.add("r_robot", (1,))
        P.add("ped_r", (H,))
        P.add("seg", (S, 5))  # ax, ay, bx, by, active
        P.add("ped_p0", (H, 2))  # current positions
        if self.human_model == "kkt":
            P.add("ped_vel0", (H, 2))  # step-0 ORCA velocities (numeric, plan independent)
            P.add("ped_goal", (H, 2))
            P.add("ped_vmax", (H,))
            P.add("ped_olines", (H, max(K - 1, 0), M, 5))  # qx, qy, dx, dy, active
            if self.frozen:
                P.add("ped_plines", (H, max(K - 1, 0), max(H - 1, 0), 5))  # frozen pedestrian-pedestrian lines
        else:
            P.add("ped_traj", (H, K, 2))
        X = _Layout()
        X.add("u", (K, 2))
        X.add("s_disc", (K, H))
        X.add("s_seg", (K, S))
        if self.kkt:
            X.add("hv", (H, K - 1, 2))  # pedestrian velocities at steps 1..K-1
            X.add("hxi", (H, K - 1))
            X.add("hmu", (H, K - 1))
            X.add("hlam", (H, K - 1, L))
        return P, X

    # -- build ----------------------------------------------------------------------------
    def _build(self, solver: str):
        s = self.s
        H, K, S, M, L = self.H, self.K, self.S, self.M, self.L
        dt = float(s.dt)
        self.P, self.X = P, X = self._layouts()
        p = ca.SX.sym("p", P.size)
        x = ca.SX.sym("x", X.size)

        def pv(name):
            return P.view(p, name)

        def xv(name):
            return X.view(x, name)

        x0 = pv("x0")
        goal = pv("goal")
        r_robot = pv("r_robot")[0]
        ped_r = pv("ped_r")
        seg = pv("seg")
        u = xv("u")
        s_disc = xv("s_disc")
        s_seg = xv("s_seg")

        # robot rollout (single shooting; K is small)
        rx, ry, rth = x0[0], x0[1], x0[2]
        robot_pos, robot_vel = [], []  # steps 1..K
        for k in range(K):
            vk, wk = u[2 * k], u[2 * k + 1]
            rth = rth + dt * wk
            rx = rx + dt * vk * ca.cos(rth)
            ry = ry + dt * vk * ca.sin(rth)
            robot_pos.append(ca.vcat([rx, ry]))
            robot_vel.append(ca.vcat([vk * ca.cos(rth), vk * ca.sin(rth)]))

        g, lbg, ubg = [], [], []

        def add(expr, lo, hi):
            g.append(expr)
            lbg.append(lo)
            ubg.append(hi)

        # input change limits (hard, linear)
        for k in range(K):
            vprev = x0[3] if k == 0 else u[2 * (k - 1)]
            wprev = x0[4] if k == 0 else u[2 * (k - 1) + 1]
            add(u[2 * k] - vprev, -s.dv_max, s.dv_max)
            add(u[2 * k + 1] - wprev, -s.domega_max, s.domega_max)

        # pedestrian positions at steps 1..K
        ped_pos = [[None] * K for _ in range(H)]
        g_kkt = []
        if self.human_model == "given":
            traj = pv("ped_traj")
            for i in range(H):
                for k in range(K):
                    b = (i * K + k) * 2
                    ped_pos[i][k] = ca.vcat([traj[b], traj[b + 1]])
        else:
            p0 = pv("ped_p0")
            vel0 = pv("ped_vel0")
            pgoal = pv("ped_goal")
            vmax = pv("ped_vmax")
            olines = pv("ped_olines")
            plines = pv("ped_plines") if self.frozen else None
            hv = xv("hv") if self.kkt else None
            hxi = xv("hxi") if self.kkt else None
            hmu = xv("hmu") if self.kkt else None
            hlam = xv("hlam") if self.kkt else None
            ped_vel = [[None] * K for _ in range(H)]  # velocity used over step k -> k+1
            for i in range(H):
                ped_vel[i][0] = ca.vcat([vel0[2 * i], vel0[2 * i + 1]])
                ped_pos[i][0] = ca.vcat([p0[2 * i], p0[2 * i + 1]]) + dt * ped_vel[i][0]
                for k in range(1, K):
                    b = (i * (K - 1) + (k - 1)) * 2
                    ped_vel[i][k] = ca.vcat([hv[b], hv[b + 1]])
            for i in range(H):
                for k in range(1, K):
                    ped_pos[i][k] = ped_pos[i][k - 1] + dt * ped_vel[i][k]
            # KKT blocks: pedestrian i chooses its velocity at step k (k = 1..K-1), seeing the
            # state at step k: positions ped_pos[.][k-1] and robot_pos[k-1], current velocities
            # ped_vel[.][k-1] and robot_vel[k-1].
            tau = float(s.orca_time_horizon)
            nd_sq = float(s.orca_neighbor_dist) ** 2
            margin = float(s.orca_radius_margin)
            w_xi = float(s.orca_slack_weight)
            rho = float(s.complementarity_relax)
            for i in range(H) if self.kkt else []:
                for k in range(1, K):
                    j_kk = i * (K - 1) + (k - 1)
                    v = ped_vel[i][k]
                    xi = hxi[j_kk]
                    mu = hmu[j_kk]
                    lam = [hlam[j_kk * L + li] for li in range(L)]
                    pi_k = ped_pos[i][k - 1]
                    vi_k = ped_vel[i][k - 1]
                    others = []
                    gl, grad = [], []
                    for j in range(H):
                        if j == i:
                            continue
                        if self.frozen:
                            jj = j if j < i else j - 1
                            b = ((j_kk * (H - 1)) + jj) * 5
                            qx, qy, dx, dy, act = (plines[b + c] for c in range(5))
                            val = dx * (qy - v[1]) - dy * (qx - v[0]) - xi
                            gl.append(act * val + (1 - act) * INACTIVE_G)
                            grad.append((act * dy, -act * dx))
                        else:
                            others.append((ped_pos[j][k - 1], ped_vel[j][k - 1], ped_r[j]))
                    others.append((robot_pos[k - 1], robot_vel[k - 1], r_robot))
                    for (pj, vj, rj) in others:
                        rel_p = pj - pi_k
                        q, d = agent_orca_line_sym(rel_p, vi_k - vj, vi_k, ped_r[i] + rj + 2 * margin, tau, dt)
                        val = d[0] * (q[1] - v[1]) - d[1] * (q[0] - v[0]) - xi
                        gl.append(ca.if_else(ca.dot(rel_p, rel_p) < nd_sq, val, INACTIVE_G))
                        grad.append((d[1], -d[0]))
                    for m in range(M):
                        b = (j_kk * M + m) * 5
                        qx, qy, dx, dy, act = (olines[b + c] for c in range(5))
                        val = dx * (qy - v[1]) - dy * (qx - v[0])
                        gl.append(act * val + (1 - act) * INACTIVE_G)
                        grad.append((act * dy, -act * dx))
                    dgoal = ca.vcat([pgoal[2 * i], pgoal[2 * i + 1]]) - ped_pos[i][k - 1]
                    vpref = dgoal / ca.fmax(ca.sqrt(ca.dot(dgoal, dgoal) + SQRT_EPS), 1.0)
                    # stationarity
                    sx = 2 * (v[0] - vpref[0]) + 2 * mu * v[0]
                    sy = 2 * (v[1] - vpref[1]) + 2 * mu * v[1]
                    for li in range(L):
                        sx = sx + lam[li] * grad[li][0]
                        sy = sy + lam[li] * grad[li][1]
                    add(sx, 0.0, 0.0)
                    add(sy, 0.0, 0.0)
                    add(2 * w_xi * xi - ca.sum1(ca.vcat(lam[:H])), 0.0, 0.0)
                    gspeed = ca.dot(v, v) - vmax[i] ** 2
                    pairs = list(zip(lam, gl)) + [(mu, gspeed)]
                    if s.complementarity == "fb":
                        # smoothed Fischer-Burmeister: a + b = sqrt(a^2 + b^2 + 2 rho) <=> a, b > 0, a b = rho
                        for lam_l, g_l in pairs:
                            add(lam_l - g_l - ca.sqrt(lam_l ** 2 + g_l ** 2 + 2 * rho), 0.0, 0.0)
                    else:
                        for lam_l, g_l in pairs:
                            add(g_l, -ca.inf, 0.0)
                        for lam_l, g_l in pairs:
                            add(-lam_l * g_l, -ca.inf, rho)
                    g_kkt.append(gl)

        # collision constraints (soft)
        buf = float(s.collision_buffer)
        p_start = pv("ped_p0")
        for k in range(K):
            for i in range(H):
                r1 = robot_pos[k] - ped_pos[i][k]
                if s.swept_collision:
                    # the simulator's test: both move on straight lines over the step, so the smallest
                    # distance is from the origin to the segment r0 -> r1 of relative positions
                    rp0 = ca.vcat([x0[0], x0[1]]) if k == 0 else robot_pos[k - 1]
                    pp0 = ca.vcat([p_start[2 * i], p_start[2 * i + 1]]) if k == 0 else ped_pos[i][k - 1]
                    r0 = rp0 - pp0
                    dr = r1 - r0
                    t = ca.fmin(ca.fmax(-ca.dot(r0, dr) / ca.fmax(ca.dot(dr, dr), 1e-12), 0.0), 1.0)
                    dp = r0 + t * dr
                else:
                    dp = r1
                add(ca.dot(dp, dp) - (r_robot + ped_r[i] + buf) ** 2 + s_disc[k * H + i], 0.0, ca.inf)
            for j in range(S):
                a = ca.vcat([seg[5 * j], seg[5 * j + 1]])
                b = ca.vcat([seg[5 * j + 2], seg[5 * j + 3]])
                act = seg[5 * j + 4]
                ab = b - a
                t = ca.fmin(ca.fmax(ca.dot(robot_pos[k] - a, ab) / ca.fmax(ca.dot(ab, ab), 1e-12), 0.0), 1.0)
                dvec = robot_pos[k] - a - t * ab
                clear = ca.dot(dvec, dvec) - (r_robot + buf) ** 2
                add(act * clear + (1 - act) * 1.0 + s_seg[k * S + j], 0.0, ca.inf)

        # objective
        J = 0
        for k in range(K):
            wq = s.terminal_goal_weight if k == K - 1 else s.goal_weight
            e = robot_pos[k] - goal
            J = J + 0.5 * wq * ca.dot(e, e) + 0.5 * s.omega_weight * u[2 * k + 1] ** 2
        slacks = ca.vcat([s_disc, s_seg])
        if slacks.numel():
            J = J + s.slack_weight_l1 * ca.sum1(slacks) + s.slack_weight_l2 * ca.sumsqr(slacks)

        G = ca.vcat(g)
        self.lbg = np.asarray(lbg, dtype=np.float64)
        self.ubg = np.asarray(ubg, dtype=np.float64)
        lbx = np.full(X.size, -np.inf)
        ubx = np.full(X.size, np.inf)
        sl = X.slices["u"][0]
        lbx[sl.start:sl.stop:2], ubx[sl.start:sl.stop:2] = s.v_min, s.v_max
        lbx[sl.start + 1:sl.stop:2], ubx[sl.start + 1:sl.stop:2] = -s.omega_max, s.omega_max
        # lambda, mu >= 0 is implied by the Fischer-Burmeister equation; bounds only for "relaxed"
        duals = ("hmu", "hlam") if self.kkt and s.complementarity == "relaxed" else ()
        for name in ("s_disc", "s_seg") + duals:
            sl = X.slices[name][0]
            lbx[sl] = 0.0
        self.lbx, self.ubx = lbx, ubx
        self.n_x, self.n_g, self.n_p = X.size, int(G.numel()), P.size

        opts = {"print_time": False, "error_on_fail": False}
        if solver == "ipopt":
            opts["ipopt"] = {
                "print_level": 0, "max_iter": int(s.max_iter), "tol": float(s.tol),
                "acceptable_tol": 1e8, "acceptable_dual_inf_tol": 1e10,
                "acceptable_constr_viol_tol": float(s.acceptable_constr_viol_tol),
                "acceptable_compl_inf_tol": 1e-3, "acceptable_obj_change_tol": float(s.acceptable_obj_change_tol),
                "acceptable_iter": int(s.acceptable_iter),
                "max_cpu_time": float(s.max_cpu_time), "sb": "yes", "linear_solver": "mumps",
                "mu_strategy": "adaptive",
            }
        else:
            raise ValueError(f"solver must be 'ipopt', got {solver!r}")
        self.solver = ca.nlpsol("sicnav", solver, {"x": x, "p": p, "f": J, "g": G}, opts)
        ped_flat = [ped_pos[i][k] for i in range(H) for k in range(K)]
        self._traj = ca.Function("traj", [x, p], [ca.hcat(robot_pos).T,
                                                   ca.hcat(ped_flat).T if ped_flat else ca.DM.zeros(0, 2)])
        self._slack_fn = ca.Function("slack", [x], [ca.mmax(slacks) if slacks.numel() else ca.DM(0.0)])
        self._g_fn = ca.Function("g", [x, p], [G])

    # -- solve ----------------------------------------------------------------------------
    def trajectories(self, x: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Robot positions (K, 2) and pedestrian positions (H, K, 2) at steps 1..K for a decision vector."""
        r, h = self._traj(x, p)
        return np.asarray(r).reshape(self.K, 2), np.asarray(h).reshape(self.H, self.K, 2)

    def solve(self, params: np.ndarray, x_init: np.ndarray, fixed_controls: Optional[np.ndarray] = None
              ) -> OcpResult:
        """Solve from the primal guess ``x_init``.  ``fixed_controls (K, 2)`` pins the robot plan (tests)."""
        lbx, ubx = self.lbx, self.ubx
        if fixed_controls is not None:
            lbx, ubx = lbx.copy(), ubx.copy()
            sl = self.X.slices["u"][0]
            lbx[sl] = ubx[sl] = np.asarray(fixed_controls, dtype=np.float64).reshape(-1)
        x_init = np.clip(np.asarray(x_init, dtype=np.float64), lbx, ubx)
        t0, c0 = time.perf_counter(), time.process_time()
        sol = self.solver(x0=x_init, p=params, lbx=lbx, ubx=ubx, lbg=self.lbg, ubg=self.ubg)
        ms, cpu_ms = 1e3 * (time.perf_counter() - t0), 1e3 * (time.process_time() - c0)
        st = self.solver.stats()
        status = str(st.get("return_status", ""))
        x = np.asarray(sol["x"], dtype=np.float64).reshape(-1)
        violation = self.violation(x, params, lbx, ubx)
        converged = status in ("Solve_Succeeded", "Solved_To_Acceptable_Level")
        capped = not converged and violation <= self.s.accept_violation
        ok = (converged or capped) and bool(np.all(np.isfinite(x)))
        robot_xy, ped_xy = self.trajectories(x, params)
        return OcpResult(x=x, controls=self.X.unpack(x, "u"), robot_xy=robot_xy, ped_xy=ped_xy, success=ok,
                         status=status, iterations=int(st.get("iter_count", -1)), solve_ms=ms, solve_cpu_ms=cpu_ms,
                         max_slack=float(self._slack_fn(x)), objective=float(sol["f"]), violation=violation,
                         capped=bool(capped))

    def violation(self, x: np.ndarray, params: np.ndarray, lbx=None, ubx=None) -> float:
        """Largest violation of the constraints and bounds at ``x`` (inf when not finite)."""
        lbx = self.lbx if lbx is None else lbx
        ubx = self.ubx if ubx is None else ubx
        g = np.asarray(self._g_fn(x, params), dtype=np.float64).reshape(-1)
        if not (np.all(np.isfinite(g)) and np.all(np.isfinite(x))):
            return math.inf
        viol = 0.0
        if g.size:
            viol = max(viol, float(np.max(np.maximum(self.lbg - g, 0.0))), float(np.max(np.maximum(g - self.ubg, 0.0))))
        if x.size:
            viol = max(viol, float(np.max(np.maximum(lbx - x, 0.0))), float(np.max(np.maximum(x - ubx, 0.0))))
        return viol


class NumericOrcaLines:
    """All pairwise ORCA half-planes of a crowd at once, evaluated with :func:`agent_orca_line_sym`.

    ``__call__(pos [n, 2], vel [n, 2], radii [n])`` returns ``[n, n-1, 5]`` rows
    ``(qx, qy, dx, dy, active)`` for agent ``i`` and every other agent ``j`` in index
    order (``j != i``); ``active`` is 1 when ``|p_j - p_i| < neighbor_dist``.  Radii are
    physical, ``radius_margin`` is added to each (as :func:`envs.orca.orca_velocities`).
    """

    def __init__(self, time_horizon: float, dt: float, neighbor_dist: float, radius_margin: float):
        self.tau, self.dt = float(time_horizon), float(dt)
        self.nd_sq = float(neighbor_dist) ** 2
        self.margin = float(radius_margin)
        p, v, va = ca.SX.sym("p", 2), ca.SX.sym("v", 2), ca.SX.sym("va", 2)
        R = ca.SX.sym("R")
        q, d = agent_orca_line_sym(p, v, va, R, self.tau, self.dt)
        self._f = ca.Function("orca_line", [p, v, va, R], [ca.vcat([q, d])])
        self._maps: dict[int, ca.Function] = {}

    def __call__(self, pos: np.ndarray, vel: np.ndarray, radii: np.ndarray) -> np.ndarray:
        n = pos.shape[0]
        out = np.zeros((n, max(n - 1, 0), 5))
        if n < 2:
            return out
        ii, jj = np.nonzero(~np.eye(n, dtype=bool))  # row-major: for each i, j != i ascending
        m = ii.shape[0]
        if m not in self._maps:
            self._maps[m] = self._f.map(m)
        rel_p = pos[jj] - pos[ii]
        rel_v = vel[ii] - vel[jj]
        R = radii[ii] + radii[jj] + 2 * self.margin
        res = np.asarray(self._f_map(m)(rel_p.T, rel_v.T, vel[ii].T, R[None, :])).T  # (m, 4)
        act = (np.sum(rel_p ** 2, axis=1) < self.nd_sq).astype(np.float64)
        out.reshape(m, 5)[:, :4] = res
        out.reshape(m, 5)[:, 4] = act
        return out

    def _f_map(self, m: int) -> ca.Function:
        return self._maps[m]

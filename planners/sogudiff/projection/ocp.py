"""SoGuDiff feasibility projection: the soft-constrained OCP of paper eq. (3).

Paper Sec. IV-C, eq. (3); exact constants from sogudiff-facts section 6.

The selected candidate tau* (32 ego-frame waypoints, index 0 forced to the origin)
is tracked by a unicycle under actuation limits and soft clearance constraints::

    min  sum_{k=0}^{N-1} 1/2 (Q_pos ||p_k - p*_k||^2 + R ||u_k||^2) + 1/2 Q_N ||p_N - p*_N||^2
         + sum_{k=1}^{N} sum_j (z xi_kj + 1/2 Z xi_kj^2)
    s.t. x_{k+1} = F(x_k, u_k)                 (RK4, 2 steps per 0.05 s interval)
         x_0 = (0, 0, 0, v0, w0)               (ego frame, hard)
         0 <= v_k <= 1, |w_k| <= pi, |a_k| <= 1.5, |alpha_k| <= pi
         ||p_k - o_kj||^2 - r_j^2 + xi_kj >= 0,  xi_kj >= 0

with state x = (p_x, p_y, theta, v, omega), control u = (a, alpha), N = 31
intervals, Q_pos = 100, R = 0.01, Q_N = 1, z = 1e4, Z = 10 (the acados LINEAR_LS
form of facts 6.2, hence the factors 1/2), and 30 obstacle slots: the 10 nearest
pedestrians propagated at constant velocity, o_kj = o_0j + k dt v_j, and the 20
nearest occupied map cells (static), all with the centre-to-centre clearance
r = 0.65 m (unused slots r = 0).  Constraints are imposed at nodes 1..N (the
paper's sum over t = 1..T; node 0 is fixed).

Solvers (``ProjectionConfig.solver``)
-------------------------------------
* ``"gn_sqp"`` (default): our own Gauss-Newton SQP with a fixed budget of 5
  full-step iterations from the candidate warm start, as the paper's acados
  setting (SQP, Gauss-Newton Hessian, HPIPM-style stage-wise QP, tol 1e-3).
  Multiple shooting; each QP keeps the stage structure and is solved by a
  Mehrotra primal-dual interior-point method whose Newton systems are LQ problems
  solved by a Riccati recursion (O(N) per iteration; the slacks and inequality
  multipliers are eliminated in closed form, the clearance rows of a node add a
  2 x 2 block to its position Hessian).  Clearance rows that no trajectory within
  the speed and acceleration limits can reach (|o_kj| > D(t_k) + r, D the largest
  distance coverable from v0 by t_k) are left out: they are redundant constraints of
  the NLP.  Everything runs in one numba kernel; the RK4 Jacobians are
  hand-derived and checked against CasADi in the tests.
* ``"ipopt"``: the same NLP (multiple shooting, explicit slacks) in CasADi SX,
  built once per instance, solved by IPOPT to convergence.  The reference.
* ``"sqpmethod"``: the same NLP through CasADi's ``sqpmethod`` with OSQP and the
  constant Gauss-Newton Hessian of the objective (``hess_lag``), 5 iterations.

The CasADi variants are two orders of magnitude slower at this size (930 slacks);
``python -m bench.perf.projection`` prints the distribution per variant.

Acceptance (facts 6.4): solver status OK or iteration budget reached, the
penetration depth r - sqrt(max(r^2 - max_slack, 0)) <= 0.1 m with max_slack the
largest constraint violation max(0, r^2 - d^2) (m^2) over the returned nodes, and
the largest node deviation ||p_k - p*_k|| (k >= 1) <= 5 m.  Otherwise a controlled
stop (:func:`controlled_stop`).  The returned states are the RK4 rollout of the
optimised controls from x0, so they are dynamically consistent by construction
and the acceptance check is on the trajectory the robot would actually follow.

Action extraction (facts 6.5): interpolate the projected states at t = 0.25 s
(node 5), command (v, omega) clipped to the limits and to the per-step rate
limits.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Optional, Union

import numpy as np
from numba import njit

__all__ = [
    "ProjectionConfig", "ProjectionResult", "FeasibilityProjection", "extract_action", "controlled_stop",
    "projected_command", "nearest_static_cells", "nearest_pedestrians", "warm_start_from_reference",
    "obstacle_tracks", "rk4_rollout", "rk4_interval_jacobian", "SOLVERS",
]

#: Solver variants understood by :class:`FeasibilityProjection`.
SOLVERS = ("gn_sqp", "ipopt", "sqpmethod")

NX = 5  # (p_x, p_y, theta, v, omega)
NU = 2  # (a, alpha)


# ---------------------------------------------------------------------------------------------
# configuration and result
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ProjectionConfig:
    """All constants of the projection OCP (facts 6.1-6.5) and the solver choice."""

    horizon_intervals: int = 31  # N = T - 1
    dt: float = 0.05
    rk4_steps: int = 2  # RK4 sub-steps per interval
    q_pos: float = 100.0  # W = diag(100, 100, 0.01, 0.01)
    r_control: float = 0.01
    q_terminal: float = 1.0  # W_N = diag(1, 1)
    slack_l1: float = 1e4  # z
    slack_l2: float = 10.0  # Z
    v_min: float = 0.0
    v_max: float = 1.0
    omega_max: float = math.pi
    accel_max: float = 1.5
    alpha_max: float = math.pi
    num_pedestrian_slots: int = 10
    num_static_slots: int = 20
    clearance: float = 0.65  # centre-to-centre, 0.5 * 1.3
    max_penetration: float = 0.1  # m
    max_deviation: float = 5.0  # m
    use_projection: bool = True  # False: the "no projection" ablation (raw candidate)
    solver: str = "gn_sqp"
    max_sqp_iters: int = 5
    sqp_tol: float = 1e-3
    qp_max_iters: int = 50
    qp_tol: float = 1e-8
    ipopt_tol: float = 1e-8
    ipopt_max_iters: int = 500

    def __post_init__(self):
        ints = {"horizon_intervals": 1, "rk4_steps": 1, "num_pedestrian_slots": 0, "num_static_slots": 0,
                "max_sqp_iters": 1, "qp_max_iters": 1, "ipopt_max_iters": 1}
        for name, lo in ints.items():
            val = getattr(self, name)
            if isinstance(val, bool) or not isinstance(val, (int, np.integer)) or val < lo:
                raise ValueError(f"ProjectionConfig.{name} must be an integer >= {lo}, got {val!r}")
        positive = ("dt", "q_pos", "r_control", "q_terminal", "slack_l2", "v_max", "omega_max", "accel_max",
                    "alpha_max", "clearance", "max_penetration", "max_deviation", "sqp_tol", "qp_tol", "ipopt_tol")
        for name in positive:
            val = getattr(self, name)
            if not isinstance(val, (int, float, np.floating)) or not np.isfinite(val) or val <= 0:
                raise ValueError(f"ProjectionConfig.{name} must be a positive finite number, got {val!r}")
        if not np.isfinite(self.slack_l1) or self.slack_l1 < 0:
            raise ValueError(f"ProjectionConfig.slack_l1 must be a finite number >= 0, got {self.slack_l1!r}")
        if not np.isfinite(self.v_min) or self.v_min >= self.v_max:
            raise ValueError(f"ProjectionConfig.v_min must be finite and < v_max={self.v_max}, got {self.v_min!r}")
        if self.solver not in SOLVERS:
            raise ValueError(f"ProjectionConfig.solver must be one of {SOLVERS}, got {self.solver!r}")

    @property
    def num_nodes(self) -> int:
        return self.horizon_intervals + 1

    @property
    def num_slots(self) -> int:
        return self.num_pedestrian_slots + self.num_static_slots


@dataclass(frozen=True)
class ProjectionResult:
    """Outcome of one projection solve.

    ``states[N+1, 5]`` (x, y, theta, v, omega) at t = k dt in the ego frame, ``controls[N, 2]``
    (a, alpha).  ``reason`` is "ok", "no_projection", or why the solution was rejected.
    ``max_penetration`` (m) and ``max_deviation`` (m) are the acceptance quantities,
    ``max_slack`` (m^2) the largest clearance violation, ``status`` the solver's own word.
    """

    states: np.ndarray
    controls: np.ndarray
    accepted: bool
    reason: str
    max_penetration: float
    max_deviation: float
    solve_ms: float
    iterations: int
    max_slack: float = 0.0
    status: str = ""
    objective: float = float("nan")
    reference: Optional[np.ndarray] = field(default=None, repr=False)


# ---------------------------------------------------------------------------------------------
# dynamics: RK4 with hand-derived sensitivities (numba)
# ---------------------------------------------------------------------------------------------
@njit(cache=True)
def _f_and_jac(y, u, Dy, k, Dk):
    """k = f(y, u) for the unicycle and Dk = df/dy Dy + df/du [0 | I] (Dy is 5 x 7)."""
    th = y[2]
    v = y[3]
    c = math.cos(th)
    s = math.sin(th)
    k[0] = v * c
    k[1] = v * s
    k[2] = y[4]
    k[3] = u[0]
    k[4] = u[1]
    for j in range(NX + NU):
        Dk[0, j] = -v * s * Dy[2, j] + c * Dy[3, j]
        Dk[1, j] = v * c * Dy[2, j] + s * Dy[3, j]
        Dk[2, j] = Dy[4, j]
        Dk[3, j] = 0.0
        Dk[4, j] = 0.0
    Dk[3, NX] = 1.0
    Dk[4, NX + 1] = 1.0


@njit(cache=True)
def _rk4_interval(x, u, dt, nsub, xn, D):
    """One shooting interval: nsub RK4 steps from x under constant u.

    Writes the end state to ``xn`` and its Jacobian [dxn/dx | dxn/du] (5 x 7) to ``D``.
    """
    h = dt / nsub
    y = x.copy()
    for i in range(NX):
        for j in range(NX + NU):
            D[i, j] = 0.0
        D[i, i] = 1.0
    k1 = np.empty(NX)
    k2 = np.empty(NX)
    k3 = np.empty(NX)
    k4 = np.empty(NX)
    D1 = np.empty((NX, NX + NU))
    D2 = np.empty((NX, NX + NU))
    D3 = np.empty((NX, NX + NU))
    D4 = np.empty((NX, NX + NU))
    yt = np.empty(NX)
    Dt = np.empty((NX, NX + NU))
    for _ in range(nsub):
        _f_and_jac(y, u, D, k1, D1)
        for i in range(NX):
            yt[i] = y[i] + 0.5 * h * k1[i]
            for j in range(NX + NU):
                Dt[i, j] = D[i, j] + 0.5 * h * D1[i, j]
        _f_and_jac(yt, u, Dt, k2, D2)
        for i in range(NX):
            yt[i] = y[i] + 0.5 * h * k2[i]
            for j in range(NX + NU):
                Dt[i, j] = D[i, j] + 0.5 * h * D2[i, j]
        _f_and_jac(yt, u, Dt, k3, D3)
        for i in range(NX):
            yt[i] = y[i] + h * k3[i]
            for j in range(NX + NU):
                Dt[i, j] = D[i, j] + h * D3[i, j]
        _f_and_jac(yt, u, Dt, k4, D4)
        for i in range(NX):
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            for j in range(NX + NU):
                D[i, j] += h / 6.0 * (D1[i, j] + 2.0 * D2[i, j] + 2.0 * D3[i, j] + D4[i, j])
    for i in range(NX):
        xn[i] = y[i]


@njit(cache=True)
def _rollout(x0, U, dt, nsub):
    N = U.shape[0]
    X = np.empty((N + 1, NX))
    X[0] = x0
    D = np.empty((NX, NX + NU))
    for k in range(N):
        _rk4_interval(X[k], U[k], dt, nsub, X[k + 1], D)
    return X


def rk4_rollout(x0, controls, dt: float = 0.05, rk4_steps: int = 2) -> np.ndarray:
    """States ``[N+1, 5]`` of the unicycle from ``x0`` under ``controls [N, 2]`` (RK4, ``rk4_steps`` per interval)."""
    x0 = np.ascontiguousarray(x0, dtype=np.float64).reshape(NX)
    U = np.ascontiguousarray(controls, dtype=np.float64).reshape(-1, NU)
    return _rollout(x0, U, float(dt), int(rk4_steps))


def rk4_interval_jacobian(x, u, dt: float = 0.05, rk4_steps: int = 2):
    """(x_next [5], A [5, 5], B [5, 2]) of one shooting interval (exposed for the CasADi cross-check)."""
    xn = np.empty(NX)
    D = np.empty((NX, NX + NU))
    _rk4_interval(np.asarray(x, dtype=np.float64).copy(), np.asarray(u, dtype=np.float64).copy(),
                  float(dt), int(rk4_steps), xn, D)
    return xn, D[:, :NX].copy(), D[:, NX:].copy()


# ---------------------------------------------------------------------------------------------
# stage-wise QP: Mehrotra primal-dual interior point with a Riccati recursion (numba)
# ---------------------------------------------------------------------------------------------
@njit(cache=True)
def _step_to_boundary(t, dtv, lam, dl, a):
    for i in range(t.shape[0]):
        if dtv[i] < 0.0:
            r = -t[i] / dtv[i]
            if r < a:
                a = r
        if dl[i] < 0.0:
            r = -lam[i] / dl[i]
            if r < a:
                a = r
    return a


@njit(cache=True)
def _qp_ipm(A, B, dfc, wpos, eref, r_ctrl, ubar, lbu, ubu, lbx, ubx, rk, rG, rh, z, Z, max_iter, tol,
            du, dx, s, mu0=1.0, tmin=1e-2):
    """Solve the SQP subproblem (the QP of one Gauss-Newton iteration) in stage-wise form.

        min  sum_{k=1}^{N} 1/2 wpos_k ||eref_k + dp_k||^2 + sum_{k=0}^{N-1} 1/2 r ||ubar_k + du_k||^2
             + sum_i (z s_i + 1/2 Z s_i^2)
        s.t. dx_{k+1} = A_k dx_k + B_k du_k + dfc_k,  dx_0 = 0
             lbu_k <= du_k <= ubu_k,  lbx_k <= dx_k[3:5] <= ubx_k (k = 1..N)
             rh_i + rG_i . dp_{rk_i} + s_i >= 0,  s_i >= 0      (soft clearance rows)

    with dp_k = dx_k[0:2] and eref_k = p_bar_k - p*_k.  Iterates satisfy the dynamics
    exactly (start: the defect rollout; Newton steps: zero-defect rollouts), so the
    interior-point method works in the controls and slacks; every Newton system is an
    LQ problem solved by a backward Riccati recursion (O(N) per iteration) after the
    inequality multipliers and the slacks (diagonal blocks) are eliminated.  The
    clearance rows of a node add a 2 x 2 block to that node's position Hessian.

    Writes du [N, 2], dx [N+1, 5], s [p]; returns (iterations, status) with status 0 =
    converged, 1 = iteration cap, 2 = numerical failure.
    """
    N = A.shape[0]
    p = rk.shape[0]
    # constraint blocks (all as c(y) - t = 0, t >= 0): ul [N,2], uu [N,2], xl [N,2], xu [N,2] (node k+1),
    # soft rows [p], slack positivity [p]
    m = 8 * N + 2 * p
    oUL, oUU, oXL, oXU, o5, o6 = 0, 2 * N, 4 * N, 6 * N, 8 * N, 8 * N + p
    # --- initial point: du = 0 (clipped), dx = defect rollout, s = max(0, -row) ---------------
    for k in range(N):
        for j in range(NU):
            du[k, j] = min(max(0.0, lbu[k, j]), ubu[k, j])
    for j in range(NX):
        dx[0, j] = 0.0
    for k in range(N):
        for r in range(NX):
            acc = dfc[k, r]
            for mm in range(NX):
                acc += A[k, r, mm] * dx[k, mm]
            for mm in range(NU):
                acc += B[k, r, mm] * du[k, mm]
            dx[k + 1, r] = acc
    for i in range(p):
        kk = rk[i]
        c = rh[i] + rG[i, 0] * dx[kk, 0] + rG[i, 1] * dx[kk, 1]
        s[i] = -c if c < 0.0 else 0.0
    cval = np.empty(m)
    t = np.empty(m)
    lam = np.empty(m)

    def constraint_values():
        for k in range(N):
            for j in range(NU):
                cval[oUL + 2 * k + j] = du[k, j] - lbu[k, j]
                cval[oUU + 2 * k + j] = ubu[k, j] - du[k, j]
                cval[oXL + 2 * k + j] = dx[k + 1, 3 + j] - lbx[k, j]
                cval[oXU + 2 * k + j] = ubx[k, j] - dx[k + 1, 3 + j]
        for i in range(p):
            kk = rk[i]
            cval[o5 + i] = rh[i] + rG[i, 0] * dx[kk, 0] + rG[i, 1] * dx[kk, 1] + s[i]
            cval[o6 + i] = s[i]

    constraint_values()
    for i in range(m):
        t[i] = max(cval[i], tmin)
        lam[i] = mu0 / t[i]
    for i in range(p):
        lam[o6 + i] = max(z + Z * s[i] - lam[o5 + i], mu0)
        t[o6 + i] = max(s[i], mu0 / lam[o6 + i])

    w = np.empty(m)
    rp = np.empty(m)
    rc = np.empty(m)
    v = np.empty(m)
    dtv = np.empty(m)
    dl = np.empty(m)
    dta = np.empty(m)
    dla = np.empty(m)
    Lx = np.zeros((N + 1, NX))
    Lu = np.zeros((N, NU))
    Ls = np.empty(p)
    Sd = np.empty(p)
    wt5 = np.empty(p)
    Qt = np.zeros((N + 1, NX, NX))
    Rt = np.zeros((N, NU, NU))
    P = np.zeros((NX, NX))
    PA = np.zeros((NX, NX))
    Kfb = np.zeros((N, NU, NX))
    Rinv = np.zeros((N, NU, NU))
    Rux = np.zeros((N, NU, NX))
    bx = np.zeros((N + 1, NX))
    bu = np.zeros((N, NU))
    bs = np.empty(p)
    pv = np.zeros(NX)
    pn = np.zeros(NX)
    kff = np.zeros((N, NU))
    Dx = np.zeros((N + 1, NX))
    Du = np.zeros((N, NU))
    Ds = np.empty(p)
    lamhat = np.zeros(NX)
    lamtmp = np.zeros(NX)
    gscale = max(1.0, z)
    status = 1
    nit = max_iter
    for it in range(max_iter):
        # --- residuals ---------------------------------------------------------------------
        constraint_values()
        mu = 0.0
        rpn = 0.0
        for i in range(m):
            rp[i] = cval[i] - t[i]
            rpn = max(rpn, abs(rp[i]))
            mu += t[i] * lam[i]
        mu /= m
        # Lagrangian gradients per stage: L = cost - lam' c
        for k in range(N + 1):
            for r in range(NX):
                Lx[k, r] = 0.0
        for k in range(1, N + 1):
            Lx[k, 0] = wpos[k] * (eref[k, 0] + dx[k, 0])
            Lx[k, 1] = wpos[k] * (eref[k, 1] + dx[k, 1])
        for k in range(N):
            for j in range(NU):
                Lu[k, j] = r_ctrl * (ubar[k, j] + du[k, j]) - lam[oUL + 2 * k + j] + lam[oUU + 2 * k + j]
                Lx[k + 1, 3 + j] += -lam[oXL + 2 * k + j] + lam[oXU + 2 * k + j]
        for i in range(p):
            kk = rk[i]
            Lx[kk, 0] -= lam[o5 + i] * rG[i, 0]
            Lx[kk, 1] -= lam[o5 + i] * rG[i, 1]
            Ls[i] = z + Z * s[i] - lam[o5 + i] - lam[o6 + i]
        # reduced dual residual (adjoint through the dynamics)
        rdn = 0.0
        for r in range(NX):
            lamhat[r] = Lx[N, r]
        for k in range(N - 1, -1, -1):
            for j in range(NU):
                acc = Lu[k, j]
                for r in range(NX):
                    acc += B[k, r, j] * lamhat[r]
                rdn = max(rdn, abs(acc))
            for r in range(NX):
                acc = Lx[k, r]
                for mm in range(NX):
                    acc += A[k, mm, r] * lamhat[mm]
                lamtmp[r] = acc
            for r in range(NX):
                lamhat[r] = lamtmp[r]
        for i in range(p):
            rdn = max(rdn, abs(Ls[i]))
        if rpn < tol and rdn < tol * gscale and mu < tol:
            status = 0
            nit = it
            break
        # --- Newton matrix: stage Hessians, then the Riccati factorisation ---------------------
        for i in range(m):
            w[i] = lam[i] / t[i]
        for k in range(N + 1):
            for r in range(NX):
                for c2 in range(NX):
                    Qt[k, r, c2] = 0.0
        for k in range(1, N + 1):
            Qt[k, 0, 0] = wpos[k]
            Qt[k, 1, 1] = wpos[k]
        for k in range(N):
            for j in range(NU):
                Qt[k + 1, 3 + j, 3 + j] += w[oXL + 2 * k + j] + w[oXU + 2 * k + j]
                Rt[k, j, j] = r_ctrl + w[oUL + 2 * k + j] + w[oUU + 2 * k + j]
            Rt[k, 0, 1] = 0.0
            Rt[k, 1, 0] = 0.0
        for i in range(p):
            Sd[i] = Z + w[o5 + i] + w[o6 + i]
            wt5[i] = w[o5 + i] - w[o5 + i] * w[o5 + i] / Sd[i]
            kk = rk[i]
            g0 = rG[i, 0]
            g1 = rG[i, 1]
            Qt[kk, 0, 0] += wt5[i] * g0 * g0
            Qt[kk, 0, 1] += wt5[i] * g0 * g1
            Qt[kk, 1, 0] += wt5[i] * g0 * g1
            Qt[kk, 1, 1] += wt5[i] * g1 * g1
        for r in range(NX):
            for c2 in range(NX):
                P[r, c2] = Qt[N, r, c2]
        failed = False
        for k in range(N - 1, -1, -1):
            # PA = P A_k ; Ruu = Rt + B'PB ; Rux = B'PA ; P <- Qt + A'PA - Rux' Ruu^-1 Rux
            for r in range(NX):
                for c2 in range(NX):
                    acc = 0.0
                    for mm in range(NX):
                        acc += P[r, mm] * A[k, mm, c2]
                    PA[r, c2] = acc
            r00 = Rt[k, 0, 0]
            r01 = 0.0
            r11 = Rt[k, 1, 1]
            for mm in range(NX):
                for nn in range(NX):
                    pb0 = P[mm, nn] * B[k, nn, 0]
                    pb1 = P[mm, nn] * B[k, nn, 1]
                    r00 += B[k, mm, 0] * pb0
                    r01 += B[k, mm, 0] * pb1
                    r11 += B[k, mm, 1] * pb1
            for j in range(NU):
                for c2 in range(NX):
                    acc = 0.0
                    for mm in range(NX):
                        acc += B[k, mm, j] * PA[mm, c2]
                    Rux[k, j, c2] = acc
            det = r00 * r11 - r01 * r01
            if not (det > 0.0) or not (r00 > 0.0):
                failed = True
                break
            Rinv[k, 0, 0] = r11 / det
            Rinv[k, 1, 1] = r00 / det
            Rinv[k, 0, 1] = -r01 / det
            Rinv[k, 1, 0] = -r01 / det
            for j in range(NU):
                for c2 in range(NX):
                    Kfb[k, j, c2] = -(Rinv[k, j, 0] * Rux[k, 0, c2] + Rinv[k, j, 1] * Rux[k, 1, c2])
            for r in range(NX):
                for c2 in range(r, NX):
                    acc = Qt[k, r, c2]
                    for mm in range(NX):
                        acc += A[k, mm, r] * PA[mm, c2]
                    acc += Rux[k, 0, r] * Kfb[k, 0, c2] + Rux[k, 1, r] * Kfb[k, 1, c2]
                    P[r, c2] = acc
            for r in range(NX):
                for c2 in range(r):
                    P[r, c2] = P[c2, r]
        if failed:
            status = 2
            nit = it
            break
        # --- predictor and corrector solves with the same factorisation ------------------------
        sigma_mu = 0.0
        for phase in range(2):
            if phase == 0:
                for i in range(m):
                    rc[i] = t[i] * lam[i]
            else:
                for i in range(m):
                    rc[i] = t[i] * lam[i] + dta[i] * dla[i] - sigma_mu
            for i in range(m):
                v[i] = w[i] * rp[i] + rc[i] / t[i]
            # linear terms b = grad L + C'v, slacks eliminated
            for k in range(N + 1):
                for r in range(NX):
                    bx[k, r] = Lx[k, r]
            for k in range(N):
                for j in range(NU):
                    bu[k, j] = Lu[k, j] + v[oUL + 2 * k + j] - v[oUU + 2 * k + j]
                    bx[k + 1, 3 + j] += v[oXL + 2 * k + j] - v[oXU + 2 * k + j]
            for i in range(p):
                kk = rk[i]
                bs[i] = Ls[i] + v[o5 + i] + v[o6 + i]
                coef = v[o5 + i] - w[o5 + i] / Sd[i] * bs[i]
                bx[kk, 0] += rG[i, 0] * coef
                bx[kk, 1] += rG[i, 1] * coef
            # backward pass on the linear terms
            for r in range(NX):
                pv[r] = bx[N, r]
            for k in range(N - 1, -1, -1):
                ru0 = bu[k, 0]
                ru1 = bu[k, 1]
                for mm in range(NX):
                    ru0 += B[k, mm, 0] * pv[mm]
                    ru1 += B[k, mm, 1] * pv[mm]
                k0 = -(Rinv[k, 0, 0] * ru0 + Rinv[k, 0, 1] * ru1)
                k1 = -(Rinv[k, 1, 0] * ru0 + Rinv[k, 1, 1] * ru1)
                kff[k, 0] = k0
                kff[k, 1] = k1
                for r in range(NX):
                    acc = bx[k, r] + Rux[k, 0, r] * k0 + Rux[k, 1, r] * k1
                    for mm in range(NX):
                        acc += A[k, mm, r] * pv[mm]
                    pn[r] = acc
                for r in range(NX):
                    pv[r] = pn[r]
            # forward rollout of the step (zero defects)
            for r in range(NX):
                Dx[0, r] = 0.0
            for k in range(N):
                for j in range(NU):
                    acc = kff[k, j]
                    for r in range(NX):
                        acc += Kfb[k, j, r] * Dx[k, r]
                    Du[k, j] = acc
                for r in range(NX):
                    acc = B[k, r, 0] * Du[k, 0] + B[k, r, 1] * Du[k, 1]
                    for mm in range(NX):
                        acc += A[k, r, mm] * Dx[k, mm]
                    Dx[k + 1, r] = acc
            for i in range(p):
                kk = rk[i]
                Ds[i] = -(bs[i] + w[o5 + i] * (rG[i, 0] * Dx[kk, 0] + rG[i, 1] * Dx[kk, 1])) / Sd[i]
            # C dy -> dt, dlam
            for k in range(N):
                for j in range(NU):
                    dtv[oUL + 2 * k + j] = rp[oUL + 2 * k + j] + Du[k, j]
                    dtv[oUU + 2 * k + j] = rp[oUU + 2 * k + j] - Du[k, j]
                    dtv[oXL + 2 * k + j] = rp[oXL + 2 * k + j] + Dx[k + 1, 3 + j]
                    dtv[oXU + 2 * k + j] = rp[oXU + 2 * k + j] - Dx[k + 1, 3 + j]
            for i in range(p):
                kk = rk[i]
                dtv[o5 + i] = rp[o5 + i] + rG[i, 0] * Dx[kk, 0] + rG[i, 1] * Dx[kk, 1] + Ds[i]
                dtv[o6 + i] = rp[o6 + i] + Ds[i]
            for i in range(m):
                dl[i] = -(rc[i] + lam[i] * dtv[i]) / t[i]
            if phase == 0:
                a_aff = _step_to_boundary(t, dtv, lam, dl, 1.0)
                mu_aff = 0.0
                for i in range(m):
                    mu_aff += (t[i] + a_aff * dtv[i]) * (lam[i] + a_aff * dl[i])
                    dta[i] = dtv[i]
                    dla[i] = dl[i]
                mu_aff /= m
                sig = (mu_aff / mu) ** 3
                sigma_mu = min(sig, 1.0) * mu
        a = min(1.0, 0.995 * _step_to_boundary(t, dtv, lam, dl, 1e30))
        for k in range(N):
            for j in range(NU):
                du[k, j] += a * Du[k, j]
        for k in range(N + 1):
            for r in range(NX):
                dx[k, r] += a * Dx[k, r]
        for i in range(p):
            s[i] += a * Ds[i]
        for i in range(m):
            t[i] = max(t[i] + a * dtv[i], 1e-200)
            lam[i] = max(lam[i] + a * dl[i], 1e-200)
        if not np.isfinite(a) or not np.isfinite(du[0, 0]):
            status = 2
            nit = it + 1
            break
    return nit, status


# ---------------------------------------------------------------------------------------------
# Gauss-Newton SQP on the multiple-shooting OCP (numba)
# ---------------------------------------------------------------------------------------------
@njit(cache=True)
def _gn_sqp(ref, x0, obs, rad, Xw, Uw, dt, nsub, q_pos, q_term, r_ctrl, z, Z, v_min, v_max, w_max,
            a_max, al_max, max_iter, tol, qp_max_iter, qp_tol, mu0=1.0, tmin=1e-2, reach_margin=0.05):
    """Fixed-budget full-step Gauss-Newton SQP (acados-style) of the projection OCP.

    ``ref [N+1, 2]``, ``x0 [5]``, ``obs [N+1, S, 2]`` obstacle centres per node, ``rad [S]``
    (0 = unused slot), ``Xw [N+1, 5]`` / ``Uw [N, 2]`` the warm start (updated in place).
    Each iteration linearises the RK4 intervals and the clearance rows at the current
    iterate and takes the full QP step (:func:`_qp_ipm`).  Returns (status, iterations,
    qp_iterations_total) with status 0 = converged (step inf-norm < tol), 1 = iteration
    budget reached, 2 = QP failure.
    """
    N = Uw.shape[0]
    S = rad.shape[0]
    Xw[0] = x0
    A = np.empty((N, NX, NX))
    B = np.empty((N, NX, NU))
    dfc = np.empty((N, NX))
    xn = np.empty(NX)
    D = np.empty((NX, NX + NU))
    wpos = np.empty(N + 1)
    eref = np.zeros((N + 1, 2))
    wpos[0] = 0.0
    for k in range(1, N + 1):
        wpos[k] = q_pos if k < N else q_term
    lbu = np.empty((N, NU))
    ubu = np.empty((N, NU))
    lbx = np.empty((N, 2))
    ubx = np.empty((N, 2))
    # Reach pruning (exact): |p_k| <= D_k = int_0^{t_k} min(v_hi, |v0| + a_max t) dt, so a slot whose
    # centre is farther than D_k + r from the origin can never be within its clearance at node k.
    v0a = abs(x0[3])
    v_hi = max(v_max, v0a)
    t_sat = (v_hi - v0a) / a_max
    keep = np.zeros((N + 1, S), dtype=np.bool_)
    p = 0
    for k in range(1, N + 1):
        tk = k * dt
        if tk <= t_sat:
            Dk = v0a * tk + 0.5 * a_max * tk * tk
        else:
            Dk = v0a * t_sat + 0.5 * a_max * t_sat * t_sat + v_hi * (tk - t_sat)
        for j in range(S):
            if rad[j] > 0.0 and math.hypot(obs[k, j, 0], obs[k, j, 1]) < Dk + rad[j] + reach_margin:
                keep[k, j] = True
                p += 1
    rk = np.empty(p, dtype=np.int64)
    rG = np.empty((p, 2))
    rh = np.empty(p)
    du = np.empty((N, NU))
    dx = np.empty((N + 1, NX))
    s = np.empty(p)
    status = 1
    iters = 0
    qp_total = 0
    for it in range(max_iter):
        iters = it + 1
        for k in range(N):
            _rk4_interval(Xw[k], Uw[k], dt, nsub, xn, D)
            for r in range(NX):
                dfc[k, r] = xn[r] - Xw[k + 1, r]
                for mm in range(NX):
                    A[k, r, mm] = D[r, mm]
                B[k, r, 0] = D[r, NX]
                B[k, r, 1] = D[r, NX + 1]
            lbu[k, 0] = -a_max - Uw[k, 0]
            ubu[k, 0] = a_max - Uw[k, 0]
            lbu[k, 1] = -al_max - Uw[k, 1]
            ubu[k, 1] = al_max - Uw[k, 1]
            lbx[k, 0] = v_min - Xw[k + 1, 3]
            ubx[k, 0] = v_max - Xw[k + 1, 3]
            lbx[k, 1] = -w_max - Xw[k + 1, 4]
            ubx[k, 1] = w_max - Xw[k + 1, 4]
        for k in range(1, N + 1):
            eref[k, 0] = Xw[k, 0] - ref[k, 0]
            eref[k, 1] = Xw[k, 1] - ref[k, 1]
        i = 0
        for k in range(1, N + 1):
            for j in range(S):
                if not keep[k, j]:
                    continue
                d0 = Xw[k, 0] - obs[k, j, 0]
                d1 = Xw[k, 1] - obs[k, j, 1]
                rk[i] = k
                rG[i, 0] = 2.0 * d0
                rG[i, 1] = 2.0 * d1
                rh[i] = d0 * d0 + d1 * d1 - rad[j] * rad[j]
                i += 1
        nqp, qst = _qp_ipm(A, B, dfc, wpos, eref, r_ctrl, Uw, lbu, ubu, lbx, ubx, rk, rG, rh, z, Z,
                           qp_max_iter, qp_tol, du, dx, s, mu0, tmin)
        qp_total += nqp
        if qst == 2:
            status = 2
            break
        step = 0.0
        for k in range(N):
            for r in range(NU):
                Uw[k, r] += du[k, r]
                step = max(step, abs(du[k, r]))
        for k in range(1, N + 1):
            for r in range(NX):
                Xw[k, r] += dx[k, r]
                step = max(step, abs(dx[k, r]))
        if step < tol:
            status = 0
            break
    return status, iters, qp_total


# ---------------------------------------------------------------------------------------------
# inputs: obstacle slots, warm start
# ---------------------------------------------------------------------------------------------
def _as_rows(arr, width: int, name: str) -> np.ndarray:
    if arr is None:
        return np.zeros((0, width))
    a = np.asarray(arr, dtype=np.float64)
    if a.size == 0:
        return np.zeros((0, width))
    if a.ndim != 2 or a.shape[1] != width:
        raise ValueError(f"{name}: expected shape [M, {width}], got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: non-finite value at row {int(np.argwhere(~np.isfinite(a))[0, 0])}")
    return a


def nearest_pedestrians(pedestrians_ego, k: int) -> np.ndarray:
    """The ``k`` pedestrians ``[k', 4]`` nearest the ego origin at t = 0, nearest first (stable order)."""
    peds = _as_rows(pedestrians_ego, 4, "pedestrians_ego")
    if peds.shape[0] == 0 or k == 0:
        return np.zeros((0, 4))
    order = np.argsort(np.hypot(peds[:, 0], peds[:, 1]), kind="stable")[:k]
    return peds[order]


def nearest_static_cells(local_map, k: int = 20, max_range: float = 5.0) -> np.ndarray:
    """Ego-frame centres ``[k', 2]`` of the ``k`` occupied cells nearest the robot within ``max_range``.

    Convention of ``envs.types.Observation.local_map``: ``local_map[row, col]``, row <-> y,
    col <-> x, 0.2 m cells, robot at the centre, cell centre ``((idx - n/2 + 0.5) * 0.2)``;
    occupied = value > 0.5.  Nearest first, ties broken by row-major index.
    """
    grid = np.asarray(local_map)
    if grid.ndim != 2 or grid.shape[0] != grid.shape[1] or grid.shape[0] == 0:
        raise ValueError(f"local_map: expected a square 2-d grid (50 x 50), got shape {grid.shape}")
    if isinstance(k, bool) or int(k) != k or k < 0:
        raise ValueError(f"nearest_static_cells: k must be an integer >= 0, got {k!r}")
    if not np.isfinite(max_range) or max_range <= 0:
        raise ValueError(f"nearest_static_cells: max_range must be positive, got {max_range!r}")
    n = grid.shape[0]
    rows, cols = np.nonzero(grid > 0.5)
    if rows.size == 0 or k == 0:
        return np.zeros((0, 2))
    res = 0.2
    xy = np.stack([(cols - n / 2 + 0.5) * res, (rows - n / 2 + 0.5) * res], axis=1)
    d = np.hypot(xy[:, 0], xy[:, 1])
    keep = d <= max_range
    xy, d = xy[keep], d[keep]
    order = np.argsort(d, kind="stable")[: int(k)]
    return xy[order]


def obstacle_tracks(pedestrians_ego, static_cells_ego, config: ProjectionConfig = ProjectionConfig()):
    """Obstacle slot centres ``[N+1, S, 2]`` at t = k dt and radii ``[S]`` (facts 6.1).

    Slots 0..9: the nearest pedestrians at constant velocity; slots 10..29: the nearest
    static cells.  Unused slots are placed far away with radius 0.
    """
    cfg = config
    peds = nearest_pedestrians(pedestrians_ego, cfg.num_pedestrian_slots)
    cells = _as_rows(static_cells_ego, 2, "static_cells_ego")
    if cells.shape[0]:
        cells = cells[np.argsort(np.hypot(cells[:, 0], cells[:, 1]), kind="stable")[: cfg.num_static_slots]]
    S = cfg.num_slots
    t = np.arange(cfg.num_nodes) * cfg.dt
    obs = np.full((cfg.num_nodes, S, 2), 1e3)
    rad = np.zeros(S)
    m = peds.shape[0]
    if m:
        obs[:, :m, :] = peds[None, :, :2] + t[:, None, None] * peds[None, :, 2:]
        rad[:m] = cfg.clearance
    kc = cells.shape[0]
    if kc:
        o = cfg.num_pedestrian_slots
        obs[:, o:o + kc, :] = cells[None, :, :]
        rad[o:o + kc] = cfg.clearance
    return obs, rad


def warm_start_from_reference(reference_xy, v0: float, w0: float, config: ProjectionConfig = ProjectionConfig()):
    """Candidate warm start (facts 6.3): states ``[N+1, 5]`` and controls ``[N, 2]``.

    Heading, speed and yaw rate are finite-differenced from the waypoints (forward
    differences, heading unwrapped from theta_0 = 0 and held where the reference stands
    still), v0 / w0 at node 0; speed and yaw rate clipped to their bounds, controls are
    the clipped finite differences of (v, omega).  This is also the raw candidate of the
    "no projection" ablation.
    """
    cfg = config
    ref = np.array(reference_xy, dtype=np.float64)
    ref[0] = 0.0
    N = cfg.horizon_intervals
    dp = np.diff(ref, axis=0)  # [N, 2]
    seg = np.hypot(dp[:, 0], dp[:, 1])
    X = np.zeros((N + 1, NX))
    X[:, :2] = ref
    th = np.zeros(N + 1)
    prev = 0.0
    for k in range(1, N + 1):
        if k < N and seg[k] > 1e-6:
            a = math.atan2(dp[k, 1], dp[k, 0])
            prev = prev + (a - prev + math.pi) % (2 * math.pi) - math.pi
        th[k] = prev
    X[:, 2] = th
    v = np.empty(N + 1)
    v[0] = v0
    v[1:N] = seg[1:N] / cfg.dt
    v[N] = v[N - 1] if N > 1 else v0
    w = np.empty(N + 1)
    w[0] = w0
    w[1:N] = (th[2:] - th[1:N]) / cfg.dt
    w[N] = w[N - 1] if N > 1 else w0
    X[1:, 3] = np.clip(v[1:], cfg.v_min, cfg.v_max)
    X[1:, 4] = np.clip(w[1:], -cfg.omega_max, cfg.omega_max)
    X[0, 3], X[0, 4] = v0, w0
    U = np.empty((N, NU))
    U[:, 0] = np.clip(np.diff(X[:, 3]) / cfg.dt, -cfg.accel_max, cfg.accel_max)
    U[:, 1] = np.clip(np.diff(X[:, 4]) / cfg.dt, -cfg.alpha_max, cfg.alpha_max)
    return X, U


# ---------------------------------------------------------------------------------------------
# CasADi formulation (ipopt reference, sqpmethod)
# ---------------------------------------------------------------------------------------------
class _CasadiNLP:
    """The projection NLP in CasADi SX, multiple shooting with explicit slacks; built once."""

    def __init__(self, cfg: ProjectionConfig, solver: str):
        import casadi as ca

        self.cfg = cfg
        N, S = cfg.horizon_intervals, cfg.num_slots
        x = ca.SX.sym("x", NX)
        u = ca.SX.sym("u", NU)
        f = ca.Function("f", [x, u], [ca.vertcat(x[3] * ca.cos(x[2]), x[3] * ca.sin(x[2]), x[4], u[0], u[1])])
        h = cfg.dt / cfg.rk4_steps
        y = x
        for _ in range(cfg.rk4_steps):
            k1 = f(y, u)
            k2 = f(y + h / 2 * k1, u)
            k3 = f(y + h / 2 * k2, u)
            k4 = f(y + h * k3, u)
            y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        self.F = ca.Function("F", [x, u], [y])
        Fmap = self.F.map(N)

        X = ca.SX.sym("X", NX, N + 1)
        U = ca.SX.sym("U", NU, N)
        Sl = ca.SX.sym("S", S, N)
        ref = ca.SX.sym("ref", 2, N + 1)
        ox = ca.SX.sym("ox", S, N)  # obstacle x at nodes 1..N
        oy = ca.SX.sym("oy", S, N)
        r = ca.SX.sym("r", S)
        J = 0
        for k in range(N):
            e = X[:2, k] - ref[:, k]
            J += 0.5 * cfg.q_pos * ca.sumsqr(e) + 0.5 * cfg.r_control * ca.sumsqr(U[:, k])
        J += 0.5 * cfg.q_terminal * ca.sumsqr(X[:2, N] - ref[:, N])
        J += cfg.slack_l1 * ca.sum1(ca.sum2(Sl)) + 0.5 * cfg.slack_l2 * ca.sumsqr(Sl)
        defects = Fmap(X[:, :N], U) - X[:, 1:]
        px = ca.repmat(X[0, 1:], S, 1)
        py = ca.repmat(X[1, 1:], S, 1)
        hobs = (px - ox) ** 2 + (py - oy) ** 2 - ca.repmat(r ** 2, 1, N) + Sl
        w = ca.vertcat(ca.vec(X), ca.vec(U), ca.vec(Sl))
        gcon = ca.vertcat(ca.vec(defects), ca.vec(hobs))
        par = ca.vertcat(ca.vec(ref), ca.vec(ox), ca.vec(oy), r)
        self.nw = w.shape[0]
        self.ng = gcon.shape[0]
        self.n_def = NX * N
        nlp = {"x": w, "p": par, "f": J, "g": gcon}
        if solver == "ipopt":
            opts = {"ipopt": {"print_level": 0, "tol": cfg.ipopt_tol, "max_iter": cfg.ipopt_max_iters,
                              "sb": "yes"}, "print_time": False}
            self.solver = ca.nlpsol("proj_ipopt", "ipopt", nlp, opts)
        elif solver == "sqpmethod":
            lam_f = ca.SX.sym("lam_f")
            lam_g = ca.SX.sym("lam_g", self.ng)
            Hobj = ca.hessian(J, w)[0]
            Hgn = ca.triu(lam_f * Hobj + 1e-6 * ca.SX.eye(self.nw))
            hess = ca.Function("nlp_hess_l", [w, par, lam_f, lam_g], [Hgn],
                               ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"])
            opts = {"qpsol": "osqp", "hess_lag": hess, "max_iter": cfg.max_sqp_iters, "tol_pr": cfg.sqp_tol,
                    "tol_du": cfg.sqp_tol, "print_header": False, "print_iteration": False,
                    "print_status": False, "print_time": False, "error_on_fail": False,
                    "qpsol_options": {"osqp": {"verbose": False, "eps_abs": 1e-3, "eps_rel": 1e-3,
                                               "max_iter": 4000, "polish": False},
                                      "error_on_fail": False, "print_time": False}}
            self.solver = ca.nlpsol("proj_sqp", "sqpmethod", nlp, opts)
        else:  # pragma: no cover - validated by the config
            raise ValueError(f"unknown CasADi solver {solver!r}")
        self._S = S
        self._N = N

    def bounds(self, x0):
        cfg, N, S = self.cfg, self._N, self._S
        lX = np.tile([-np.inf, -np.inf, -np.inf, cfg.v_min, -cfg.omega_max], (N + 1, 1))
        uX = np.tile([np.inf, np.inf, np.inf, cfg.v_max, cfg.omega_max], (N + 1, 1))
        lX[0] = uX[0] = x0
        lU = np.tile([-cfg.accel_max, -cfg.alpha_max], (N, 1))
        uU = -lU
        lbw = np.concatenate([lX.ravel(), lU.ravel(), np.zeros(S * N)])
        ubw = np.concatenate([uX.ravel(), uU.ravel(), np.full(S * N, np.inf)])
        lbg = np.concatenate([np.zeros(self.n_def), np.zeros(S * N)])
        ubg = np.concatenate([np.zeros(self.n_def), np.full(S * N, np.inf)])
        return lbw, ubw, lbg, ubg

    def solve(self, ref, x0, obs, rad, Xw, Uw):
        N = self._N
        ox = obs[1:, :, 0].T  # [S, N]
        oy = obs[1:, :, 1].T
        par = np.concatenate([ref.T.ravel(order="F"), ox.ravel(order="F"), oy.ravel(order="F"), rad])
        d2 = (Xw[1:, None, 0] - obs[1:, :, 0]) ** 2 + (Xw[1:, None, 1] - obs[1:, :, 1]) ** 2  # [N, S]
        s0 = np.maximum(0.0, rad[None, :] ** 2 - d2).T  # [S, N]
        w0 = np.concatenate([Xw.ravel(), Uw.ravel(), s0.ravel(order="F")])
        lbw, ubw, lbg, ubg = self.bounds(x0)
        w0 = np.clip(w0, lbw, ubw)
        sol = self.solver(x0=w0, p=par, lbx=lbw, ubx=ubw, lbg=lbg, ubg=ubg)
        st = self.solver.stats()
        w = np.asarray(sol["x"]).ravel()
        X = w[: NX * (N + 1)].reshape(N + 1, NX)
        U = w[NX * (N + 1): NX * (N + 1) + NU * N].reshape(N, NU)
        status = str(st.get("return_status", ""))
        iters = int(st.get("iter_count", -1))
        return X, U, status, iters, float(sol["f"])


_CASADI_OK = {"Solve_Succeeded", "Solved_To_Acceptable_Level", "Maximum_Iterations_Exceeded",
              "SOLVER_RET_SUCCESS", "Maximum_Iterations_Reached", "SOLVER_RET_LIMITED"}


# ---------------------------------------------------------------------------------------------
# the projection layer
# ---------------------------------------------------------------------------------------------
class FeasibilityProjection:
    """The SoGuDiff projection layer (paper Sec. IV-C): built once, solved many times."""

    def __init__(self, config: ProjectionConfig = ProjectionConfig()):
        if not isinstance(config, ProjectionConfig):
            raise ValueError(f"FeasibilityProjection: config must be a ProjectionConfig, got {type(config).__name__}")
        self.config = config
        self._nlp = None
        if config.use_projection and config.solver in ("ipopt", "sqpmethod"):
            self._nlp = _CasadiNLP(config, config.solver)

    # -- helpers ---------------------------------------------------------------------------
    def _check_reference(self, reference_xy) -> np.ndarray:
        ref = np.array(reference_xy, dtype=np.float64)
        want = (self.config.num_nodes, 2)
        if ref.shape != want:
            raise ValueError(f"reference_xy: expected shape {list(want)}, got {list(ref.shape)}")
        if not np.all(np.isfinite(ref)):
            raise ValueError(f"reference_xy: non-finite value at index {np.argwhere(~np.isfinite(ref))[0].tolist()}")
        ref[0] = 0.0
        return ref

    def objective(self, states, controls, reference_xy, obs, rad) -> float:
        """Value of the eq. (3) objective with the optimal slacks max(0, r^2 - d^2) at the given trajectory."""
        cfg = self.config
        ref = np.array(reference_xy, dtype=np.float64)
        ref[0] = 0.0
        e = states[:, :2] - ref
        J = 0.5 * cfg.q_pos * np.sum(e[:-1] ** 2) + 0.5 * cfg.q_terminal * np.sum(e[-1] ** 2)
        J += 0.5 * cfg.r_control * np.sum(np.asarray(controls) ** 2)
        s = self._slacks(states, obs, rad)
        return float(J + cfg.slack_l1 * s.sum() + 0.5 * cfg.slack_l2 * np.sum(s ** 2))

    @staticmethod
    def _slacks(states, obs, rad):
        d2 = (states[1:, None, 0] - obs[1:, :, 0]) ** 2 + (states[1:, None, 1] - obs[1:, :, 1]) ** 2
        return np.maximum(0.0, rad[None, :] ** 2 - d2) * (rad[None, :] > 0)

    # -- main entry -------------------------------------------------------------------------
    def solve(self, reference_xy, v0: float, w0: float, pedestrians_ego=None, static_cells_ego=None,
              pedestrian_mask=None) -> ProjectionResult:
        """Project a candidate (ego frame, ``[32, 2]``; index 0 is replaced by the origin).

        ``v0, w0``: carried-over speed and yaw rate (x0 = (0, 0, 0, v0, w0), hard);
        ``pedestrians_ego [M, 4]`` (x, y, vx, vy), nearest 10 used (every row is a pedestrian:
        pass ``pedestrian_mask [M]`` for zero-padded arrays such as
        ``Observation.ego_pedestrians()``); ``static_cells_ego [K, 2]`` (e.g. from
        :func:`nearest_static_cells`), nearest 20 used.
        """
        cfg = self.config
        ref = self._check_reference(reference_xy)
        for name, val in (("v0", v0), ("w0", w0)):
            if not np.isfinite(val):
                raise ValueError(f"{name} must be finite, got {val!r}")
        if pedestrian_mask is not None:
            peds = _as_rows(pedestrians_ego, 4, "pedestrians_ego")
            mask = np.asarray(pedestrian_mask, dtype=bool).reshape(-1)
            if mask.shape[0] != peds.shape[0]:
                raise ValueError(f"pedestrian_mask: expected {peds.shape[0]} entries, got {mask.shape[0]}")
            pedestrians_ego = peds[mask]
        t_start = time.perf_counter()
        obs, rad = obstacle_tracks(pedestrians_ego, static_cells_ego, cfg)
        x0 = np.array([0.0, 0.0, 0.0, float(v0), float(w0)])
        Xw, Uw = warm_start_from_reference(ref, float(v0), float(w0), cfg)
        if not cfg.use_projection:
            ms = (time.perf_counter() - t_start) * 1e3
            s = self._slacks(Xw, obs, rad)
            return self._finish(Xw, Uw, ref, s, True, "no_projection", "no_projection", 0, ms, obs, rad)
        if cfg.solver == "gn_sqp":
            code, iters, _ = _gn_sqp(ref, x0, obs, rad, Xw, Uw, cfg.dt, cfg.rk4_steps, cfg.q_pos,
                                     cfg.q_terminal, cfg.r_control, cfg.slack_l1, cfg.slack_l2, cfg.v_min,
                                     cfg.v_max, cfg.omega_max, cfg.accel_max, cfg.alpha_max,
                                     cfg.max_sqp_iters, cfg.sqp_tol, cfg.qp_max_iters, cfg.qp_tol)
            status = {0: "converged", 1: "max_iter", 2: "qp_failure"}[int(code)]
            solver_ok = code in (0, 1)
            U = np.clip(Uw, [-cfg.accel_max, -cfg.alpha_max], [cfg.accel_max, cfg.alpha_max])
        else:
            _, U, status, iters, _ = self._nlp.solve(ref, x0, obs, rad, Xw, Uw)
            solver_ok = status in _CASADI_OK
            U = np.clip(U, [-cfg.accel_max, -cfg.alpha_max], [cfg.accel_max, cfg.alpha_max])
        X = _rollout(x0, np.ascontiguousarray(U), cfg.dt, cfg.rk4_steps)
        ms = (time.perf_counter() - t_start) * 1e3
        s = self._slacks(X, obs, rad)
        return self._finish(X, U, ref, s, solver_ok, status, None, int(iters), ms, obs, rad)

    def _finish(self, X, U, ref, slacks, solver_ok, status, forced_reason, iters, ms, obs, rad):
        cfg = self.config
        max_slack = float(slacks.max()) if slacks.size else 0.0
        r = cfg.clearance
        pen = float(r - math.sqrt(max(r * r - max_slack, 0.0)))
        dev = float(np.max(np.hypot(*(X[1:, :2] - ref[1:]).T)))
        finite = bool(np.all(np.isfinite(X)) and np.all(np.isfinite(U)))
        if forced_reason is not None:
            accepted, reason = True, forced_reason
        elif not finite:
            accepted, reason = False, "non_finite"
        elif not solver_ok:
            accepted, reason = False, f"solver_status:{status}"
        elif pen > cfg.max_penetration:
            accepted, reason = False, "penetration"
        elif dev > cfg.max_deviation:
            accepted, reason = False, "deviation"
        else:
            accepted, reason = True, "ok"
        obj = self.objective(X, U, ref, obs, rad) if finite else float("nan")
        X.setflags(write=False)
        U = np.array(U)
        U.setflags(write=False)
        return ProjectionResult(states=X, controls=U, accepted=accepted, reason=reason, max_penetration=pen,
                                max_deviation=dev, solve_ms=float(ms), iterations=iters, max_slack=max_slack,
                                status=status, objective=obj, reference=ref)

    def command(self, result: ProjectionResult, v_prev: float, w_prev: float, dt_env: float = 0.25):
        """(v, omega, stopped): the extracted action if accepted, else the controlled stop."""
        return projected_command(result, v_prev, w_prev, dt_env=dt_env, config=self.config)


# ---------------------------------------------------------------------------------------------
# action extraction and fallback (facts 6.4, 6.5)
# ---------------------------------------------------------------------------------------------
def controlled_stop(v_prev: float, w_prev: float, accel_max: float = 1.5, alpha_max: float = math.pi,
                    dt_env: float = 0.25):
    """Controlled stop (facts 6.4): v = max(0, v_prev - 1.5 * 0.25); omega moves toward 0 by pi * 0.25."""
    if not (np.isfinite(v_prev) and np.isfinite(w_prev)):
        raise ValueError(f"controlled_stop: v_prev and w_prev must be finite, got {v_prev!r}, {w_prev!r}")
    v = max(0.0, float(v_prev) - accel_max * dt_env)
    dw = alpha_max * dt_env
    w = float(w_prev)
    w = math.copysign(max(0.0, abs(w) - dw), w) if w != 0.0 else 0.0
    return v, w


def extract_action(result_or_states: Union[ProjectionResult, np.ndarray], v_prev: float, w_prev: float,
                   dt_env: float = 0.25, node_dt: float = 0.05, v_max: float = 1.0, omega_max: float = math.pi,
                   dv_max: float = 0.375, dw_max: float = 0.785):
    """Command (v, omega) from the projected states at t = dt_env (facts 6.5).

    The states ``[T, 5]`` are interpolated linearly at ``t = dt_env`` (node 5 for 0.25 s
    and 0.05 s nodes); v and omega are clipped to |v| <= v_max, |omega| <= omega_max and
    to the per-step changes |v - v_prev| <= dv_max, |omega - omega_prev| <= dw_max.
    A rejected :class:`ProjectionResult` raises: use :func:`controlled_stop` (or
    :func:`projected_command`) for it.
    """
    if isinstance(result_or_states, ProjectionResult):
        if not result_or_states.accepted:
            raise ValueError(f"extract_action: the projection was rejected ({result_or_states.reason}); "
                             "command controlled_stop() instead")
        states = result_or_states.states
    else:
        states = np.asarray(result_or_states, dtype=np.float64)
    if states.ndim != 2 or states.shape[1] != NX or states.shape[0] < 2:
        raise ValueError(f"extract_action: states must have shape [T >= 2, 5], got {list(states.shape)}")
    for name, val in (("v_prev", v_prev), ("w_prev", w_prev), ("dt_env", dt_env), ("node_dt", node_dt)):
        if not np.isfinite(val):
            raise ValueError(f"extract_action: {name} must be finite, got {val!r}")
    if dt_env < 0 or node_dt <= 0:
        raise ValueError(f"extract_action: need dt_env >= 0 and node_dt > 0, got {dt_env!r}, {node_dt!r}")
    pos = dt_env / node_dt
    i0 = min(int(math.floor(pos + 1e-9)), states.shape[0] - 1)
    i1 = min(i0 + 1, states.shape[0] - 1)
    a = min(max(pos - i0, 0.0), 1.0) if i1 > i0 else 0.0
    v = (1 - a) * states[i0, 3] + a * states[i1, 3]
    w = (1 - a) * states[i0, 4] + a * states[i1, 4]
    v = float(np.clip(v, -v_max, v_max))
    w = float(np.clip(w, -omega_max, omega_max))
    v = float(np.clip(v, v_prev - dv_max, v_prev + dv_max))
    w = float(np.clip(w, w_prev - dw_max, w_prev + dw_max))
    return v, w


def braking_reference(v0: float, config: ProjectionConfig = ProjectionConfig()) -> np.ndarray:
    """Ego-frame reference ``[N+1, 2]`` of braking straight ahead from speed ``v0`` at the largest
    deceleration (s_k = v0 t_k - a t_k^2 / 2 until standstill): the evasive-stop fallback projects it, so
    that the clearance constraints of eq. (3) can steer the stop out of a pedestrian's way."""
    if not np.isfinite(v0):
        raise ValueError(f"braking_reference: v0 must be finite, got {v0!r}")
    v0 = min(max(float(v0), 0.0), config.v_max)
    t = np.arange(config.num_nodes) * config.dt
    t_stop = v0 / config.accel_max
    s = np.where(t < t_stop, v0 * t - 0.5 * config.accel_max * t ** 2, 0.5 * v0 * t_stop)
    return np.column_stack([s, np.zeros_like(s)])


def projected_command(result: ProjectionResult, v_prev: float, w_prev: float, dt_env: float = 0.25,
                      config: ProjectionConfig = ProjectionConfig()):
    """(v, omega, stopped): :func:`extract_action` if the projection was accepted, else :func:`controlled_stop`.

    The returned (v, omega) also become the next tick's (v0, w0).
    """
    if result.accepted:
        v, w = extract_action(result, v_prev, w_prev, dt_env=dt_env, node_dt=config.dt, v_max=config.v_max,
                              omega_max=config.omega_max, dv_max=config.accel_max * dt_env,
                              dw_max=config.alpha_max * dt_env)
        return v, w, False
    v, w = controlled_stop(v_prev, w_prev, config.accel_max, config.alpha_max, dt_env)
    return v, w, True

"""The numerical core of the projection: the unicycle RK4 with hand-derived sensitivities, the stage-wise QP
(a Mehrotra primal-dual interior-point method whose Newton systems are solved by a Riccati recursion) and the
Gauss-Newton SQP around it, all numba kernels.  :mod:`planners.sogudiff.projection.ocp` states the problem."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from planners.sogudiff.conditioning import PLAN_DT

NX = 5  # (p_x, p_y, theta, v, omega)
NU = 2  # (a, alpha)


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
def rollout_nodes(x0, U, dt, nsub):
    N = U.shape[0]
    X = np.empty((N + 1, NX))
    X[0] = x0
    D = np.empty((NX, NX + NU))
    for k in range(N):
        _rk4_interval(X[k], U[k], dt, nsub, X[k + 1], D)
    return X


def rk4_rollout(x0, controls, dt: float = PLAN_DT, rk4_steps: int = 2) -> np.ndarray:
    """States ``[N+1, 5]`` of the unicycle from ``x0`` under ``controls [N, 2]`` (RK4, ``rk4_steps`` per interval)."""
    x0 = np.ascontiguousarray(x0, dtype=np.float64).reshape(NX)
    U = np.ascontiguousarray(controls, dtype=np.float64).reshape(-1, NU)
    return rollout_nodes(x0, U, float(dt), int(rk4_steps))


def rk4_interval_jacobian(x, u, dt: float = PLAN_DT, rk4_steps: int = 2):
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
def qp_ipm(A, B, dfc, wpos, eref, r_ctrl, ubar, lbu, ubu, lbx, ubx, rk, rG, rh, z, Z, max_iter, tol,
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
def gn_sqp(ref, x0, obs, rad, Xw, Uw, dt, nsub, q_pos, q_term, r_ctrl, z, Z, v_min, v_max, w_max,
            a_max, al_max, max_iter, tol, qp_max_iter, qp_tol, mu0=1.0, tmin=1e-2, reach_margin=0.05):
    """Fixed-budget full-step Gauss-Newton SQP (acados-style) of the projection OCP.

    ``ref [N+1, 2]``, ``x0 [5]``, ``obs [N+1, S, 2]`` obstacle centres per node, ``rad [S]``
    (0 = unused slot), ``Xw [N+1, 5]`` / ``Uw [N, 2]`` the warm start (updated in place).
    Each iteration linearises the RK4 intervals and the clearance rows at the current
    iterate and takes the full QP step (:func:`qp_ipm`).  Returns (status, iterations,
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
        nqp, qst = qp_ipm(A, B, dfc, wpos, eref, r_ctrl, Uw, lbu, ubu, lbx, ubx, rk, rG, rh, z, Z,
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

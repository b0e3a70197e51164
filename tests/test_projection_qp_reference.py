"""The projection's QP sub-problem against a reference solution posed in cvxpy.

Each Gauss-Newton iteration of the projection (``planners.sogudiff.projection.qp.gn_sqp``) solves one
stage-wise QP with the in-house interior-point method ``qp_ipm``: the linearised dynamics, the control and
state boxes and the soft, linearised clearance rows (see its docstring).  Here the same QP is built for
random well-posed instances (a reference path, an initial speed and yaw rate, pedestrians moving at
constant velocity near the path; linearised at the warm start of the reference, as the first SQP
iteration does) and solved by cvxpy (Clarabel, an interior-point conic solver) as well; the in-house
solution and objective must match.  The QP is strictly convex in the controls and slacks (R > 0, Z > 0) and
the states are affine in the controls, so the minimiser is unique and the solutions can be compared
directly.
"""

from __future__ import annotations

import cvxpy as cp
import numpy as np
import pytest

from planners.sogudiff.projection.ocp import ProjectionConfig, warm_start_from_reference
from planners.sogudiff.projection.qp import qp_ipm, rk4_interval_jacobian

CFG = ProjectionConfig()


def _instance(seed: int):
    """The QP of the first SQP iteration on a random scene: arrays in ``qp_ipm``'s argument order."""
    rng = np.random.default_rng(seed)
    N, dt = CFG.horizon_intervals, CFG.dt
    t = np.arange(N + 1) * dt
    speed, turn = rng.uniform(0.4, 1.0), rng.uniform(-1.0, 1.0)
    heading = turn * t
    ref = np.cumsum(np.stack([speed * np.cos(heading), speed * np.sin(heading)], 1) * dt, axis=0)
    ref -= ref[0]
    v0, w0 = rng.uniform(0.0, 1.0), rng.uniform(-0.5, 0.5)
    X, U = warm_start_from_reference(ref, v0, w0, CFG)
    X = X + np.concatenate([np.zeros((1, 5)), rng.normal(0, 0.02, (N, 5))])  # a warm start with defects
    A, B, dfc = np.empty((N, 5, 5)), np.empty((N, 5, 2)), np.empty((N, 5))
    for k in range(N):
        xn, A[k], B[k] = rk4_interval_jacobian(X[k], U[k], dt, CFG.rk4_steps)
        dfc[k] = xn - X[k + 1]
    wpos = np.r_[0.0, np.full(N - 1, CFG.q_pos), CFG.q_terminal]
    eref = X[:, :2] - ref
    eref[0] = 0.0
    lbu = np.stack([-CFG.accel_max - U[:, 0], -CFG.alpha_max - U[:, 1]], 1)
    ubu = np.stack([CFG.accel_max - U[:, 0], CFG.alpha_max - U[:, 1]], 1)
    lbx = np.stack([CFG.v_min - X[1:, 3], -CFG.omega_max - X[1:, 4]], 1)
    ubx = np.stack([CFG.v_max - X[1:, 3], CFG.omega_max - X[1:, 4]], 1)
    # pedestrians that cross or approach the path: start near a path point, move at constant velocity
    rows_k, rows_g, rows_h = [], [], []
    for _ in range(rng.integers(2, 6)):
        at = ref[rng.integers(5, N + 1)] + rng.normal(0, 0.5, 2)
        vel = rng.normal(0, 0.6, 2)
        for k in range(1, N + 1):
            o = at + vel * (t[k] - 0.8)
            d = X[k, :2] - o
            rows_k.append(k)
            rows_g.append(2.0 * d)
            rows_h.append(d @ d - CFG.clearance ** 2)
    rk = np.asarray(rows_k, dtype=np.int64)
    rG, rh = np.asarray(rows_g, dtype=np.float64), np.asarray(rows_h, dtype=np.float64)
    return A, B, dfc, wpos, eref, CFG.r_control, U, lbu, ubu, lbx, ubx, rk, rG, rh, CFG.slack_l1, CFG.slack_l2


def _objective(du, dx, s, inst) -> float:
    A, B, dfc, wpos, eref, r, ubar, lbu, ubu, lbx, ubx, rk, rG, rh, z, Z = inst
    pos = 0.5 * float(np.sum(wpos[1:] * np.sum((eref[1:] + dx[1:, :2]) ** 2, axis=1)))
    return pos + 0.5 * r * float(np.sum((ubar + du) ** 2)) + float(np.sum(z * s + 0.5 * Z * s ** 2))


def _cvxpy_reference(inst):
    A, B, dfc, wpos, eref, r, ubar, lbu, ubu, lbx, ubx, rk, rG, rh, z, Z = inst
    N, p = A.shape[0], rk.shape[0]
    du, dx, s = cp.Variable((N, 2)), cp.Variable((N + 1, 5)), cp.Variable(p)
    cons = [dx[0] == 0, s >= 0, du >= lbu, du <= ubu, dx[1:, 3:5] >= lbx, dx[1:, 3:5] <= ubx]
    cons += [dx[k + 1] == A[k] @ dx[k] + B[k] @ du[k] + dfc[k] for k in range(N)]
    # clearance rows: rh_i + rG_i . dp_{rk_i} + s_i >= 0 (a selection matrix picks each row's node)
    sel = np.zeros((p, N + 1))
    sel[np.arange(p), rk] = 1.0
    cons.append(rh + cp.sum(cp.multiply(rG, sel @ dx[:, 0:2]), axis=1) + s >= 0)
    cost = (0.5 * cp.sum(cp.multiply(wpos[1:, None], cp.square(eref[1:] + dx[1:, 0:2])))
            + 0.5 * r * cp.sum_squares(ubar + du) + z * cp.sum(s) + 0.5 * Z * cp.sum_squares(s))
    prob = cp.Problem(cp.Minimize(cost), cons)
    prob.solve(solver=cp.CLARABEL, tol_gap_abs=1e-10, tol_gap_rel=1e-10, tol_feas=1e-10)
    assert prob.status == cp.OPTIMAL, prob.status
    return du.value, dx.value, s.value, prob.value


@pytest.mark.parametrize("seed", range(6))
def test_qp_solver_matches_the_cvxpy_reference(seed):
    inst = _instance(seed)
    N, p = inst[0].shape[0], inst[11].shape[0]
    du, dx, s = np.empty((N, 2)), np.empty((N + 1, 5)), np.empty(p)
    iters, status = qp_ipm(*inst, CFG.qp_max_iters, CFG.qp_tol, du, dx, s)
    assert status == 0, (status, iters)
    ref_du, ref_dx, ref_s, ref_obj = _cvxpy_reference(inst)
    obj = _objective(du, dx, s, inst)
    assert ref_s.max() > 1e-3  # the pedestrians' clearance rows are active at the optimum, not only tracking
    assert abs(obj - ref_obj) <= 1e-8 * max(1.0, abs(ref_obj)), (obj, ref_obj)
    assert np.max(np.abs(dx[:, :2] - ref_dx[:, :2])) < 1e-5  # positions: weighted by Q_pos = 100
    assert np.max(np.abs(dx - ref_dx)) < 1e-4
    assert np.max(np.abs(s - ref_s)) < 1e-6
    # the controls carry only R = 0.01, so the objective is flat along them: a looser bound
    assert np.max(np.abs(du - ref_du)) < 2e-3
    # the in-house iterate satisfies the QP's constraints (the dynamics exactly, the rest to the tolerance)
    A, B, dfc = inst[0], inst[1], inst[2]
    assert np.allclose(dx[1:], np.einsum("kij,kj->ki", A, dx[:-1]) + np.einsum("kij,kj->ki", B, du) + dfc,
                       atol=1e-9)
    assert np.all(s >= -1e-9) and np.all(inst[13] + np.sum(inst[12] * dx[inst[11], :2], axis=1) + s >= -1e-7)


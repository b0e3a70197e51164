"""The projection NLP in CasADi (the ``ipopt`` reference and the ``sqpmethod`` variant of
:class:`~planners.sogudiff.projection.ocp.FeasibilityProjection`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from planners.sogudiff.projection.qp import NU, NX

if TYPE_CHECKING:  # the config is defined next to the projection, which imports this module
    from planners.sogudiff.projection.ocp import ProjectionConfig


class CasadiNLP:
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


CASADI_OK = {"Solve_Succeeded", "Solved_To_Acceptable_Level", "Maximum_Iterations_Exceeded",
              "SOLVER_RET_SUCCESS", "Maximum_Iterations_Reached", "SOLVER_RET_LIMITED"}

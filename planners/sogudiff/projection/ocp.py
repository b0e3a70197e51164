"""SoGuDiff feasibility projection: the soft-constrained OCP of paper eq. (3), its acceptance and the action.

Paper Sec. IV-C, eq. (3), with the paper's constants.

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
form of the paper's setting, hence the factors 1/2), and 30 obstacle slots: the 10 nearest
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
  the NLP.  Everything runs in one numba kernel (:mod:`planners.sogudiff.projection.qp`); the RK4 Jacobians are
  hand-derived and checked against CasADi in the tests.
* ``"ipopt"``: the same NLP (multiple shooting, explicit slacks) in CasADi SX,
  built once per instance, solved by IPOPT to convergence.  The reference.
* ``"sqpmethod"``: the same NLP through CasADi's ``sqpmethod`` with OSQP and the
  constant Gauss-Newton Hessian of the objective (``hess_lag``), 5 iterations.

The CasADi variants are two orders of magnitude slower at this size (930 slacks);
``python -m bench.perf.projection`` prints the distribution per variant.

Acceptance: solver status OK or iteration budget reached, the
penetration depth r - sqrt(max(r^2 - max_slack, 0)) <= 0.1 m with max_slack the
largest constraint violation max(0, r^2 - d^2) (m^2) over the returned nodes, and
the largest node deviation ||p_k - p*_k|| (k >= 1) <= 5 m.  Otherwise a controlled
stop (:func:`controlled_stop`).  The returned states are the RK4 rollout of the
optimised controls from x0, so they are dynamically consistent by construction
and the acceptance check is on the trajectory the robot would actually follow.

Action extraction: interpolate the projected states at t = 0.25 s
(node 5), command (v, omega) clipped to the limits and to the per-step rate
limits.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Optional, Union

import numpy as np

from envs.types import RobotLimits
from envs.validation import check_fields
from planners.sogudiff.conditioning import HORIZON, PLAN_DT
from planners.sogudiff.projection.casadi_ref import CASADI_OK, CasadiNLP
from planners.sogudiff.projection.qp import NU, NX, gn_sqp, rollout_nodes

__all__ = [
    "ProjectionConfig", "ProjectionResult", "FeasibilityProjection", "extract_action", "controlled_stop",
    "projected_command", "nearest_static_cells", "nearest_pedestrians", "warm_start_from_reference",
    "obstacle_tracks", "SOLVERS",
]

#: Solver variants understood by :class:`FeasibilityProjection`.
SOLVERS = ("gn_sqp", "ipopt", "sqpmethod")



# ---------------------------------------------------------------------------------------------
# configuration and result
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ProjectionConfig:
    """All constants of the projection OCP and the solver choice."""

    horizon_intervals: int = HORIZON - 1  # N = T - 1 = 31
    dt: float = PLAN_DT
    rk4_steps: int = 2  # RK4 sub-steps per interval
    q_pos: float = 100.0  # W = diag(100, 100, 0.01, 0.01)
    r_control: float = 0.01
    q_terminal: float = 1.0  # W_N = diag(1, 1)
    slack_l1: float = 1e4  # z
    slack_l2: float = 10.0  # Z
    limits: RobotLimits = RobotLimits()  # the robot's unicycle limits (v, omega, a, alpha)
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
        if not isinstance(self.limits, RobotLimits):
            raise ValueError(f"ProjectionConfig.limits must be an envs.types.RobotLimits, got {self.limits!r}")
        ints = {"horizon_intervals": 1, "rk4_steps": 1, "num_pedestrian_slots": 0, "num_static_slots": 0,
                "max_sqp_iters": 1, "qp_max_iters": 1, "ipopt_max_iters": 1}
        for name, lo in ints.items():
            val = getattr(self, name)
            if isinstance(val, bool) or not isinstance(val, (int, np.integer)) or val < lo:
                raise ValueError(f"ProjectionConfig.{name} must be an integer >= {lo}, got {val!r}")
        positive = ("dt", "q_pos", "r_control", "q_terminal", "slack_l2", "v_max", "omega_max", "accel_max",
                    "alpha_max", "clearance", "max_penetration", "max_deviation", "sqp_tol", "qp_tol", "ipopt_tol")
        check_fields(self, positive)
        if not np.isfinite(self.slack_l1) or self.slack_l1 < 0:
            raise ValueError(f"ProjectionConfig.slack_l1 must be a finite number >= 0, got {self.slack_l1!r}")
        if not np.isfinite(self.v_min) or self.v_min >= self.v_max:
            raise ValueError(f"ProjectionConfig.v_min must be finite and < v_max={self.v_max}, got {self.v_min!r}")
        if self.solver not in SOLVERS:
            raise ValueError(f"ProjectionConfig.solver must be one of {SOLVERS}, got {self.solver!r}")

    @property
    def v_min(self) -> float:
        return self.limits.v_min

    @property
    def v_max(self) -> float:
        return self.limits.v_max

    @property
    def omega_max(self) -> float:
        return self.limits.omega_max

    @property
    def accel_max(self) -> float:
        return self.limits.accel_max

    @property
    def alpha_max(self) -> float:
        return self.limits.alpha_max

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
    """Obstacle slot centres ``[N+1, S, 2]`` at t = k dt and radii ``[S]``.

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
    """Candidate warm start: states ``[N+1, 5]`` and controls ``[N, 2]``.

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
            self._nlp = CasadiNLP(config, config.solver)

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
            code, iters, _ = gn_sqp(ref, x0, obs, rad, Xw, Uw, cfg.dt, cfg.rk4_steps, cfg.q_pos,
                                     cfg.q_terminal, cfg.r_control, cfg.slack_l1, cfg.slack_l2, cfg.v_min,
                                     cfg.v_max, cfg.omega_max, cfg.accel_max, cfg.alpha_max,
                                     cfg.max_sqp_iters, cfg.sqp_tol, cfg.qp_max_iters, cfg.qp_tol)
            status = {0: "converged", 1: "max_iter", 2: "qp_failure"}[int(code)]
            solver_ok = code in (0, 1)
            U = np.clip(Uw, [-cfg.accel_max, -cfg.alpha_max], [cfg.accel_max, cfg.alpha_max])
        else:
            _, U, status, iters, _ = self._nlp.solve(ref, x0, obs, rad, Xw, Uw)
            solver_ok = status in CASADI_OK
            U = np.clip(U, [-cfg.accel_max, -cfg.alpha_max], [cfg.accel_max, cfg.alpha_max])
        X = rollout_nodes(x0, np.ascontiguousarray(U), cfg.dt, cfg.rk4_steps)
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
# action extraction and fallback
# ---------------------------------------------------------------------------------------------
def controlled_stop(v_prev: float, w_prev: float, accel_max: float = 1.5, alpha_max: float = math.pi,
                    dt_env: float = 0.25):
    """Controlled stop: v = max(0, v_prev - 1.5 * 0.25); omega moves toward 0 by pi * 0.25."""
    if not (np.isfinite(v_prev) and np.isfinite(w_prev)):
        raise ValueError(f"controlled_stop: v_prev and w_prev must be finite, got {v_prev!r}, {w_prev!r}")
    v = max(0.0, float(v_prev) - accel_max * dt_env)
    dw = alpha_max * dt_env
    w = float(w_prev)
    w = math.copysign(max(0.0, abs(w) - dw), w) if w != 0.0 else 0.0
    return v, w


def extract_action(result_or_states: Union[ProjectionResult, np.ndarray], v_prev: float, w_prev: float,
                   dt_env: float = 0.25, node_dt: float = PLAN_DT, v_max: float = 1.0, omega_max: float = math.pi,
                   dv_max: float = 0.375, dw_max: float = 0.785):
    """Command (v, omega) from the projected states at t = dt_env.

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

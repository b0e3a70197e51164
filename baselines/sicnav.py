"""SICNav: bilevel MPC with the pedestrians' ORCA responses as KKT constraints.

The planner solves, every 0.25 s step, the NLP of :mod:`baselines.sicnav_ocp`:
a 4-step x 0.25 s unicycle MPC (cost: distance to the goal, terminal weight 100,
turn-rate weight 0.1; soft disc constraints to every pedestrian and soft capsule
constraints to the nearest map segments) whose pedestrian predictions come from one
of three models, chosen by the constructor:

* ``human_model="orca", robot_in_lower_level=True`` (**default, the original
  algorithm**): every pedestrian's step-``k`` velocity is its ORCA choice
  (envs.orca's half-plane geometry, symbolically) among the other pedestrians *and
  the robot*, as a QP whose KKT conditions are constraints of the MPC, so the plan
  "knows" how the pedestrians will react to it.  Our pedestrians ignore the robot
  (CrowdNav's invisible robot), so this model is wrong in the way SICNav is when
  deployed among non-reactive agents: it expects them to take half of every
  avoidance manoeuvre, and it collides when they do not (about 25 % of the
  random_crowd episodes; see the issue-7 report).
* ``human_model="orca", robot_in_lower_level=False``: the pedestrians' ORCA among
  themselves only (what our simulator does).  The prediction no longer depends on the
  plan, so it is computed with :func:`envs.orca.orca_velocities` directly (no KKT) and
  handed to the same MPC as fixed trajectories.
* ``human_model="cv"``: constant-velocity pedestrians (the MPC-CVMM baseline).

Pedestrian goals: ``privileged=True`` uses the true goals of :class:`SceneInfo`
(SICNav-p), matched to the observed pedestrians (the observation lists them nearest
first without identities) by :class:`GoalMatcher`; ``privileged=False`` uses
``position + goal_time x velocity`` (SICNav-np, 2 s).  The lower level uses the
simulator's ORCA parameters (time horizon 2 s, neighbour distance 10 m, radius margin
0.01 m, max speed ``ped_max_speed``) rather than the original's model values
(radius 0.35, horizon 2.5 s, max speed 1.2), so that with true goals it is the
simulator's own pedestrian model.

Deviations from the SICNav paper, all for speed or for our simulator, each a config key:

* ``kkt_ped_lines="frozen"``: the half-planes *between* pedestrians come from the
  numeric ORCA response to the warm-start plan; the robot's half-plane in every
  pedestrian's problem stays symbolic ("symbolic" = the original, ~10x slower);
* ``complementarity="fb"``: the relaxed complementarity ``lambda (-g) = rho`` as a
  smoothed Fischer-Burmeister equation, ``rho = 1e-8`` (the original: 1e-10 in product
  form, available as ``"relaxed"``);
* ``swept_collision=True``: the pedestrian discs hold over each step's straight-line
  motion (the simulator's swept collision test), not only at the step's end;
* the velocity QP's slack weight ``orca_slack_weight = 1e4`` (so the QP's answer is
  within 1e-4 of linearProgram2's), the MPC's slack penalties ``1e4 s + 1e6 s^2``.

Warm start ("essential"): the robot driven as an ORCA agent toward its
goal, converted to unicycle commands within the limits, rolled out with the
pedestrian model; or the previous solution shifted by one step, whichever scores
better on the MPC cost (a collision-free plan first).  The pedestrian KKT velocities
are initialised from the exact numeric ORCA response to that robot plan.

Solver: IPOPT (MUMPS) through a CasADi ``nlpsol`` built once per pedestrian count
and kept for the planner's lifetime (a cache of at most ``num_observed + 1`` NLPs,
~0.1-1 s each to build), warm-started with the primal guess only (stack-notes 3),
iteration cap ``max_iter``.  When IPOPT neither converges nor stops at the cap with a
feasible iterate, the planner falls back to the first action of the warm-start plan
if that plan is predicted collision-free, otherwise to a controlled stop (maximum
braking, turn rate toward 0).  :meth:`step_info` returns ``solve_ms``,
``solve_cpu_ms``, ``solve_failed``, ``fallback``, ``solve_capped``, ``iterations`` and
``act_ms`` of the last step (the evaluator stores their per-episode means).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, fields
from typing import Optional

import numpy as np
from scipy.optimize import linear_sum_assignment

from baselines.sicnav_ocp import PED_LINE_MODES, NumericOrcaLines, OcpSettings, SicnavOCP
from envs.geometry import swept_min_distance, wrap_angle
from envs.orca import Obstacles, OrcaParams, orca_velocities, preferred_velocities
from envs.simulator import SimConfig
from envs.types import Observation, RobotLimits
from envs.validation import check_number
from planners.base import Planner, PlannerMetadata, SceneInfo

HUMAN_MODELS = ("orca", "cv")
COMPLEMENTARITY = ("fb", "relaxed")


# ---------------------------------------------------------------------------------------------
# Configuration
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SicnavConfig:
    """Constructor keywords of :class:`SicnavPlanner` (all validated; defaults = the SICNav paper's)."""

    name: str = "sicnav"
    privileged: bool = True
    human_model: str = "orca"  # "orca" or "cv"
    robot_in_lower_level: bool = True
    kkt_ped_lines: str = "frozen"  # "frozen" or "symbolic" pedestrian-pedestrian half-planes (see module doc)
    horizon: int = 4
    goal_weight: float = 1.0
    terminal_goal_weight: float = 100.0
    omega_weight: float = 0.1
    slack_weight_l1: float = 1e4
    slack_weight_l2: float = 1e6
    orca_slack_weight: float = 1e4
    complementarity: str = "fb"  # "fb" (smoothed Fischer-Burmeister) or "relaxed" (the SICNav paper's product form)
    complementarity_relax: float = 1e-8
    collision_buffer: float = 0.03
    swept_collision: bool = True
    goal_time: float = 2.0  # SICNav-np: goal = position + goal_time * velocity
    ped_max_speed: float = 1.0
    orca_time_horizon: float = 2.0
    orca_time_horizon_obst: float = 0.5
    orca_neighbor_dist: float = 10.0
    orca_radius_margin: float = 0.01
    n_segments: int = 8  # static segment slots of the robot's capsule constraints (maps only)
    segment_range: float = 3.0
    n_ped_obstacle_lines: int = 4  # static half-plane slots per pedestrian and KKT step (maps only)
    max_iter: int = 40
    tol: float = 1e-6
    accept_violation: float = 1e-4
    max_cpu_time: float = 1e6

    def __post_init__(self):
        def num(key, lo=0.0, strict=False, integer=False):
            check_number(getattr(self, key), f"SicnavConfig.{key}", lo=lo, strict=strict, integer=integer)

        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"SicnavConfig.name = {self.name!r}: must be a non-empty string")
        for key in ("privileged", "robot_in_lower_level", "swept_collision"):
            if not isinstance(getattr(self, key), (bool, np.bool_)):
                raise ValueError(f"SicnavConfig.{key} = {getattr(self, key)!r}: must be true or false")
        if self.human_model not in HUMAN_MODELS:
            raise ValueError(f"SicnavConfig.human_model = {self.human_model!r}: allowed values are {HUMAN_MODELS}")
        if self.kkt_ped_lines not in PED_LINE_MODES:
            raise ValueError(f"SicnavConfig.kkt_ped_lines = {self.kkt_ped_lines!r}: allowed values are "
                             f"{PED_LINE_MODES}")
        num("horizon", 1, integer=True)
        for key in ("goal_weight", "terminal_goal_weight", "omega_weight", "slack_weight_l1", "slack_weight_l2",
                    "collision_buffer", "orca_radius_margin", "complementarity_relax", "segment_range"):
            num(key, 0.0)
        if self.complementarity not in COMPLEMENTARITY:
            raise ValueError(f"SicnavConfig.complementarity = {self.complementarity!r}: allowed values are "
                             f"{COMPLEMENTARITY}")
        for key in ("orca_slack_weight", "goal_time", "ped_max_speed", "orca_time_horizon",
                    "orca_time_horizon_obst", "orca_neighbor_dist", "tol", "accept_violation", "max_cpu_time"):
            num(key, 0.0, strict=True)
        for key in ("n_segments", "n_ped_obstacle_lines", "max_iter"):
            num(key, 0, integer=True)

    @property
    def uses_kkt(self) -> bool:
        return self.human_model == "orca" and bool(self.robot_in_lower_level)

    def orca_params(self) -> OrcaParams:
        return OrcaParams(neighbor_dist=float(self.orca_neighbor_dist), max_neighbors=10,
                          time_horizon=float(self.orca_time_horizon),
                          time_horizon_obst=float(self.orca_time_horizon_obst),
                          radius_margin=float(self.orca_radius_margin))

    def ocp_settings(self, dt: float, limits: RobotLimits) -> OcpSettings:
        return OcpSettings(
            horizon=int(self.horizon), dt=float(dt), v_min=float(limits.v_min), v_max=float(limits.v_max),
            omega_max=float(limits.omega_max), dv_max=float(limits.accel_max * dt),
            domega_max=float(limits.alpha_max * dt), goal_weight=float(self.goal_weight),
            terminal_goal_weight=float(self.terminal_goal_weight), omega_weight=float(self.omega_weight),
            slack_weight_l1=float(self.slack_weight_l1), slack_weight_l2=float(self.slack_weight_l2),
            collision_buffer=float(self.collision_buffer), swept_collision=bool(self.swept_collision),
            orca_time_horizon=float(self.orca_time_horizon),
            orca_neighbor_dist=float(self.orca_neighbor_dist), orca_radius_margin=float(self.orca_radius_margin),
            orca_slack_weight=float(self.orca_slack_weight), complementarity_relax=float(self.complementarity_relax),
            complementarity=str(self.complementarity), max_iter=int(self.max_iter), tol=float(self.tol),
            accept_violation=float(self.accept_violation), max_cpu_time=float(self.max_cpu_time))


# ---------------------------------------------------------------------------------------------
# Privileged goals: match SceneInfo.ped_goals to the (anonymous, nearest-first) observations
# ---------------------------------------------------------------------------------------------


class GoalMatcher:
    """Tracks the observed pedestrians and assigns each a true goal (SICNav-p).

    Tracking is exact in the simulator: a pedestrian observed at ``(p, v)`` was at
    ``p - dt v`` one step earlier.  Each track accumulates, for every goal ``g``, the
    squared difference between its observed velocities and CrowdNav's preferred
    velocity toward ``g`` from its previous position; goals go to tracks by a
    minimum-cost assignment.  A track with no informative observation yet (all
    speeds below ``min_speed``) has no goal (``NaN``).
    """

    def __init__(self, goals: np.ndarray, dt: float, gate: float = 0.3, min_speed: float = 0.05):
        self.goals = np.asarray(goals, dtype=np.float64).reshape(-1, 2)
        self.dt = float(dt)
        self.gate = float(gate)
        self.min_speed = float(min_speed)
        self._pos = np.zeros((0, 2))
        self._cost = np.zeros((0, self.goals.shape[0]))
        self._informed = np.zeros(0, dtype=bool)

    def update(self, peds: np.ndarray) -> np.ndarray:
        """Goals ``[n, 2]`` (NaN rows where unknown) for the observed rows ``peds [n, 4]``."""
        n, G = peds.shape[0], self.goals.shape[0]
        if n == 0:
            self._pos, self._cost, self._informed = np.zeros((0, 2)), np.zeros((0, G)), np.zeros(0, bool)
            return np.zeros((0, 2))
        pos, vel = peds[:, :2], peds[:, 2:4]
        prev = pos - self.dt * vel
        cost = np.zeros((n, G))
        informed = np.zeros(n, dtype=bool)
        if self._pos.shape[0]:
            d = np.linalg.norm(prev[:, None, :] - self._pos[None, :, :], axis=2)
            rows, cols = linear_sum_assignment(d)
            for r, c in zip(rows, cols):
                if d[r, c] < self.gate:
                    cost[r] = self._cost[c]
                    informed[r] = self._informed[c]
        if G:
            speed = np.linalg.norm(vel, axis=1)
            moving = speed > self.min_speed
            off = self.goals[None, :, :] - prev[:, None, :]
            pref = off / np.maximum(np.linalg.norm(off, axis=2, keepdims=True), 1.0)
            step_cost = np.sum((vel[:, None, :] - pref) ** 2, axis=2)
            cost[moving] += step_cost[moving]
            informed |= moving
        self._pos, self._cost, self._informed = pos.copy(), cost, informed
        out = np.full((n, 2), np.nan)
        if G and informed.any():
            idx = np.flatnonzero(informed)
            rows, cols = linear_sum_assignment(cost[idx])
            out[idx[rows]] = self.goals[cols]
        return out


# ---------------------------------------------------------------------------------------------
# Numeric helpers (warm start, prediction, fallback)
# ---------------------------------------------------------------------------------------------


def unicycle_rollout(state: np.ndarray, controls: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Positions (K, 2) and world velocities (K, 2) after each control (the simulator's unicycle step)."""
    x, y, th = float(state[0]), float(state[1]), float(state[2])
    pos, vel = [], []
    for v, w in controls:
        th = th + dt * w
        x, y = x + dt * v * math.cos(th), y + dt * v * math.sin(th)
        pos.append((x, y))
        vel.append((v * math.cos(th), v * math.sin(th)))
    return np.asarray(pos).reshape(-1, 2), np.asarray(vel).reshape(-1, 2)


def clip_controls(controls: np.ndarray, v_prev: float, w_prev: float, dv: float, dw: float,
                  limits: RobotLimits) -> np.ndarray:
    """Clip a control sequence to the box and the per-step change limits, step by step."""
    out = np.array(controls, dtype=np.float64).reshape(-1, 2)
    for k in range(out.shape[0]):
        out[k, 0] = min(max(out[k, 0], max(limits.v_min, v_prev - dv)), min(limits.v_max, v_prev + dv))
        out[k, 1] = min(max(out[k, 1], max(-limits.omega_max, w_prev - dw)), min(limits.omega_max, w_prev + dw))
        v_prev, w_prev = out[k]
    return out


def velocity_to_unicycle(vdes: np.ndarray, theta: float, v_prev: float, w_prev: float, dt: float,
                         limits: RobotLimits) -> tuple[float, float]:
    """A unicycle command that tracks a holonomic velocity: turn toward it, then drive its projection."""
    speed = float(np.hypot(vdes[0], vdes[1]))
    dv, dw = limits.accel_max * dt, limits.alpha_max * dt
    if speed < 1e-6:
        w = 0.0
    else:
        w = float(wrap_angle(math.atan2(vdes[1], vdes[0]) - theta)) / dt
    w = min(max(w, max(-limits.omega_max, w_prev - dw)), min(limits.omega_max, w_prev + dw))
    th_new = theta + dt * w
    v = speed * max(math.cos(math.atan2(vdes[1], vdes[0]) - th_new), 0.0) if speed >= 1e-6 else 0.0
    v = min(max(v, max(limits.v_min, v_prev - dv)), min(limits.v_max, v_prev + dv))
    return v, w


# ---------------------------------------------------------------------------------------------
# The planner
# ---------------------------------------------------------------------------------------------


class SicnavPlanner(Planner):
    """SICNav (T-RO 2024) and its variants SICNav-np and MPC-CVMM; see the module docstring.

    Constructor keywords are the fields of :class:`SicnavConfig` (a bad value raises
    ``ValueError`` naming the key).  ``metadata.privileged`` is True when the true
    pedestrian goals are read (``privileged=True`` with the ORCA model).
    """

    supports_batch = False

    def __init__(self, **kwargs):
        unknown = sorted(set(kwargs) - {f.name for f in fields(SicnavConfig)})
        if unknown:
            raise ValueError(f"SicnavPlanner: unknown config key(s) {unknown}; allowed keys are "
                             f"{sorted(f.name for f in fields(SicnavConfig))}")
        self.config = cfg = SicnavConfig(**kwargs)
        self.metadata = PlannerMetadata(name=cfg.name, kinematics="unicycle", stochastic=False,
                                        privileged=bool(cfg.privileged) and cfg.human_model == "orca")
        self._orca = cfg.orca_params()
        self._ocps: dict[tuple, SicnavOCP] = {}
        self._info: dict = {}
        self._plan: Optional[np.ndarray] = None
        self._lines = NumericOrcaLines(cfg.orca_time_horizon, 0.25, cfg.orca_neighbor_dist, cfg.orca_radius_margin)

    # -- episode ---------------------------------------------------------------------------
    def reset(self, scene_info: SceneInfo) -> None:
        cfg = self.config
        self._scene = scene_info
        self._dt = float(scene_info.dt)
        self._robot_radius = float(scene_info.robot_radius)
        if self._lines.dt != self._dt:
            self._lines = NumericOrcaLines(cfg.orca_time_horizon, self._dt, cfg.orca_neighbor_dist,
                                           cfg.orca_radius_margin)
        self._limits = scene_info.limits
        self._prev_u: Optional[np.ndarray] = None
        self._plan = None
        self._info = {}
        self._matcher = None
        if cfg.privileged and cfg.human_model == "orca" and scene_info.ped_goals is not None:
            self._matcher = GoalMatcher(scene_info.ped_goals, self._dt)
        occ = scene_info.occupancy
        if occ is not None:
            self._obstacles = Obstacles.from_occupancy(occ)
            segs = []
            for poly in self._obstacles.polygons():
                for k in range(poly.shape[0]):
                    segs.append(np.concatenate([poly[k], poly[(k + 1) % poly.shape[0]]]))
            self._segments = np.asarray(segs, dtype=np.float64).reshape(-1, 4)
        else:
            self._obstacles = None
            self._segments = np.zeros((0, 4))
        if scene_info.ped_radii is not None:
            # build the NLP for the expected number of observed pedestrians now, not inside act()
            self.ocp(min(len(scene_info.ped_radii), SimConfig().num_observed), occ is not None)

    def ocp(self, n_humans: int, has_map: bool) -> SicnavOCP:
        """The NLP for ``n_humans`` pedestrians (built on first use, then cached)."""
        cfg = self.config
        key = (int(n_humans), bool(has_map))
        if key not in self._ocps:
            self._ocps[key] = SicnavOCP(
                cfg.ocp_settings(self._dt, self._limits), n_humans=int(n_humans),
                n_segments=cfg.n_segments if has_map else 0,
                human_model="kkt" if cfg.uses_kkt else "given",
                n_ped_obstacle_lines=cfg.n_ped_obstacle_lines if has_map else 0, ped_lines=cfg.kkt_ped_lines)
        return self._ocps[key]

    def step_info(self) -> dict:
        return dict(self._info)

    def last_plan(self) -> Optional[np.ndarray]:
        return None if self._plan is None else self._plan.copy()

    # -- prediction --------------------------------------------------------------------------
    def _ped_goals(self, peds: np.ndarray) -> np.ndarray:
        cfg = self.config
        np_goals = peds[:, :2] + cfg.goal_time * peds[:, 2:4]
        if self._matcher is None:
            return np_goals
        goals = self._matcher.update(peds)
        unknown = ~np.all(np.isfinite(goals), axis=1)
        goals[unknown] = np_goals[unknown]
        return goals

    def _ped_orca(self, pos, vel, goals, radii, robot_pos=None, robot_vel=None) -> np.ndarray:
        """One ORCA velocity per pedestrian (the robot, when given, as a neighbour that does not move by ORCA)."""
        n = pos.shape[0]
        pref = preferred_velocities(pos, goals)
        vmax = np.full(n, self.config.ped_max_speed)
        if robot_pos is None:
            return orca_velocities(pos, vel, pref, radii, vmax, self._dt, self._orca, self._obstacles)
        P = np.vstack([pos, robot_pos[None, :]])
        V = np.vstack([vel, robot_vel[None, :]])
        pref = np.vstack([pref, robot_vel[None, :]])
        r = np.append(radii, self._robot_radius)
        vm = np.append(vmax, self._limits.v_max)
        act = np.append(np.ones(n, dtype=bool), False)
        return orca_velocities(P, V, pref, r, vm, self._dt, self._orca, self._obstacles, act)[:n]

    def _ped_rollout(self, peds, goals, radii, robot_xy, robot_vel, with_robot: bool):
        """Pedestrian velocities (n, K, 2) over steps 0..K-1 and positions (n, K, 2) at steps 1..K."""
        K = self.config.horizon
        n = peds.shape[0]
        pos, vel = peds[:, :2].copy(), peds[:, 2:4].copy()
        vels = np.zeros((n, K, 2))
        out = np.zeros((n, K, 2))
        for k in range(K):
            if self.config.human_model == "cv":
                nv = peds[:, 2:4]
            elif with_robot:
                nv = self._ped_orca(pos, vel, goals, radii, robot_xy[k], robot_vel[k])
            else:
                nv = self._ped_orca(pos, vel, goals, radii)
            pos = pos + self._dt * nv
            vel = nv
            vels[:, k] = nv
            out[:, k] = pos
        return vels, out

    # -- warm start ------------------------------------------------------------------------
    def _orca_robot_controls(self, robot, goal, peds, goals, radii) -> np.ndarray:
        """The robot driven as an ORCA agent toward its goal for K steps (the SICNav paper's warm start)."""
        K = self.config.horizon
        lim, dt = self._limits, self._dt
        x, y, th, v, w = (float(a) for a in robot[:5])
        pos, vel = peds[:, :2].copy(), peds[:, 2:4].copy()
        n = pos.shape[0]
        controls = np.zeros((K, 2))
        for k in range(K):
            rp = np.array([x, y])
            rv = v * np.array([math.cos(th), math.sin(th)])
            P = np.vstack([pos, rp[None, :]])
            V = np.vstack([vel, rv[None, :]])
            pref = np.vstack([preferred_velocities(pos, goals), preferred_velocities(rp[None], goal[None])])
            r = np.append(radii, self._robot_radius + self.config.collision_buffer)
            vm = np.append(np.full(n, self.config.ped_max_speed), lim.v_max)
            new = orca_velocities(P, V, pref, r, vm, dt, self._orca, self._obstacles)
            v, w = velocity_to_unicycle(new[n], th, v, w, dt, lim)
            controls[k] = v, w
            th = th + dt * w
            x, y = x + dt * v * math.cos(th), y + dt * v * math.sin(th)
            if self.config.human_model == "cv":
                nv = vel
            elif self.config.uses_kkt:
                nv = self._ped_orca(pos, vel, goals, radii, rp, rv)
            else:
                nv = self._ped_orca(pos, vel, goals, radii)
            pos, vel = pos + dt * nv, nv
        return controls

    def _score(self, controls, robot, goal, ped_p0, ped_xy, radii) -> tuple[float, float]:
        """(MPC cost without slacks, worst disc violation) of a plan against predicted pedestrians.

        With ``swept_collision`` the distance of each step is the swept one
        (:func:`envs.geometry.swept_min_distance`), as in the simulator.
        """
        cfg = self.config
        rxy, _ = unicycle_rollout(robot, controls, self._dt)
        K = rxy.shape[0]
        w = np.full(K, cfg.goal_weight)
        w[-1] = cfg.terminal_goal_weight
        cost = 0.5 * float(np.sum(w * np.sum((rxy - goal) ** 2, axis=1))) + \
            0.5 * cfg.omega_weight * float(np.sum(controls[:, 1] ** 2))
        viol = 0.0
        if ped_xy.shape[0]:
            if cfg.swept_collision:
                r_all = np.vstack([robot[None, :2], rxy])
                p_all = np.concatenate([ped_p0[:, None, :], ped_xy], axis=1)
                d = np.stack([swept_min_distance(r_all[k], r_all[k + 1], p_all[:, k], p_all[:, k + 1])
                              for k in range(K)], axis=1)
            else:
                d = np.linalg.norm(rxy[None, :, :] - ped_xy, axis=2)
            need = self._robot_radius + radii[:, None] + cfg.collision_buffer
            viol = float(np.max(np.maximum(need - d, 0.0)))
        return cost, viol

    # -- act -------------------------------------------------------------------------------
    def act(self, obs: Observation) -> tuple[float, float]:
        cfg = self.config
        t_start = time.perf_counter()
        dt, lim = self._dt, self._limits
        self._robot_radius = float(obs.robot_radius)
        robot = np.asarray(obs.robot, dtype=np.float64)
        goal = np.asarray(obs.goal, dtype=np.float64)
        mask = np.asarray(obs.pedestrian_mask, dtype=bool)
        peds = np.asarray(obs.pedestrians, dtype=np.float64)[mask]
        n = peds.shape[0]
        radii = (np.asarray(obs.pedestrian_radii, dtype=np.float64)[mask] if obs.pedestrian_radii is not None
                 else np.full(n, 0.25))
        goals = self._ped_goals(peds)
        dv, dw = lim.accel_max * dt, lim.alpha_max * dt
        v_cur, w_cur = float(robot[3]), float(robot[4])
        has_map = self._obstacles is not None
        ocp = self.ocp(n, has_map)

        # candidate warm starts
        cands = [self._orca_robot_controls(robot, goal, peds, goals, radii)]
        if self._prev_u is not None:
            shifted = np.vstack([self._prev_u[1:], self._prev_u[-1:]])
            cands.append(clip_controls(shifted, v_cur, w_cur, dv, dw, lim))
        best = None
        for c in cands:
            rxy, rvel = unicycle_rollout(robot, c, dt)
            rxy_all = np.vstack([robot[None, :2], rxy])
            rvel_all = np.vstack([v_cur * np.array([[math.cos(robot[2]), math.sin(robot[2])]]), rvel])
            pvel, pxy = self._ped_rollout(peds, goals, radii, rxy_all, rvel_all, with_robot=cfg.uses_kkt)
            cost, viol = self._score(c, robot, goal, peds[:, :2], pxy, radii)
            key = (viol > 1e-6, cost if viol <= 1e-6 else viol)
            if best is None or key < best[0]:
                best = (key, c, pvel, pxy, viol)
        _, u_ws, pvel_ws, pxy_ws, viol_ws = best

        params, x_init = self._pack(ocp, robot, goal, peds, goals, radii, u_ws, pvel_ws, pxy_ws)
        res = ocp.solve(params, x_init)
        failed = not res.success
        fallback = False
        if not failed:
            u = res.controls
            self._prev_u = u.copy()
            self._plan = res.robot_xy
        else:
            self._prev_u = None
            if viol_ws <= 1e-6:
                u = u_ws
                fallback = True
            else:
                u = np.array([[max(lim.v_min, v_cur - dv), min(max(0.0, w_cur - dw), w_cur + dw)]])
                fallback = True
            self._plan = unicycle_rollout(robot, u, dt)[0]
        v, w = clip_controls(u[:1], v_cur, w_cur, dv, dw, lim)[0]
        self._info = {"solve_ms": res.solve_ms, "solve_cpu_ms": res.solve_cpu_ms, "solve_failed": int(failed),
                      "fallback": int(fallback), "solve_capped": int(res.capped), "iterations": res.iterations,
                      "act_ms": 1e3 * (time.perf_counter() - t_start)}
        return float(v), float(w)

    def _pack(self, ocp: SicnavOCP, robot, goal, peds, goals, radii, u_ws, pvel_ws, pxy_ws):
        """Parameters and the primal warm start of the NLP."""
        cfg = self.config
        n, K = peds.shape[0], cfg.horizon
        vals = {"x0": robot[:5], "goal": goal, "r_robot": [self._robot_radius], "ped_r": radii,
                "ped_p0": peds[:, :2]}
        segs = np.zeros((ocp.S, 5))
        if ocp.S and self._segments.shape[0]:
            a, b = self._segments[:, :2], self._segments[:, 2:]
            ab = b - a
            t = np.clip(np.einsum("ij,ij->i", robot[None, :2] - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab),
                                                                                  1e-12), 0, 1)
            d = np.linalg.norm(robot[None, :2] - a - t[:, None] * ab, axis=1)
            order = np.argsort(d)[:ocp.S]
            order = order[d[order] <= cfg.segment_range]
            segs[:len(order), :4] = self._segments[order]
            segs[:len(order), 4] = 1.0
        vals["seg"] = segs
        X = ocp.X
        xv = {"u": u_ws}
        if ocp.human_model == "kkt":
            vals.update(ped_vel0=pvel_ws[:, 0] if n else np.zeros((0, 2)), ped_goal=goals,
                        ped_vmax=np.full(n, cfg.ped_max_speed))
            if ocp.M and self._obstacles is not None and n:
                vals["ped_olines"] = self._ped_obstacle_lines(ocp, peds, pvel_ws, pxy_ws, radii)
            if ocp.frozen:
                vals["ped_plines"] = np.stack([self._lines(pxy_ws[:, k - 1], pvel_ws[:, k - 1], radii)
                                               for k in range(1, K)], axis=1) if K > 1 else None
            if ocp.kkt:
                xv["hv"] = pvel_ws[:, 1:]
        else:
            vals["ped_traj"] = pxy_ws
        return ocp.P.pack(vals), X.pack(xv)

    def _ped_obstacle_lines(self, ocp, peds, pvel_ws, pxy_ws, radii) -> np.ndarray:
        """Static ORCA half-planes of each pedestrian at the warm-start states of steps 1..K-1 (envs.orca)."""
        from envs.orca import obstacle_lines

        cfg = self.config
        K, M, n = cfg.horizon, ocp.M, peds.shape[0]
        ob = self._obstacles
        out = np.zeros((n, max(K - 1, 0), M, 5))
        m = ob.num_vertices
        lp, ld = np.zeros((max(m, 1), 2)), np.zeros((max(m, 1), 2))
        idx, dist = np.zeros(max(m, 1), np.int64), np.zeros(max(m, 1))
        for i in range(n):
            r = radii[i] + cfg.orca_radius_margin
            for k in range(1, K):
                px, py = pxy_ws[i, k - 1]
                vx, vy = pvel_ws[i, k - 1]
                nl = obstacle_lines(px, py, vx, vy, r, cfg.ped_max_speed, cfg.orca_time_horizon_obst,
                                     ob.vertices, ob.next, ob.prev, ob.unit_dir, ob.is_convex, idx, dist, lp, ld)
                nl = min(nl, M)
                out[i, k - 1, :nl, :2] = lp[:nl]
                out[i, k - 1, :nl, 2:4] = ld[:nl]
                out[i, k - 1, :nl, 4] = 1.0
        return out

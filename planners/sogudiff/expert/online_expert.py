"""The online expert: the sampling expert replanned every step (the paper's "online expert" ablation).

Each ``act`` builds the robot-centric conditioning from the observation (ego-frame
goal, the 10 nearest pedestrians, the local map crop, the carried-over (v0, omega0)),
runs :class:`planners.sogudiff.expert.sampling.SamplingExpert` for the current style and
executes the first 0.25 s of the best mode.  As in the paper's ablation ("run
online as a policy, with an ensuing projection layer"), the best mode is by
default passed through the same feasibility projection as SoGuDiff
(:mod:`planners.sogudiff.projection.ocp`, 0.65 m clearance) and the command is the
projected state at t = 0.25 s, or a controlled stop when the
projection is rejected; with ``use_projection=false`` the command is the
expert's own planned (v, omega) at t = 0.25 s, clipped to the robot's limits.
The style is a constructor argument and can be changed during an episode with
:meth:`set_style`.
"""

from __future__ import annotations

import math
import time
from typing import Optional

import numpy as np

from envs.types import Observation
from planners.base import Planner, PlannerMetadata, SceneInfo, validate_style


class OnlineExpertPlanner(Planner):
    """Style-steerable sampling-based planner; see the module docstring."""

    metadata = PlannerMetadata(name="sogudiff_expert", kinematics="unicycle", stochastic=True)

    def __init__(self, style=(0.0, 0.0, 0.0, 0.0), budget: str = "default", seed: int = 0,
                 execute_time: float = 0.25, use_projection: bool = True):
        from planners.sogudiff.expert.sampling import SamplingExpert, get_budget
        from planners.sogudiff.projection.ocp import FeasibilityProjection

        self.style = validate_style(style, name="style")
        get_budget(budget)
        if not 0.05 <= float(execute_time) <= 1.55:
            raise ValueError(f"execute_time = {execute_time!r}; allowed range [0.05, 1.55] s")
        self.budget = budget
        self.execute_index = int(round(float(execute_time) / 0.05))
        self._expert = SamplingExpert(budget=budget, seed=int(seed))
        self._step = 0
        self._episode_seed = 0
        self._plan_world: Optional[np.ndarray] = None
        self._info: dict = {}
        self._projection = FeasibilityProjection() if use_projection else None

    def set_style(self, style) -> None:
        self.style = validate_style(style, name="style")

    def reset(self, scene_info: SceneInfo) -> None:
        self._step = 0
        self._episode_seed = int(scene_info.seed)
        self._limits = scene_info.limits
        self._dt = scene_info.dt
        self._plan_world = None

    def act(self, obs: Observation) -> tuple[float, float]:
        t0 = time.perf_counter()
        v0 = float(np.clip(obs.robot[3], 0.0, 1.0))
        w0 = float(np.clip(obs.robot[4], -math.pi, math.pi))
        peds = obs.ego_pedestrians()[obs.pedestrian_mask]
        occ = obs.local_map if obs.has_map else None
        res = self._expert.plan(v0, w0, obs.ego_goal(), peds, occ, self.style,
                                rng_seed=(self._episode_seed * 1009 + self._step) % (2**31 - 1))
        mode = res.best_mode
        xy = mode.traj_full[:, :2]
        stopped = 0.0
        if self._projection is not None:
            from planners.sogudiff.projection.ocp import nearest_static_cells, projected_command

            cells = nearest_static_cells(obs.local_map) if obs.has_map else np.zeros((0, 2))
            proj = self._projection.solve(xy, v0, w0, peds, cells)
            v, w, was_stopped = projected_command(proj, v0, w0, dt_env=self._dt)
            stopped = float(was_stopped)
            if proj.accepted:
                xy = proj.states[:, :2]
        else:
            k = min(self.execute_index, mode.traj_full.shape[0] - 1)
            v, w = float(mode.traj_full[k, 3]), float(mode.traj_full[k, 4])
            lim = self._limits
            dv, dw = lim.accel_max * self._dt, lim.alpha_max * self._dt
            v = float(np.clip(v, max(lim.v_min, v0 - dv), min(lim.v_max, v0 + dv)))
            w = float(np.clip(w, max(-lim.omega_max, w0 - dw), min(lim.omega_max, w0 + dw)))
        c, s = math.cos(obs.heading), math.sin(obs.heading)
        self._plan_world = obs.position + xy @ np.array([[c, s], [-s, c]])
        self._info = {"plan_ms": 1e3 * (time.perf_counter() - t0), "stopping": float(res.stopping_optimal),
                      "projection_stop": stopped}
        self._step += 1
        return v, w

    def last_plan(self) -> Optional[np.ndarray]:
        return self._plan_world

    def step_info(self) -> dict:
        return dict(self._info)

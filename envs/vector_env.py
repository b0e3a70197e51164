"""``CrowdNavVectorEnv``: many scenes of the crowd environment stepped in one call.

A ``gymnasium.vector.VectorEnv`` with the spaces, scene draws, reward and autoreset of
``SyncVectorEnv([CrowdNavEnv, ...])`` (gymnasium's default next-step autoreset: the step after an
episode ends resets that environment and returns its first observation with reward 0), but every
step is a handful of array operations over all scenes instead of one Python simulator per scene:
the robots' limits and unicycle update, one compiled ORCA call for the pedestrians of every scene
(:func:`envs.orca.orca_velocities_scenes`), the swept robot-pedestrian test, the goal and timeout
tests and the observation (the ``P`` nearest pedestrians of each scene) on padded ``[B, N]``
arrays.  The semantics are :class:`envs.simulator.CrowdSim`'s; the reward is the same
:class:`envs.crowd_env.RewardConfig`.

Scope: scenes without a static map and pedestrians that ignore the robot (``robot_visible`` false),
e.g. ``random_crowd`` and ``circle_crossing``; other scenes raise (use ``SyncVectorEnv``).
"""

from __future__ import annotations

import math
from typing import Optional

import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from envs.crowd_env import CrowdNavEnv, RewardConfig
from envs.geometry import wrap_angle
from envs.orca import orca_velocities_scenes
from envs.simulator import SimConfig, StepResult
from envs.types import Outcome, Scene


class CrowdNavVectorEnv(VectorEnv):
    """``num_envs`` scenes of ``suite`` in lockstep (module docstring)."""

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs: int, suite: str = "random_crowd", config: Optional[SimConfig] = None,
                 reward: Optional[RewardConfig] = None, index_range: Optional[tuple[int, int]] = None):
        single = CrowdNavEnv(suite=suite, config=config, reward=reward, index_range=index_range)
        self.config = single.config
        if self.config.robot_visible:
            raise ValueError("CrowdNavVectorEnv simulates pedestrians that ignore the robot (robot_visible=false)")
        self.suite, self.index_range, self.reward_config = suite, single.index_range, single.reward_config
        self.num_envs = int(num_envs)
        if self.num_envs < 1:
            raise ValueError(f"num_envs = {num_envs!r}; allowed: an integer >= 1")
        self.single_observation_space = single.observation_space
        self.single_action_space = single.action_space
        self.observation_space = batch_space(single.observation_space, self.num_envs)
        self.action_space = batch_space(single.action_space, self.num_envs)
        self._rngs = [seeding.np_random()[0] for _ in range(self.num_envs)]
        self._scenes: list[Optional[Scene]] = [None] * self.num_envs
        self._autoreset = np.zeros(self.num_envs, dtype=bool)
        self._alloc(0)

    # -- state --------------------------------------------------------------------------------
    def _alloc(self, n_max: int) -> None:
        B = self.num_envs
        self.robot = np.zeros((B, 5))
        self.goal = np.zeros((B, 2))
        self.robot_radius = np.full(B, 0.25)
        self.goal_tol = np.full(B, 0.25)
        self.steps = np.zeros(B, dtype=np.int64)
        self.outcome = [Outcome.RUNNING] * B
        self.n_max = n_max
        self.ped_pos = np.zeros((B, n_max, 2))
        self.ped_vel = np.zeros((B, n_max, 2))
        self.ped_goal = np.zeros((B, n_max, 2))
        self.ped_radius = np.zeros((B, n_max))
        self.ped_speed = np.zeros((B, n_max))
        self.ped_valid = np.zeros((B, n_max), dtype=bool)

    def _load(self, i: int, scene: Scene) -> None:
        if scene.occupancy is not None:
            raise ValueError(f"scene {scene.suite}[{scene.index}] has a map; CrowdNavVectorEnv steps map-free scenes")
        n = scene.num_pedestrians
        if n > self.n_max:  # grow the padded pedestrian axis
            old = {k: getattr(self, k) for k in ("ped_pos", "ped_vel", "ped_goal", "ped_radius", "ped_speed",
                                                 "ped_valid")}
            for k, arr in old.items():
                new = np.zeros((arr.shape[0], n, *arr.shape[2:]), dtype=arr.dtype)
                new[:, :arr.shape[1]] = arr
                setattr(self, k, new)
            self.n_max = n
        self._scenes[i] = scene
        self.robot[i] = [scene.robot_start[0], scene.robot_start[1], scene.robot_start[2], scene.robot_speed,
                         scene.robot_omega]
        self.goal[i] = scene.goal
        self.robot_radius[i] = scene.robot_radius
        tol = self.config.goal_tolerance
        self.goal_tol[i] = tol if tol is not None else scene.robot_radius
        self.steps[i] = 0
        self.outcome[i] = Outcome.RUNNING
        for arr in (self.ped_pos, self.ped_vel, self.ped_goal, self.ped_radius, self.ped_speed, self.ped_valid):
            arr[i] = 0
        self.ped_pos[i, :n] = scene.ped_positions
        self.ped_vel[i, :n] = scene.ped_velocities
        self.ped_goal[i, :n] = scene.ped_goals
        self.ped_radius[i, :n] = scene.ped_radii
        self.ped_speed[i, :n] = scene.ped_pref_speeds
        self.ped_valid[i, :n] = True

    def _reset_one(self, i: int, options: Optional[dict] = None) -> None:
        from envs.scenarios import get_scene

        options = options or {}
        scene = options.get("scene")
        if scene is None:
            index = options.get("index")
            if index is None:
                index = int(self._rngs[i].integers(self.index_range[0], self.index_range[1]))
            scene = get_scene(self.suite, int(index))
        self._load(i, scene)

    # -- gymnasium API ----------------------------------------------------------------------
    def reset(self, *, seed=None, options: Optional[dict] = None):
        """Reset every environment; ``seed`` (an int) seeds environment ``i`` with ``seed + i`` as
        ``SyncVectorEnv`` does, or give a list of seeds; ``options`` go to every environment."""
        if seed is not None:
            seeds = [seed + i for i in range(self.num_envs)] if isinstance(seed, int) else list(seed)
            self._rngs = [seeding.np_random(s)[0] for s in seeds]
        for i in range(self.num_envs):
            self._reset_one(i, options)
        self._autoreset[:] = False
        return self._observations(), self._infos(None, None)

    def step(self, actions):
        a = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, 2)
        if not np.all(np.isfinite(a)):
            raise ValueError("actions must be finite (v, omega) pairs")
        resetting = self._autoreset.copy()
        for i in np.flatnonzero(resetting):
            self._reset_one(i)
        live = ~resetting
        cfg = self.config
        dt = cfg.dt
        lim = cfg.limits
        # command limits (envs.robot.enforce_limits for every robot)
        v_prev, w_prev = self.robot[:, 3], self.robot[:, 4]
        v_lo = np.maximum(lim.v_min, v_prev - lim.accel_max * dt)
        v_hi = np.minimum(lim.v_max, v_prev + lim.accel_max * dt)
        bad = v_lo > v_hi
        v_lo = np.where(bad, np.minimum(np.maximum(v_prev, lim.v_min), lim.v_max), v_lo)
        v_hi = np.where(bad, v_lo, v_hi)
        w_lo = np.maximum(-lim.omega_max, w_prev - lim.alpha_max * dt)
        w_hi = np.minimum(lim.omega_max, w_prev + lim.alpha_max * dt)
        bad = w_lo > w_hi
        w_lo = np.where(bad, np.minimum(np.maximum(w_prev, -lim.omega_max), lim.omega_max), w_lo)
        w_hi = np.where(bad, w_lo, w_hi)
        v_a = np.minimum(np.maximum(a[:, 0], v_lo), v_hi)
        w_a = np.minimum(np.maximum(a[:, 1], w_lo), w_hi)
        start_time = self.steps * dt

        # pedestrians: one ORCA call for every live scene (CrowdNav's preferred velocity towards the goal)
        new_vel = self.ped_vel.copy()
        sel = self.ped_valid & live[:, None]
        if sel.any():
            d = self.ped_goal[sel] - self.ped_pos[sel]
            norm = np.sqrt(d[:, 0] ** 2 + d[:, 1] ** 2)
            pref = d / np.maximum(norm, 1.0)[:, None]
            counts = sel.sum(axis=1)
            offsets = np.concatenate([[0], np.cumsum(counts)])
            new_vel[sel] = orca_velocities_scenes(self.ped_pos[sel], self.ped_vel[sel], pref, self.ped_radius[sel],
                                                  self.ped_speed[sel], offsets, dt, cfg.orca)
        new_pos = self.ped_pos + new_vel * dt

        # robots: CrowdNav's unicycle (rotate, then move)
        theta = wrap_angle(self.robot[:, 2] + w_a * dt)
        cos = np.array([math.cos(t) for t in theta])
        sin = np.array([math.sin(t) for t in theta])
        new_robot = np.stack([self.robot[:, 0] + v_a * dt * cos, self.robot[:, 1] + v_a * dt * sin, theta, v_a, w_a],
                             axis=1)

        # swept robot-pedestrian clearance (envs.geometry.swept_min_distance, all pairs at once)
        r0 = self.robot[:, None, :2] - self.ped_pos
        dr = (new_robot[:, None, :2] - new_pos) - r0
        denom = np.einsum("bnj,bnj->bn", dr, dr)
        s = np.clip(np.where(denom > 1e-18, -np.einsum("bnj,bnj->bn", r0, dr) / np.maximum(denom, 1e-18), 0.0),
                    0.0, 1.0)
        closest = r0 + s[..., None] * dr
        dmin = np.sqrt(np.einsum("bnj,bnj->bn", closest, closest))
        sep = np.where(self.ped_valid, dmin - (self.ped_radius + self.robot_radius[:, None]), np.inf)
        min_sep = sep.min(axis=1) if self.n_max else np.full(self.num_envs, np.inf)
        reached = np.hypot(new_robot[:, 0] - self.goal[:, 0], new_robot[:, 1] - self.goal[:, 1]) < self.goal_tol
        d_prev = np.hypot(self.robot[:, 0] - self.goal[:, 0], self.robot[:, 1] - self.goal[:, 1])
        d_now = np.hypot(new_robot[:, 0] - self.goal[:, 0], new_robot[:, 1] - self.goal[:, 1])

        rewards = np.zeros(self.num_envs)
        terminated = np.zeros(self.num_envs, dtype=bool)
        truncated = np.zeros(self.num_envs, dtype=bool)
        clipped = (np.abs(a[:, 0] - v_a) > 1e-9) | (np.abs(a[:, 1] - w_a) > 1e-9)
        for i in np.flatnonzero(live):
            if start_time[i] >= cfg.timeout_time - 1e-9:
                out = Outcome.TIMEOUT
            elif min_sep[i] < 0.0:
                out = Outcome.COLLISION
            elif reached[i]:
                out = Outcome.SUCCESS
            else:
                out = Outcome.RUNNING
            self.outcome[i] = out
            rewards[i] = self.reward_config(StepResult(out, float(min_sep[i]), bool(clipped[i])), dt,
                                            float(d_prev[i] - d_now[i]))
            terminated[i] = out in (Outcome.SUCCESS, Outcome.COLLISION)
            truncated[i] = out is Outcome.TIMEOUT
        self.robot[live] = new_robot[live]
        self.ped_pos[live] = new_pos[live]
        self.ped_vel[live] = new_vel[live]
        self.steps[live] += 1
        self._autoreset = terminated | truncated
        return (self._observations(), rewards, terminated, truncated,
                self._infos(np.where(live, min_sep, np.nan), clipped & live))

    # -- observation ------------------------------------------------------------------------
    def _observations(self) -> dict:
        B, P = self.num_envs, int(self.config.num_observed)
        peds = np.zeros((B, P, 4), dtype=np.float32)
        mask = np.zeros((B, P), dtype=np.int8)
        if self.n_max:
            diff = self.ped_pos - self.robot[:, None, :2]
            d = np.where(self.ped_valid, np.sqrt((diff * diff).sum(-1)), np.inf)
            order = np.argsort(d, axis=1, kind="stable")[:, :P]
            k = order.shape[1]
            rows = np.arange(B)[:, None]
            peds[:, :k, :2] = self.ped_pos[rows, order]
            peds[:, :k, 2:] = self.ped_vel[rows, order]
            valid = self.ped_valid[rows, order]
            peds[:, :k] *= valid[..., None]
            mask[:, :k] = valid
        n = int(self.config.map_crop_cells)
        return {"robot": self.robot.astype(np.float32), "goal": self.goal.astype(np.float32), "pedestrians": peds,
                "pedestrian_mask": mask, "local_map": np.zeros((B, n, n), dtype=np.float32)}

    def _infos(self, min_sep, clipped) -> dict:
        info = {"outcome": np.array([o.value for o in self.outcome]), "time": self.steps * self.config.dt,
                "scene_index": np.array([s.index for s in self._scenes])}
        if min_sep is not None:
            info["min_separation"] = min_sep
            info["clipped"] = clipped
        return info


"""Gymnasium interface to the crowd simulator.

``CrowdNavEnv`` wraps :class:`envs.simulator.CrowdSim` with

* a dict observation: ``robot`` (x, y, theta, v, omega), ``goal`` (x, y),
  ``pedestrians`` ``[P, 4]`` (x, y, vx, vy of the P nearest, world frame),
  ``pedestrian_mask`` ``[P]`` (1 for real rows) and ``local_map`` (the
  robot-centred ego-frame 50 x 50 crop at 0.2 m);
* a continuous action (v, omega) in [0, 1] x [-pi, pi]; the simulator also
  enforces the acceleration limits and records any clipping;
* a configurable CrowdNav-style reward (:class:`RewardConfig`);
* ``terminated`` on success or collision, ``truncated`` on timeout.

Scenes come from a scenario suite (``suite``), drawn per reset from
``np_random`` (or by ``options={"index": i}``), or are passed directly with
``options={"scene": scene}``.  :class:`DiscreteUnicycleActions` gives CrowdNav's 81
unicycle actions for value-based RL.

Registered as ``SocialNav-v0`` when this module is imported:
``gymnasium.make("envs.crowd_env:SocialNav-v0", suite=...)`` imports it first and works with
every gymnasium version; after ``import envs.crowd_env`` (or with a gymnasium before 1.0, which
loads the package's ``gymnasium.envs`` entry point) the plain id ``"SocialNav-v0"`` works too.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from envs import SOCIAL_NAV_ID, register_gymnasium_envs
from envs.simulator import CrowdSim, SimConfig, StepResult
from envs.types import Observation, Outcome, Scene

ENV_ID = SOCIAL_NAV_ID


@dataclass(frozen=True)
class RewardConfig:
    """CrowdNav's reward, plus optional potential-based progress shaping.

    success +1, collision (agent or map) -0.25, timeout 0; while the swept
    clearance ``dmin`` is below ``discomfort_dist`` the step earns
    ``(dmin - discomfort_dist) * discomfort_scale * dt``; ``progress_weight * (d_prev - d_now)``
    adds DS-RNN's potential-based goal shaping (0 = off, CrowdNav's default).  ``timeout = None``
    scores the timeout step like any running step (the discomfort term, else 0): the value-RL
    trainer's convention.  The value-network planners' one-step lookahead reads the same fields.
    """

    success: float = 1.0
    collision: float = -0.25
    timeout: Optional[float] = 0.0
    discomfort_dist: float = 0.2
    discomfort_scale: float = 0.5
    progress_weight: float = 0.0

    def __call__(self, result: StepResult, dt: float, progress: float = 0.0) -> float:
        if result.outcome is Outcome.SUCCESS:
            r = self.success
        elif result.outcome.is_collision:
            r = self.collision
        elif result.outcome is Outcome.TIMEOUT and self.timeout is not None:
            r = self.timeout
        elif result.min_separation < self.discomfort_dist:
            r = (result.min_separation - self.discomfort_dist) * self.discomfort_scale * dt
        else:
            r = 0.0
        return float(r + self.progress_weight * progress)


def observation_to_dict(obs: Observation) -> dict:
    return {
        "robot": obs.robot.astype(np.float32),
        "goal": obs.goal.astype(np.float32),
        "pedestrians": obs.pedestrians.astype(np.float32),
        "pedestrian_mask": obs.pedestrian_mask.astype(np.int8),
        "local_map": obs.local_map.astype(np.float32),
    }


class CrowdNavEnv(gym.Env):
    """The shared crowd-navigation environment as a ``gymnasium.Env``."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(self, suite: str = "random_crowd", config: Optional[SimConfig] = None,
                 reward: Optional[RewardConfig] = None, index_range: Optional[tuple[int, int]] = None,
                 render_mode: Optional[str] = None):
        from envs.scenarios import suite_size, list_suites

        if suite not in list_suites() and not str(suite).startswith("yaml:"):
            raise ValueError(f"unknown suite {suite!r}; known suites: {list_suites()}")
        self.suite = suite
        self.config = config or SimConfig()
        self.reward_config = reward or RewardConfig()
        size = suite_size(suite)
        if index_range is None:
            index_range = (0, size if size is not None else 2**31 - 1)
        lo, hi = int(index_range[0]), int(index_range[1])
        if lo < 0 or hi <= lo or (size is not None and hi > size):
            raise ValueError(f"index_range {index_range!r} is not within the suite {suite!r} of size {size}")
        self.index_range = (lo, hi)
        self.render_mode = render_mode
        P = int(self.config.num_observed)
        n = int(self.config.map_crop_cells)
        big = np.float32(1e4)
        lim = self.config.limits
        self.observation_space = spaces.Dict({
            "robot": spaces.Box(-big, big, shape=(5,), dtype=np.float32),
            "goal": spaces.Box(-big, big, shape=(2,), dtype=np.float32),
            "pedestrians": spaces.Box(-big, big, shape=(P, 4), dtype=np.float32),
            "pedestrian_mask": spaces.Box(0, 1, shape=(P,), dtype=np.int8),
            "local_map": spaces.Box(0.0, 1.0, shape=(n, n), dtype=np.float32),
        })
        self.action_space = spaces.Box(np.array([lim.v_min, -lim.omega_max], dtype=np.float32),
                                       np.array([lim.v_max, lim.omega_max], dtype=np.float32), dtype=np.float32)
        self.sim: Optional[CrowdSim] = None

    # -- gymnasium API ---------------------------------------------------------------------
    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        super().reset(seed=seed)
        from envs.scenarios import get_scene

        options = options or {}
        scene = options.get("scene")
        if scene is None:
            index = options.get("index")
            if index is None:
                index = int(self.np_random.integers(self.index_range[0], self.index_range[1]))
            scene = get_scene(self.suite, int(index))
        if not isinstance(scene, Scene):
            raise ValueError(f"options['scene'] must be an envs.types.Scene, got {type(scene).__name__}")
        self.sim = CrowdSim(scene, self.config)
        obs = self.sim.observation()
        self._last_obs = obs
        return observation_to_dict(obs), self._info(None)

    def step(self, action):
        if self.sim is None:
            raise RuntimeError("call reset() before step()")
        a = np.asarray(action, dtype=np.float64).reshape(-1)
        if a.shape != (2,):
            raise ValueError(f"action must have 2 values (v, omega), got shape {a.shape}")
        d_prev = float(np.linalg.norm(self.sim.robot[:2] - self.sim.scene.goal))
        result = self.sim.step(float(a[0]), float(a[1]))
        d_now = float(np.linalg.norm(self.sim.robot[:2] - self.sim.scene.goal))
        reward = self.reward_config(result, self.config.dt, d_prev - d_now)
        terminated = result.outcome in (Outcome.SUCCESS, Outcome.COLLISION, Outcome.COLLISION_MAP)
        truncated = result.outcome is Outcome.TIMEOUT
        obs = self.sim.observation()
        self._last_obs = obs
        return observation_to_dict(obs), reward, terminated, truncated, self._info(result)

    def _info(self, result: Optional[StepResult]) -> dict:
        info = {"outcome": self.sim.outcome.value, "time": self.sim.time, "scene_index": self.sim.scene.index}
        if result is not None:
            info["min_separation"] = result.min_separation
            info["clipped"] = result.clipped
        return info

    def render(self):
        if self.render_mode != "rgb_array" or self.sim is None:
            return None
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from envs.render import draw_frame

        fig, ax = plt.subplots(figsize=(5, 5), dpi=80)
        draw_frame(ax, self.sim.log(), t=self.sim.step_count, scene=self.sim.scene)
        fig.canvas.draw()
        img = np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()
        plt.close(fig)
        return img

    # -- helpers for planners -------------------------------------------------------------------
    @property
    def last_observation(self) -> Observation:
        """The last observation as an :class:`envs.types.Observation` (what ``Planner.act`` takes)."""
        return self._last_obs


def crowdnav_unicycle_actions(v_pref: float = 1.0, speed_samples: int = 5, rotation_samples: int = 16,
                              max_rotation: float = math.pi / 4, dt: float = 0.25) -> np.ndarray:
    """CrowdNav's discrete unicycle action set as ``[(v, omega)]``.

    One stop action plus ``speed_samples x rotation_samples`` actions: speeds
    ``(exp((i+1)/5) - 1)/(e - 1) * v_pref`` and heading changes evenly spaced in
    ``[-max_rotation, max_rotation]`` per step, i.e. ``omega = rotation / dt``.
    The default 5 x 16 + 1 = 81 actions; with an even rotation count there is no
    exactly straight action (CrowdNav's quirk).
    """
    speeds = [(math.exp((i + 1) / speed_samples) - 1) / (math.e - 1) * v_pref for i in range(speed_samples)]
    rotations = np.linspace(-max_rotation, max_rotation, rotation_samples)
    actions = [(0.0, 0.0)] + [(v, r / dt) for v in speeds for r in rotations]
    return np.asarray(actions, dtype=np.float64)


class DiscreteUnicycleActions(gym.ActionWrapper):
    """Maps a ``Discrete(81)`` action to CrowdNav's unicycle (v, omega) pairs."""

    def __init__(self, env: gym.Env, **action_kwargs):
        super().__init__(env)
        self.actions = crowdnav_unicycle_actions(**action_kwargs)
        self.action_space = spaces.Discrete(self.actions.shape[0])

    def action(self, action):
        a = int(action)
        if not 0 <= a < self.actions.shape[0]:
            raise ValueError(f"discrete action {a} outside [0, {self.actions.shape[0]})")
        return self.actions[a].astype(np.float32)


def register() -> None:
    """Register ``SocialNav-v0`` with gymnasium (idempotent; the same registration as the entry point's)."""
    register_gymnasium_envs()


register()

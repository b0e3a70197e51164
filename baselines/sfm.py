"""Social force model (SFM) robot baseline (Helbing & Molnar 1995), holonomic, tracked by the unicycle.

Variant: the simplified circular social force of the CrowdNav descendants that the
paper's code base vendors (DS-RNN / CrowdNav++ / HEIGHT / NaviSTAR
``social_force.py``), which drives the robot through a
velocity update per step:

    v_new = v + dt * [ K_I (v_desired - v)
                       + sum_j A exp((r_robot + r_j - d_j) / B) n_j
                       + sum_k A_obst exp((r_robot - d_k) / B_obst) n_k ],   |v_new| <= v_pref

* ``v`` - the robot's current world-frame velocity ``v (cos theta, sin theta)``;
* ``v_desired = v_pref (goal - p) / |goal - p|`` (``v_pref`` default: the robot's ``v_max``);
* ``j`` - the observed pedestrians; ``d_j`` the centre distance, ``n_j`` the unit
  vector from pedestrian j to the robot; defaults ``A = 2``, ``B = 1``, ``K_I = 1``
  (relaxation time 1 s), the DS-RNN / CrowdNav++ values;
* ``k`` - the static map, one term per occupied rectangle of
  ``SceneInfo.occupancy.to_rectangles()`` at its closest point (distance ``d_k``,
  unit normal ``n_k``).  Defaults ``A_obst = 10``, ``B_obst = 0.2``: PySocialForce's
  obstacle force factor and sigma.  SICNav CrowdSimPlus's
  values for the same term (2.0, 0.025) form a force layer a few centimetres
  thick, which a 1 m/s robot crosses within one 0.25 s step: it drove into a wall
  in our tests.  The paper's random-crowd scenes have no map, so this term does
  not affect the comparison table;
* ``r_robot`` = robot radius + ``safety_inflation`` (0.15 m, paper section V).

Known limitation of this isotropic force: a pedestrian exactly on the robot's line
of travel pushes only along that line, so the robot brakes but never sidesteps;
since the benchmark's pedestrians ignore the robot, such an exact head-on
encounter ends in a collision (an offset of a few tens of centimetres suffices to
break the symmetry).

The result ``v_new`` is followed by :func:`baselines.holonomic_tracking.track_holonomic_velocity`.
"""

from __future__ import annotations

import math

import numpy as np

from baselines.holonomic_tracking import (EpisodeContext, HolonomicTrackedPlanner, check_nonnegative, check_positive,
                                          observed_pedestrians, robot_velocity)
from envs.types import Observation
from planners.base import PlannerMetadata, SceneInfo


def social_force_velocity(position, velocity, goal, robot_radius: float, pedestrians, pedestrian_radii, dt: float,
                          v_pref: float, A: float = 2.0, B: float = 1.0, KI: float = 1.0,
                          rectangles=None, obstacle_A: float = 10.0, obstacle_B: float = 0.2) -> np.ndarray:
    """One social-force velocity update (module docstring); ``pedestrians [K, 4]`` rows (x, y, vx, vy),
    ``rectangles [M, 4]`` rows (x0, y0, x1, y1).  Returns the new world-frame velocity ``(2,)``."""
    p = np.asarray(position, dtype=np.float64)
    v = np.asarray(velocity, dtype=np.float64)
    to_goal = np.asarray(goal, dtype=np.float64) - p
    dist_goal = math.hypot(to_goal[0], to_goal[1])
    desired = to_goal / dist_goal * v_pref if dist_goal > 1e-9 else np.zeros(2)
    force = KI * (desired - v)

    peds = np.asarray(pedestrians, dtype=np.float64).reshape(-1, 4)
    if peds.shape[0]:
        diff = p - peds[:, :2]
        d = np.maximum(np.hypot(diff[:, 0], diff[:, 1]), 1e-9)
        mag = A * np.exp((robot_radius + np.asarray(pedestrian_radii, dtype=np.float64) - d) / B)
        force += np.sum((mag / d)[:, None] * diff, axis=0)

    if rectangles is not None and len(rectangles):
        rect = np.asarray(rectangles, dtype=np.float64).reshape(-1, 4)
        closest = np.stack([np.clip(p[0], rect[:, 0], rect[:, 2]), np.clip(p[1], rect[:, 1], rect[:, 3])], axis=1)
        diff = p - closest
        d = np.hypot(diff[:, 0], diff[:, 1])
        ok = d > 1e-9  # a robot inside a rectangle gets no defined normal; the collision check ends the episode
        mag = obstacle_A * np.exp((robot_radius - d[ok]) / obstacle_B)
        force += np.sum((mag / d[ok])[:, None] * diff[ok], axis=0)

    new = v + dt * force
    speed = math.hypot(new[0], new[1])
    if speed > v_pref:
        new *= v_pref / speed
    return new


class SocialForcePlanner(HolonomicTrackedPlanner):
    """The SFM baseline: :func:`social_force_velocity` tracked by the unicycle controller."""

    metadata = PlannerMetadata(name="sfm", kinematics="holonomic (tracked)")

    def __init__(self, safety_inflation: float = 0.15, A: float = 2.0, B: float = 1.0, KI: float = 1.0,
                 obstacle_A: float = 10.0, obstacle_B: float = 0.2, v_pref: float | None = None,
                 use_map: bool = True):
        super().__init__()
        self.safety_inflation = check_nonnegative("safety_inflation", safety_inflation)
        self.A = check_nonnegative("A", A)
        self.B = check_positive("B", B)
        self.KI = check_positive("KI", KI)
        self.obstacle_A = check_nonnegative("obstacle_A", obstacle_A)
        self.obstacle_B = check_positive("obstacle_B", obstacle_B)
        self.v_pref = None if v_pref is None else check_positive("v_pref", v_pref)
        self.use_map = bool(use_map)

    def prepare(self, scene_info: SceneInfo):
        if self.use_map and scene_info.occupancy is not None:
            rects = scene_info.occupancy.to_rectangles()
            return np.asarray(rects, dtype=np.float64).reshape(-1, 4)
        return None

    def desired_velocity(self, obs: Observation, context: EpisodeContext) -> np.ndarray:
        info = context.info
        v_pref = self.v_pref if self.v_pref is not None else info.limits.v_max
        peds, radii = observed_pedestrians(obs)
        return social_force_velocity(obs.robot[:2], robot_velocity(obs), obs.goal,
                                     float(info.robot_radius) + self.safety_inflation, peds, radii, info.dt, v_pref,
                                     self.A, self.B, self.KI, context.prepared, self.obstacle_A, self.obstacle_B)

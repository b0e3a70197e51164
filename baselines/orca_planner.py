"""ORCA robot baseline (van den Berg et al. 2011), holonomic, tracked by the unicycle.

Each step the robot is the one active agent of an ORCA problem (:mod:`envs.orca`,
the RVO2 algorithm): CrowdNav's ORCA policy, where the robot's own RVO2 simulator
holds the robot and every observed pedestrian:

* robot: position, current velocity ``v (cos theta, sin theta)``, radius =
  robot radius + ``safety_inflation`` (0.15 m, paper section V: "SFM and ORCA use a
  0.15 m safety inflation") + the ORCA radius margin 0.01, max speed ``v_pref``
  (default: the robot's ``v_max``);
* pedestrians: observed position and velocity, physical radius + 0.01, treated as
  *reciprocal* agents (RVO2's half share), as in CrowdNav, even though the
  benchmark's pedestrians do not see the robot - the inflation is what buys the
  margin (CrowdNav issue #24);
* preferred velocity towards the goal, CrowdNav's ``(goal - p) / max(|goal - p|, 1)``
  scaled by ``v_pref``;
* static obstacles: ``SceneInfo.occupancy`` as RVO2 polygons
  (:meth:`envs.orca.Obstacles.from_occupancy`), built once per episode;
* RVO2 parameters: those of the paper's pedestrians (neighbour distance 10, 10
  neighbours, horizon 2 s, obstacle horizon 0.5 s), since
  CrowdNav uses one ORCA policy class for humans and robot.

The safety inflation is added to the robot only (the task brief); CrowdNav's
``safety_space`` is added to every agent of the robot's simulator, which would
double it.  The resulting holonomic velocity is followed by
:func:`baselines.holonomic_tracking.track_holonomic_velocity`.
"""

from __future__ import annotations

import numpy as np

from baselines.holonomic_tracking import (EpisodeContext, HolonomicTrackedPlanner, check_nonnegative, check_positive,
                                          observed_pedestrians, robot_velocity)
from envs.orca import Obstacles, OrcaParams, orca_velocities, preferred_velocities
from envs.types import Observation
from planners.base import PlannerMetadata, SceneInfo


class OrcaPlanner(HolonomicTrackedPlanner):
    """ORCA with the observed pedestrians as neighbours and the static map as obstacles."""

    metadata = PlannerMetadata(name="orca", kinematics="holonomic (tracked)")

    def __init__(self, safety_inflation: float = 0.15, neighbor_dist: float = 10.0, max_neighbors: int = 10,
                 time_horizon: float = 2.0, time_horizon_obst: float = 0.5, radius_margin: float = 0.01,
                 v_pref: float | None = None, pedestrian_max_speed: float = 1.0, use_map: bool = True):
        super().__init__()
        self.safety_inflation = check_nonnegative("safety_inflation", safety_inflation)
        self.params = OrcaParams(neighbor_dist=float(neighbor_dist), max_neighbors=int(max_neighbors),
                                 time_horizon=float(time_horizon), time_horizon_obst=float(time_horizon_obst),
                                 radius_margin=float(radius_margin))
        self.v_pref = None if v_pref is None else check_positive("v_pref", v_pref)
        self.pedestrian_max_speed = check_nonnegative("pedestrian_max_speed", pedestrian_max_speed)
        self.use_map = bool(use_map)

    def prepare(self, scene_info: SceneInfo):
        if self.use_map and scene_info.occupancy is not None:
            return Obstacles.from_occupancy(scene_info.occupancy)
        return None

    def desired_velocity(self, obs: Observation, context: EpisodeContext) -> np.ndarray:
        info = context.info
        v_pref = self.v_pref if self.v_pref is not None else info.limits.v_max
        peds, ped_radii = observed_pedestrians(obs)
        k = peds.shape[0]
        positions = np.empty((k + 1, 2))
        velocities = np.empty((k + 1, 2))
        positions[0] = obs.robot[:2]
        velocities[0] = robot_velocity(obs)
        positions[1:] = peds[:, :2]
        velocities[1:] = peds[:, 2:]
        pref = velocities.copy()  # the pedestrians' entries are never used (they are inactive)
        pref[0] = preferred_velocities(positions[:1], np.asarray(obs.goal, dtype=np.float64)[None, :], [v_pref])[0]
        radii = np.empty(k + 1)
        radii[0] = float(info.robot_radius) + self.safety_inflation
        radii[1:] = ped_radii
        max_speeds = np.full(k + 1, self.pedestrian_max_speed)
        max_speeds[0] = v_pref
        active = np.zeros(k + 1, dtype=bool)
        active[0] = True
        new = orca_velocities(positions, velocities, pref, radii, max_speeds, info.dt, self.params,
                              context.prepared, active)
        return new[0]

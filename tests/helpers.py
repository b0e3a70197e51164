"""Builders shared by the tests."""

from __future__ import annotations

import numpy as np
from omegaconf import OmegaConf

from envs.types import OccupancyMap, Scene


def job_cfg(target="planners.simple.StraightToGoal", suite="random_crowd", start=0, stop=3, batch=4, **planner):
    """An evaluator job config: ``planner._target_`` = ``target`` with ``planner`` keys, scenes [start, stop)."""
    return OmegaConf.create({
        "planner": {"_target_": target, **planner},
        "suite": {"name": suite, "start": start, "stop": stop},
        "env": {"dt": 0.25, "time_limit": 25.0, "robot_visible": False, "num_observed": 10},
        "run": {"batch_size": batch, "seed": 0, "save_logs": False, "progress": False, "flush_seconds": 0.0},
    })


def make_scene(robot=(0.0, 0.0, 0.0), goal=(6.0, 0.0), peds=(), ped_goals=None, v0=0.0, speeds=None,
               groups=None, occupancy=None, radius=0.25, **kw) -> Scene:
    """A scene from (x, y, vx, vy) pedestrian rows; goals default to far along the velocity."""
    peds = np.asarray(peds, dtype=float).reshape(-1, 4)
    n = peds.shape[0]
    if ped_goals is None:
        ped_goals = peds[:, :2] + peds[:, 2:] * 30.0
    if speeds is None:
        speeds = np.maximum(np.linalg.norm(peds[:, 2:], axis=1), 0.2) if n else np.zeros(0)
    return Scene(robot_start=np.asarray(robot, float), goal=np.asarray(goal, float), ped_positions=peds[:, :2],
                 ped_velocities=peds[:, 2:], ped_goals=np.asarray(ped_goals, float).reshape(-1, 2),
                 ped_pref_speeds=np.asarray(speeds, float), ped_radii=np.full(n, radius),
                 ped_group_ids=np.full(n, -1) if groups is None else np.asarray(groups), robot_speed=v0,
                 occupancy=occupancy, **kw)


def wall_map(x0=2.0, x1=2.3, y0=-3.0, y1=3.0, res=0.1, extent=8.0) -> OccupancyMap:
    """A square map of side 2*extent centred on the origin with one rectangular wall."""
    n = int(round(2 * extent / res))
    grid = np.zeros((n, n), dtype=bool)
    xs = -extent + (np.arange(n) + 0.5) * res
    cols = (xs >= x0) & (xs <= x1)
    rows = (xs >= y0) & (xs <= y1)
    grid[np.ix_(rows, cols)] = True
    return OccupancyMap(grid=grid, resolution=res, origin=(-extent, -extent))

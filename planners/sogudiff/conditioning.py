"""What the SoGuDiff model is conditioned on, and the constants the whole method shares.

A plan is ``HORIZON`` = 32 ego-frame waypoints ``PLAN_DT`` = 0.05 s apart (1.6 s).  The scene
condition c is the robot's start (v0, omega0), the ego-frame goal, ``NUM_OBSTACLES`` = 10
pedestrian slots (x, y, vx, vy) with a validity mask and a ``MAP_CELLS`` x ``MAP_CELLS``
occupancy crop of ``MAP_RES`` = 0.2 m cells (or the null map); the style s has one value in
[-1, 1] per axis of :data:`planners.base.STYLE_AXES`.  Demonstrations carry the *arm* their style
was drawn from (:data:`ARMS`); which arms a training mode learns from is :data:`ARMS_FOR_CFG_MODE`.
"""

from __future__ import annotations

from typing import Optional

import numpy as np

from planners.base import STYLE_AXES

HORIZON = 32  #: plan waypoints
PLAN_DT = 0.05  #: time between plan waypoints [s]
NUM_OBSTACLES = 10  #: pedestrian slots of the condition
MAP_CELLS = 50  #: side of the ego-centred occupancy crop [cells]
MAP_RES = 0.2  #: [m/cell]
NUM_STYLE_AXES = len(STYLE_AXES)

#: The arm a demonstration's style was drawn from: neutral (s = 0), one axis, a joint draw, a corner.
ARMS = {"neutral": 0, "axis": 1, "joint": 2, "corner": 3}
#: Arms each training mode learns from: single-axis labels for the released
#: (union) model, joint labels for the ablation.
ARMS_FOR_CFG_MODE = {"union": ("neutral", "axis"), "joint": ("neutral", "joint", "corner")}

#: The keys of a (batched) conditioning dict.
COND_KEYS = ("start", "goal", "obstacles", "obstacle_mask", "map", "has_map")


def validate_cond(cond: dict, batch: Optional[int] = None) -> int:
    """Check a batched conditioning dict (keys, shapes, finiteness); returns the batch size B."""
    if not isinstance(cond, dict):
        raise ValueError(f"cond: expected a dict with keys {list(COND_KEYS)}, got {type(cond).__name__}")
    missing = [k for k in COND_KEYS if k not in cond]
    if missing:
        raise ValueError(f"cond: missing key(s) {missing}; required keys are {list(COND_KEYS)}")
    shapes = {"start": (2,), "goal": (2,), "obstacles": (NUM_OBSTACLES, 4), "obstacle_mask": (NUM_OBSTACLES,),
              "map": (MAP_CELLS, MAP_CELLS), "has_map": ()}
    b = batch
    for key, tail in shapes.items():
        arr = np.asarray(cond[key])
        if arr.ndim != len(tail) + 1 or tuple(arr.shape[1:]) != tail:
            raise ValueError(f"cond[{key!r}]: expected shape [B, {', '.join(map(str, tail))}]".replace(", ]", "]")
                             + f", got {arr.shape}")
        if b is None:
            b = arr.shape[0]
        elif arr.shape[0] != b:
            raise ValueError(f"cond[{key!r}]: batch size {arr.shape[0]} differs from {b}")
        if arr.dtype.kind == "f" and not np.all(np.isfinite(arr[np.asarray(cond['obstacle_mask'], bool)]
                                                             if key == "obstacles" else arr)):
            raise ValueError(f"cond[{key!r}] has non-finite values")
    if b == 0:
        raise ValueError("cond: empty batch (B = 0)")
    return int(b)


def ego_conditioning(scene):
    """Robot-centric conditioning of a scene at t = 0.

    Returns (start [2], goal [2], obstacles [10,4], mask [10], map [50,50] uint8, has_map)
    from the simulator's own observation, so training and deployment share one convention.
    """
    from envs.simulator import CrowdSim, SimConfig

    obs = CrowdSim(scene, SimConfig(num_observed=NUM_OBSTACLES)).observation()
    start = np.array([obs.robot[3], obs.robot[4]], dtype=np.float32)
    return (start, obs.ego_goal().astype(np.float32), obs.ego_pedestrians().astype(np.float32),
            obs.pedestrian_mask.copy(), (obs.local_map > 0.5).astype(np.uint8), bool(obs.has_map))

"""Step time of the recorded-crowd suites (``eth_ucy``, both modes) against ORCA crowds of the same size.

For each ETH/UCY scene, episodes of the replay suite are stepped (step + observation, constant action, the
robot moved out of the crowd's way so that every episode runs its full 24 s), then the same episodes in
``orca_seeded`` mode, then ``random_crowd``-style ORCA scenes (pedestrians at rest in the 15 m square with
random_crowd's 1.2 m spawn separation, goals drawn the same way) with as many pedestrians as the replay
episode has in the scene on average.  Target: replay no slower than the ORCA crowd of the same size.
"""

from __future__ import annotations

import time

import numpy as np

from bench.perf.common import print_table


def orca_crowd_scene(num_peds: int, seed: int):
    """A random_crowd-style scene with ``num_peds`` pedestrians: starts and goals uniform in the 15 m square,
    each redrawn while closer than random_crowd's 1.2 m separation to an earlier one (the robot's included)."""
    from envs.scenarios import random_crowd
    from envs.scenarios.common import resting_crowd_scene
    from envs.types import DEFAULT_RADIUS

    rng = np.random.RandomState(seed)
    sep = 4 * DEFAULT_RADIUS + random_crowd.DISCOMFORT_DIST
    half = random_crowd.HALF_WIDTH

    def draw(others):
        while True:
            p = rng.uniform(-half, half, size=2)
            if all(np.hypot(*(p - q)) >= sep for q in others):
                others.append(p)
                return

    starts, goals = [np.zeros(2)], [np.array([6.0, 0.0])]
    for _ in range(num_peds):
        draw(starts)
        draw(goals)
    return resting_crowd_scene((0.0, 0.0, 0.0), (6.0, 0.0), np.array(starts[1:]), np.array(goals[1:]),
                               random_crowd.PREF_SPEED, DEFAULT_RADIUS, "random", "perf", -1, seed)


def _away(scene):
    return scene.replace(robot_start=np.array([1e3, 1e3, 0.0]), goal=np.array([1e3 + 10.0, 1e3]))


def _step_times(scene, config) -> list[float]:
    from envs.simulator import CrowdSim

    sim = CrowdSim(scene, config)
    out = []
    while not sim.done:
        t0 = time.perf_counter()
        sim.step(0.5, 0.1)
        sim.observation()
        out.append(time.perf_counter() - t0)
    return out


def bench_replay(episodes: int = 4) -> None:
    from envs.scenarios import eth_ucy, get_scene
    from envs.simulator import SimConfig

    cfg = SimConfig()
    _step_times(_away(get_scene("eth_ucy_eth_orca", 0)), cfg)  # compile ORCA once, outside the timings
    rows = []
    for scene in eth_ucy.SCENES:
        replay, seeded, orca, sizes = [], [], [], []
        for k in range(episodes):
            sc = _away(get_scene(f"eth_ucy_{scene}", k))
            steps = _step_times(sc, cfg)
            replay += steps
            seeded += _step_times(_away(get_scene(f"eth_ucy_{scene}_orca", k)), cfg)
            log_n = _mean_active(sc, cfg)
            sizes.append(log_n)
            orca += _step_times(_away(orca_crowd_scene(int(round(log_n)), 7000 + k)), cfg)
        r, s, o = (1e6 * float(np.median(x)) for x in (replay, seeded, orca))
        rows.append([scene, float(np.mean(sizes)), r, s, o, r / o])
    print_table("Recorded crowds: step + observation, median us/step (ORCA crowd = random_crowd draws, same size)",
                ["scene", "mean peds in scene", "replay", "orca_seeded", "ORCA crowd", "replay / ORCA"], rows)


def _mean_active(scene, config) -> float:
    from envs.replay import replay_states

    _, _, active = replay_states(scene.tracks, config.dt, config.max_steps + 1)
    return float(active.sum(axis=1).mean())

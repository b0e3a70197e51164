"""How dense is a suite's crowd around the robot's task?  Pedestrians near the straight start-goal path.

    python -m bench.diagnostics.crowd_density                      # the five eth_ucy scenes, 100 episodes each
    python -m bench.diagnostics.crowd_density --suites random_crowd --stop 100

At every state t = 0 .. max_steps of the evaluation environment (dt = 0.25 s, 24 s) the pedestrians in the
scene within ``--radius`` (5 m) of the segment from the robot's start to its goal are counted, as the crowd
would be without the robot (a replayed crowd does not depend on it; an ORCA crowd is simulated with the robot
invisible and held out of the way).  Per suite: the mean count over the states of all episodes, the mean of the
per-episode maxima and the largest count, and the mean number of pedestrians in the scene at all.
"""

from __future__ import annotations

import argparse
from typing import Sequence

import numpy as np

DEFAULT_SUITES = ("eth_ucy_eth", "eth_ucy_hotel", "eth_ucy_univ", "eth_ucy_zara1", "eth_ucy_zara2")


def segment_distances(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distances of ``points [..., 2]`` to the segment a-b."""
    ab = b - a
    u = np.clip(((points - a) @ ab) / max(float(ab @ ab), 1e-12), 0.0, 1.0)
    return np.linalg.norm(points - (a + u[..., None] * ab), axis=-1)


def crowd_states(scene, config):
    """Pedestrian positions (S, N, 2) and presence (S, N) over the episode's states, without the robot's influence."""
    from envs.replay import replay_states
    from envs.simulator import CrowdSim

    S = config.max_steps + 1
    if scene.tracks is not None and scene.tracks.mode == "replay":
        pos, _, active = replay_states(scene.tracks, config.dt, S)
        return pos, active
    away = scene.replace(robot_start=np.array([1e4, 1e4, 0.0]), goal=np.array([1e4 + 10.0, 1e4]))
    sim = CrowdSim(away, config)
    while not sim.done:
        sim.step(0.0, 0.0)
    log = sim.log()
    return log.ped_positions, log.active_mask()


def path_density(scene, config, radius: float = 5.0) -> tuple[np.ndarray, np.ndarray]:
    """Pedestrians in the scene within ``radius`` of the start-goal segment, and in the scene at all, per
    state (two arrays (S,))."""
    pos, active = crowd_states(scene, config)
    near = segment_distances(pos, scene.robot_start[:2], scene.goal) < radius
    return (near & active).sum(axis=1), active.sum(axis=1)


def main(argv: Sequence[str] | None = None) -> None:
    from envs.scenarios import get_scene, suite_size
    from envs.simulator import SimConfig

    parser = argparse.ArgumentParser(prog="python -m bench.diagnostics.crowd_density", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--suites", nargs="+", default=list(DEFAULT_SUITES))
    parser.add_argument("--start", type=int, default=0)
    parser.add_argument("--stop", type=int, default=None, help="end index (default: the suite's size)")
    parser.add_argument("--radius", type=float, default=5.0)
    args = parser.parse_args(argv)
    config = SimConfig()
    print(f"| suite | episodes | mean within {args.radius:g} m of the path | mean episode max | max | "
          f"mean in the scene |")
    print("|---|---|---|---|---|---|")
    for name in args.suites:
        stop = args.stop if args.stop is not None else suite_size(name)
        counts, totals = [], []
        for i in range(args.start, stop):
            near, in_scene = path_density(get_scene(name, i), config, args.radius)
            counts.append(near)
            totals.append(float(in_scene.mean()))
        c = np.stack(counts)
        print(f"| {name} | {c.shape[0]} | {c.mean():.2f} | {c.max(axis=1).mean():.1f} | {int(c.max())} | "
              f"{float(np.mean(totals)):.1f} |")


if __name__ == "__main__":
    main()

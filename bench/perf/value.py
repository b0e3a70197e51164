"""Value-network planners (CADRL, LSTM-RL, SARL, RGL): one lookahead step, act_batch against act."""

from __future__ import annotations

import statistics
import time

import numpy as np

from bench.perf.common import print_table


def bench_value(num_scenes: int = 8, steps: int = 20, batch: int = 32) -> None:
    """One step of each value-network planner (81 lookahead states through the network), single vs batched."""
    from baselines.value_rl.networks import MODELS
    from baselines.value_rl.planner import ValueNetworkPlanner
    from planners.base import SceneInfo
    from envs.scenarios import get_scene
    from envs.simulator import CrowdSim, SimConfig

    cfg = SimConfig()
    rows = []
    for model in MODELS:
        planner = ValueNetworkPlanner(model=model)
        single = []
        for i in range(num_scenes):
            sc = get_scene("random_crowd", i)
            sim = CrowdSim(sc, cfg)
            planner.reset(SceneInfo.from_scene(sc, cfg, 0, i))
            for _ in range(steps):
                if sim.done:
                    break
                obs = sim.observation()
                t0 = time.perf_counter()
                v, w = planner.act(obs)
                single.append(time.perf_counter() - t0)
                sim.step(v, w)
        scenes = [get_scene("random_crowd", i) for i in range(batch)]
        sims = [CrowdSim(sc, cfg) for sc in scenes]
        planner.reset_batch([SceneInfo.from_scene(sc, cfg, 0, i) for i, sc in enumerate(scenes)])
        per = []
        for _ in range(steps):
            live = [i for i, s in enumerate(sims) if not s.done]
            obs = [sims[i].observation() for i in live]
            t0 = time.perf_counter()
            acts = planner.act_batch(obs, live)
            per.append((time.perf_counter() - t0) / len(live))
            for i, (v, w) in zip(live, acts):
                sims[i].step(v, w)
        s_ms, b_ms = 1e3 * statistics.median(single[5:]), 1e3 * statistics.median(per[1:])
        rows.append([model, s_ms, 1e3 * float(np.quantile(single[5:], 0.9)), b_ms, f"{b_ms / s_ms:.2f}"])
    print_table(f"Value-network planners, one step (ms; 81 actions, 10 pedestrian slots, B = {batch})",
                ["model", "act median ms", "act p90 ms", "act_batch per episode-step ms", "ratio"], rows)


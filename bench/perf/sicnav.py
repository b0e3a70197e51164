"""Solve-time distribution of the SICNav planners with 10 pedestrians (issue 7's speed target).

Runs closed-loop episodes of the ``random_crowd`` scenes that have exactly 10
pedestrians (all of them observed at every step) and records, per ``act`` call,
the IPOPT wall time, its CPU time, the iteration count and whether the solve
failed, was accepted at the iteration cap, or fell back.  Prints one table row per
variant.  Single-threaded: ``OMP_NUM_THREADS=1`` is set before CasADi is imported.

Usage::

    python -m bench.perf.sicnav                       # sicnav, sicnav_np, mpc_cvmm
    python -m bench.perf.sicnav --variants sicnav --episodes 4 --max-steps 60
    python -m bench.perf.sicnav --variants sicnav_symbolic --episodes 1   # all lines symbolic (slow)
"""

from __future__ import annotations

import argparse
import os
import sys
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402

#: Constructor keywords of each variant (the conf/planner/*.yaml values).
VARIANTS = {
    "sicnav": dict(name="sicnav", privileged=True, human_model="orca", robot_in_lower_level=True),
    "sicnav_nonreactive": dict(name="sicnav", privileged=True, human_model="orca", robot_in_lower_level=False),
    "sicnav_np": dict(name="sicnav_np", privileged=False, human_model="orca", robot_in_lower_level=True),
    "mpc_cvmm": dict(name="mpc_cvmm", privileged=False, human_model="cv", robot_in_lower_level=False),
    "sicnav_symbolic": dict(name="sicnav", privileged=True, human_model="orca", robot_in_lower_level=True,
                            kkt_ped_lines="symbolic"),
}


def scenes_with(num_pedestrians: int, count: int, suite: str = "random_crowd") -> list:
    """The first ``count`` scenes of ``suite`` with exactly ``num_pedestrians`` pedestrians."""
    from envs.scenarios import get_scene, suite_size

    out = []
    for i in range(suite_size(suite) or 500):
        sc = get_scene(suite, i)
        if sc.num_pedestrians == num_pedestrians:
            out.append(sc)
            if len(out) >= count:
                break
    return out


def measure(variant: str, scenes: list, max_steps: int) -> dict:
    """Closed-loop run of one variant; per-step statistics."""
    from baselines.sicnav import SicnavPlanner
    from planners.base import SceneInfo
    from envs.simulator import CrowdSim, SimConfig

    planner = SicnavPlanner(**VARIANTS[variant])
    wall, cpu, its, failed, capped, fallback, act = [], [], [], [], [], [], []
    build_s = 0.0
    outcomes = []
    for sc in scenes:
        sim = CrowdSim(sc, SimConfig())
        t0 = time.perf_counter()
        planner.reset(SceneInfo.from_scene(sc, sim.config, 0, sc.index))  # builds the NLP for this pedestrian count
        build_s = max(build_s, time.perf_counter() - t0)
        obs = sim.observation()
        steps = 0
        while not sim.done and steps < max_steps:
            v, w = planner.act(obs)
            info = planner.step_info()
            wall.append(info["solve_ms"])
            cpu.append(info["solve_cpu_ms"])
            its.append(info["iterations"])
            failed.append(info["solve_failed"])
            capped.append(info["solve_capped"])
            fallback.append(info["fallback"])
            act.append(info["act_ms"])
            sim.step(v, w, info=info)
            obs = sim.observation()
            steps += 1
        outcomes.append(sim.outcome.value)
    w = np.asarray(wall)
    return {
        "variant": variant, "solves": int(w.size), "median_ms": float(np.median(w)),
        "p90_ms": float(np.percentile(w, 90)),
        "p99_ms": float(np.percentile(w, 99)), "max_ms": float(np.max(w)), "cpu_median_ms": float(np.median(cpu)),
        "act_median_ms": float(np.median(act)), "iter_median": float(np.median(its)),
        "failed_pct": 100.0 * float(np.mean(failed)), "capped_pct": 100.0 * float(np.mean(capped)),
        "fallback_pct": 100.0 * float(np.mean(fallback)), "build_s": build_s, "outcomes": outcomes,
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--variants", default="sicnav,sicnav_np,mpc_cvmm",
                    help=f"comma-separated subset of {sorted(VARIANTS)}")
    ap.add_argument("--episodes", type=int, default=8, help="scenes with 10 pedestrians to run")
    ap.add_argument("--max-steps", type=int, default=100, help="steps per episode at most")
    ap.add_argument("--pedestrians", type=int, default=10)
    args = ap.parse_args(argv)
    names = [v.strip() for v in args.variants.split(",") if v.strip()]
    bad = [v for v in names if v not in VARIANTS]
    if bad:
        raise ValueError(f"--variants: unknown variant(s) {bad}; allowed: {sorted(VARIANTS)}")
    if args.episodes < 1 or args.max_steps < 1:
        raise ValueError("--episodes and --max-steps must be >= 1")
    scenes = scenes_with(args.pedestrians, args.episodes)
    print(f"random_crowd scenes with {args.pedestrians} pedestrians: {[s.index for s in scenes]}; "
          f"up to {args.max_steps} steps each; OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS')}")
    head = (f"{'variant':<20} {'solves':>6} {'median':>7} {'p90':>7} {'p99':>7} {'max':>7} {'cpu med':>8} "
            f"{'act med':>8} {'iters':>5} {'failed%':>7} {'capped%':>7} {'fallbk%':>7} {'build s':>7}")
    print(head)
    print("-" * len(head))
    for name in names:
        r = measure(name, scenes, args.max_steps)
        print(f"{r['variant']:<20} {r['solves']:>6d} {r['median_ms']:>7.1f} {r['p90_ms']:>7.1f} {r['p99_ms']:>7.1f} "
              f"{r['max_ms']:>7.1f} {r['cpu_median_ms']:>8.1f} {r['act_median_ms']:>8.1f} {r['iter_median']:>5.0f} "
              f"{r['failed_pct']:>7.2f} {r['capped_pct']:>7.2f} {r['fallback_pct']:>7.2f} {r['build_s']:>7.2f}",
              flush=True)
        print(f"{'':<20} outcomes: {r['outcomes']}")
    print("times in ms per solve: IPOPT call wall time (median/p90/p99/max), 'cpu med' = its process CPU time, "
          "'act med' = the whole act() call (warm start + solve), wall")
    return 0


if __name__ == "__main__":
    sys.exit(main())

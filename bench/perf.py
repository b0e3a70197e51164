"""Speed benchmarks, printed as tables of medians (never asserted in unit tests).

    python -m bench.perf env          # ORCA step, env step + observation, env steps/s
    python -m bench.perf overhead     # evaluator overhead only (ORCA baseline) and the 500-episode job
    python -m bench.perf joblib       # SFM + ORCA multirun: basic launcher vs joblib on 2 processes
    python -m bench.perf sogudiff     # one SoGuDiff planning step, per stage; act_batch vs act
    python -m bench.perf value        # CADRL / LSTM-RL / SARL / RGL: one lookahead step; act_batch vs act
    python -m bench.perf escape       # SoGuDiff escape fallback (8 escape projections) vs one projection
    python -m bench.perf scenes       # training-scene generation and the report's bootstrap aggregation
    python -m bench.perf refill       # SoGuDiff lockstep batches refilled as episodes end vs whole batches
    python -m bench.perf all

Each figure is a median over repeats; ratios compare against a baseline measured
in the same process, because the machines are noisy.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import statistics
import tempfile
import time
from typing import Callable

import numpy as np


def _median_us(fn: Callable[[], None], repeats: int) -> tuple[float, float]:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    times.sort()
    return 1e6 * statistics.median(times), 1e6 * times[int(0.9 * (len(times) - 1))]


def print_table(title: str, header: list[str], rows: list[list]) -> None:
    print(f"\n### {title}\n")
    print("| " + " | ".join(header) + " |")
    print("|" + "|".join("---" for _ in header) + "|")
    for r in rows:
        print("| " + " | ".join(f"{v:.2f}" if isinstance(v, float) else str(v) for v in r) + " |")


def bench_env(num_scenes: int = 50, repeats: int = 2000) -> None:
    from envs.orca import benchmark_orca
    from envs.scenarios import get_scene
    from envs.simulator import CrowdSim, SimConfig

    rows = []
    for n in (5, 10, 50):
        r = benchmark_orca(num_agents=n, repeats=repeats, seed=0)
        rows.append([n, r["median_us"], r["p90_us"], {5: "-", 10: "66", 50: "510"}[n]])
    print_table("ORCA pedestrian step (all agents, one call)", ["agents", "median us", "p90 us",
                                                                 "C++ RVO2 binding us (target)"], rows)

    # env step: constant action on random_crowd scenes
    step_times, eps_steps, eps_time = [], 0, 0.0
    for i in range(num_scenes):
        sim = CrowdSim(get_scene("random_crowd", i), SimConfig())
        t_ep = time.perf_counter()
        while not sim.done:
            t0 = time.perf_counter()
            sim.step(0.5, 0.1)
            sim.observation()
            step_times.append(time.perf_counter() - t0)
        eps_time += time.perf_counter() - t_ep
        eps_steps += sim.step_count
    print_table("Environment step (random_crowd, constant action, step + observation)",
                ["scenes", "median us/step", "p90 us/step", "steps/s"],
                [[num_scenes, 1e6 * float(np.median(step_times)), 1e6 * float(np.quantile(step_times, 0.9)),
                  eps_steps / eps_time]])


def bench_overhead(num_scenes: int = 100, repeats: int = 9) -> None:
    """Evaluator overhead for the ORCA baseline: the bare env + planner loop vs ``bench.evaluate.evaluate``.

    The bare loop is what any evaluation must do (scene, simulator, planner); the
    evaluator adds metrics, latency timing, rows and the Parquet store.  Runs are
    interleaved and the medians compared (target ratio <= 1.10), then the whole
    500-episode ``random_crowd`` job is timed once (target <= 120 s on one core).
    """
    from omegaconf import OmegaConf

    from baselines.orca_planner import OrcaPlanner
    from bench.evaluate import evaluate
    from bench.runner import scene_info
    from envs.scenarios import get_scene
    from envs.simulator import CrowdSim, SimConfig

    def bare(n):
        planner = OrcaPlanner()
        cfg = SimConfig()
        for i in range(n):
            sc = get_scene("random_crowd", i)
            sim = CrowdSim(sc, cfg)
            planner.reset(scene_info(sc, cfg, 0, i))
            while not sim.done:
                v, w = planner.act(sim.observation())
                sim.step(v, w)

    def full(n):
        cfg = OmegaConf.create({
            "planner": {"_target_": "baselines.orca_planner.OrcaPlanner"},
            "suite": {"name": "random_crowd", "start": 0, "stop": n},
            "env": {}, "run": {"batch_size": 1, "seed": 0, "save_logs": False, "progress": False},
        })
        with tempfile.TemporaryDirectory() as d, contextlib.redirect_stdout(io.StringIO()):
            evaluate(cfg, d)

    bare(5), full(5)  # warm-up (numba, imports)
    tb, tf = [], []
    for _ in range(repeats):
        t0 = time.perf_counter(); bare(num_scenes); tb.append(time.perf_counter() - t0)  # noqa: E702
        t0 = time.perf_counter(); full(num_scenes); tf.append(time.perf_counter() - t0)  # noqa: E702
    b, f = statistics.median(tb), statistics.median(tf)
    paired = statistics.median(y / x for x, y in zip(tb, tf))  # each pair ran back to back: robust to drift
    t0 = time.perf_counter(); full(500); t500 = time.perf_counter() - t0  # noqa: E702
    print_table(f"Evaluator overhead, ORCA baseline, {num_scenes} random_crowd episodes (median of {repeats})",
                ["bare env+planner loop s", "bench.evaluate s", "ratio of medians", "median paired ratio",
                 "target", "all 500 episodes s", "target s"],
                [[b, f, f"{f / b:.3f}", f"{paired:.3f}", "<= 1.10", t500, "<= 120"]])


def bench_joblib(planners: tuple[str, ...] = ("sfm", "orca"), suite: str = "random_crowd", parts: int = 2,
                 repeats: int = 5) -> None:
    """A Hydra multirun of ``planners`` on the whole ``suite``: the basic launcher (one process, jobs in
    sequence) vs ``hydra/launcher=joblib`` on 2 processes, each job split into ``parts`` interleaved
    parts (``suite.parts``).  Wall time of the whole command, start-up included; ``repeats`` interleaved
    pairs, the median of the paired ratios against the target <= 0.60.  The same two commands on 2
    episodes per job give the fixed cost (interpreter and Hydra start-up, config composition, worker
    start, imports and compiled-kernel loading) that the work itself does not amortise; the floor is the
    ratio a launcher would reach with no cost of its own (the basic launcher's fixed cost, then the work
    split perfectly over 2 processes)."""
    import os
    import subprocess
    import sys

    def multirun(launcher: str, stop: int | None = None) -> float:
        with tempfile.TemporaryDirectory() as d:
            cmd = [sys.executable, "-m", "bench.evaluate", "-m", f"planner={','.join(planners)}",
                   f"suite={suite}", f"suite.parts={parts}", f"suite.part={','.join(map(str, range(parts)))}",
                   "run.progress=false", "run.report=false", f"hydra.sweep.dir={d}", f"hydra/launcher={launcher}"]
            if stop is not None:
                cmd.append(f"suite.stop={stop}")
            if launcher == "joblib":
                cmd.append("hydra.launcher.n_jobs=2")
            t0 = time.perf_counter()
            subprocess.run(cmd, check=True, capture_output=True, env=dict(os.environ, HYDRA_FULL_ERROR="1"))
            return time.perf_counter() - t0

    seq, par, fseq, fpar = [], [], [], []
    for _ in range(repeats):
        seq.append(multirun("basic"))
        par.append(multirun("joblib"))
        fseq.append(multirun("basic", stop=2 * parts))
        fpar.append(multirun("joblib", stop=2 * parts))
    med = statistics.median
    paired = med(p / s for s, p in zip(seq, par))
    print_table(f"Hydra multirun of {', '.join(planners)} on {suite} ({parts} parts each; median of {repeats} "
                f"interleaved pairs)",
                ["basic launcher s", "joblib, 2 processes s", "median paired ratio", "target",
                 "fixed cost basic / joblib s (2 episodes per job)", "ratio of the work alone",
                 "floor: basic's fixed cost + half the work"],
                [[med(seq), med(par), f"{paired:.3f}", "<= 0.60", f"{med(fseq):.2f} / {med(fpar):.2f}",
                  f"{(med(par) - med(fpar)) / (med(seq) - med(fseq)):.3f}",
                  f"{(med(fseq) + (med(seq) - med(fseq)) / 2) / med(seq):.3f}"]])


def bench_sogudiff(num_scenes: int = 8, steps: int = 20) -> None:
    """One SoGuDiff planning step (N=5, 20 DDIM steps, 6 variants, selection, projection), per stage."""
    from bench.runner import scene_info
    from envs.scenarios import get_scene
    from envs.simulator import CrowdSim, SimConfig
    from planners.sogudiff.planner import SoGuDiffPlanner

    planner = SoGuDiffPlanner()
    cfg = SimConfig()
    scenes = [get_scene("random_crowd", i) for i in range(num_scenes)]

    def observations(k):
        sims = [CrowdSim(sc, cfg) for sc in scenes[:k]]
        return sims, [s.observation() for s in sims]

    # single episode: act() per step
    stages, totals = {"sample_ms": [], "select_ms": [], "project_ms": []}, []
    for sc in scenes:
        sim = CrowdSim(sc, cfg)
        planner.reset(scene_info(sc, cfg, 0, sc.index))
        for _ in range(steps):
            if sim.done:
                break
            t0 = time.perf_counter()
            v, w = planner.act(sim.observation())
            totals.append(time.perf_counter() - t0)
            info = planner.step_info()
            for k in stages:
                stages[k].append(info.get(k, float("nan")))
            sim.step(v, w)
    single = 1e3 * statistics.median(totals[5:])
    rows = [["act (one episode)", single, 1e3 * float(np.quantile(totals[5:], 0.9))]]
    rows += [[k.replace("_ms", ""), statistics.median(v[5:]), float(np.quantile(v[5:], 0.9))]
             for k, v in stages.items()]
    # lockstep: act_batch over B episodes, with the default runtime and (where a C++ compiler exists) the
    # batched bfloat16 one (planner.backend=bf16; its first call per batch size compiles, excluded here)
    backends = ["fused"]
    try:
        from planners.sogudiff.runtime_bf16 import check_compiler, cpu_has_fast_bf16

        check_compiler()
        backends.append("bf16")
    except RuntimeError as exc:
        print(f"(bf16 rows skipped: {exc})")
    for backend in backends:
        bp = planner if backend == "fused" else SoGuDiffPlanner(backend="bf16", threads=2)
        for B in (8, 32):
            batch_scenes = [get_scene("random_crowd", i) for i in range(B)]
            sims = [CrowdSim(sc, cfg) for sc in batch_scenes]
            bp.reset_batch([scene_info(sc, cfg, 0, i) for i, sc in enumerate(batch_scenes)])
            per, parts = [], {k: [] for k in stages}
            for j in range(11):
                obs = [s.observation() for s in sims]
                t0 = time.perf_counter()
                acts = bp.act_batch(obs, list(range(B)))
                if j > 0:  # the first call compiles (bf16) or warms up
                    per.append((time.perf_counter() - t0) / B)
                    for k in parts:
                        parts[k].append(float(np.mean([bp.step_info_for(i).get(k, float("nan")) for i in range(B)])))
                for s, (v, w) in zip(sims, acts):
                    if not s.done:
                        s.step(v, w)
            med = 1e3 * statistics.median(per)
            split = ", ".join(f"{k.replace('_ms', '')} {statistics.median(v):.1f}" for k, v in parts.items())
            note = f"ratio to single {med / single:.2f} ({split})"
            if backend == "bf16":
                note += f"; threads 2, native bf16 {'yes' if cpu_has_fast_bf16() else 'NO'}"
            rows.append([f"act_batch {backend}, per episode-step (B={B})", med, note])
    print_table("SoGuDiff planning step (ms; N=5, 20 DDIM steps, per-axis CFG, selector, projection)",
                ["stage", "median ms", "p90 ms / note"], rows)


def bench_value(num_scenes: int = 8, steps: int = 20, batch: int = 32) -> None:
    """One step of each value-network planner (81 lookahead states through the network), single vs batched."""
    from baselines.value_rl.networks import MODELS
    from baselines.value_rl.planner import ValueNetworkPlanner
    from bench.runner import scene_info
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
            planner.reset(scene_info(sc, cfg, 0, i))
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
        planner.reset_batch([scene_info(sc, cfg, 0, i) for i, sc in enumerate(scenes)])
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


def bench_escape(calls: int = 40, headings: int = 8, seed: int = 0) -> None:
    """The escape fallback (planners.sogudiff.escape) against one candidate projection, on the perf problems of
    ``planners.sogudiff.projection_perf`` (all 30 slots) with the nearest pedestrian moved 1.0-1.3 m ahead and
    walking at the robot at 0.6-1.0 m/s, so that the controlled stop loses the clearance and the whole fan of
    ``headings`` escape projections runs.  Medians; the ratio is per problem, paired."""
    from planners.sogudiff.escape import choose_escape
    from planners.sogudiff.projection import FeasibilityProjection
    from planners.sogudiff.projection_perf import make_problem

    rng = np.random.default_rng(seed)
    projection = FeasibilityProjection()
    problems = []
    for _ in range(calls):
        ref, v0, w0, peds, cells = make_problem(rng)
        peds[0] = [rng.uniform(1.0, 1.3), rng.uniform(-0.2, 0.2), -rng.uniform(0.6, 1.0), 0.0]
        problems.append((ref, v0, w0, peds, cells))
    t_one, t_esc, found = [], [], 0
    for i, (ref, v0, w0, peds, cells) in enumerate(problems):
        t0 = time.perf_counter()
        res = projection.solve(ref, v0, w0, peds, cells)
        t1 = time.perf_counter()
        esc = choose_escape(projection, res, v0, w0, peds, cells, headings)
        t2 = time.perf_counter()
        if i >= 3:  # warm-up (numba)
            t_one.append(t1 - t0)
            t_esc.append(t2 - t1)
            found += esc is not None
    ratio = statistics.median(e / o for o, e in zip(t_one, t_esc))
    print_table(f"Escape fallback, {headings} headings ({len(t_one)} problems, 30 obstacle slots)",
                ["one projection ms", "escape step ms", "median paired ratio", "escape plan found"],
                [[1e3 * statistics.median(t_one), 1e3 * statistics.median(t_esc), f"{ratio:.1f}",
                  f"{found}/{len(t_one)}"]])


def bench_scenes(num_scenes: int = 100, first: int = 5000) -> None:
    """Generation time of ``training`` scenes (the demonstration generator draws one per episode) and the
    report's aggregation (10,000 scene-bootstrap resamples over 500 episodes), both once per process."""
    import pandas as pd

    from bench import metrics as M
    from envs.scenarios import get_scene

    get_scene("training", first - 1)  # warm-up
    t0 = time.perf_counter()
    for i in range(first, first + num_scenes):
        get_scene("training", i)
    per_scene = (time.perf_counter() - t0) / num_scenes
    rng = np.random.default_rng(0)
    n = 500
    df = pd.DataFrame({c: np.zeros(n) for c in M.METRIC_COLUMNS})
    df["success"] = (rng.random(n) < 0.9).astype(float)
    df["mean_d"] = rng.random(n)
    df.insert(0, "index", np.arange(n))
    df.insert(0, "suite", "s")
    df["planner_label"] = "a"
    t0 = time.perf_counter()
    M.aggregate(df, ["planner_label"], n_boot=10000)
    t_agg = time.perf_counter() - t0
    print_table("Scene generation and aggregation",
                ["training scene ms", "limit ms", "aggregate 500 rows x 10,000 resamples s", "limit s"],
                [[1e3 * per_scene, "<= 20", t_agg, "<= 5"]])


def bench_refill(num_scenes: int = 64, batch: int = 32, style=(0.0, 1.0, 0.0, 0.0)) -> None:
    """Table II's workload (SoGuDiff on ``geometric`` scenes, one style point, lockstep batches of 32): episodes
    per second with the batch refilled as each episode ends against whole batches, alternating twice in one
    process.  Both runs give the same episodes (per-episode seeds)."""
    from bench.runner import run_episodes
    from envs.scenarios import get_scene
    from planners.sogudiff.planner import SoGuDiffPlanner

    planner = SoGuDiffPlanner(style=style, threads=1)
    scenes = [get_scene("geometric", i) for i in range(num_scenes)]
    list(run_episodes(planner, scenes[:2], batch_size=2, metrics_fn=lambda log: {}))  # kernels loaded
    times: dict[bool, list[float]] = {True: [], False: []}
    steps: dict[bool, list[int]] = {True: [], False: []}
    for refill in (False, True, False, True):
        planner.supports_refill = refill
        t0 = time.perf_counter()
        logs = [log for log, _ in run_episodes(planner, scenes, batch_size=batch, metrics_fn=lambda log: {})]
        times[refill].append(time.perf_counter() - t0)
        steps[refill].append(sum(log.num_steps for log in logs))
    rows = [[("refilled" if r else "whole batches"), num_scenes, steps[r][0], min(times[r]),
             num_scenes / min(times[r])] for r in (False, True)]
    rows.append(["ratio refilled / whole", "", "", min(times[True]) / min(times[False]),
                 min(times[False]) / min(times[True])])
    print_table(f"SoGuDiff lockstep refill ({num_scenes} geometric scenes, style {style}, batch {batch})",
                ["batches", "episodes", "episode-steps", "best of 2 s", "episodes/s"], rows)


SECTIONS = {"env": bench_env, "overhead": bench_overhead, "joblib": bench_joblib, "sogudiff": bench_sogudiff,
            "value": bench_value, "escape": bench_escape, "scenes": bench_scenes,
            "refill": bench_refill}


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("section", choices=sorted(SECTIONS) + ["all"])
    args = parser.parse_args(argv)
    names = sorted(SECTIONS) if args.section == "all" else [args.section]
    for name in names:
        SECTIONS[name]()


if __name__ == "__main__":
    main()

"""Simulator and evaluator speed: the ORCA step, the env step, the evaluator's overhead, the joblib launcher,
scene generation and the report's aggregation."""

from __future__ import annotations

import contextlib
import io
import statistics
import tempfile
import time

import numpy as np

from bench.perf.common import print_table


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
    from planners.base import SceneInfo
    from envs.scenarios import get_scene
    from envs.simulator import CrowdSim, SimConfig

    def bare(n):
        planner = OrcaPlanner()
        cfg = SimConfig()
        for i in range(n):
            sc = get_scene("random_crowd", i)
            sim = CrowdSim(sc, cfg)
            planner.reset(SceneInfo.from_scene(sc, cfg, 0, i))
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



def bench_vector_env(sizes=(1, 4, 16, 64), steps: int = 300, seed: int = 0) -> None:
    """``SyncVectorEnv`` over ``CrowdNavEnv`` vs :class:`envs.vector_env.CrowdNavVectorEnv` on ``random_crowd``,
    side by side in one process: median wall time of one vector step (random actions, autoreset on)."""
    import gymnasium as gym

    from envs.crowd_env import CrowdNavEnv
    from envs.vector_env import CrowdNavVectorEnv

    rows = []
    for B in sizes:
        envs = {"SyncVectorEnv": gym.vector.SyncVectorEnv([lambda: CrowdNavEnv("random_crowd") for _ in range(B)]),
                "CrowdNavVectorEnv": CrowdNavVectorEnv(B, "random_crowd")}
        med = {}
        for name, env in envs.items():
            rng = np.random.default_rng(seed)
            env.reset(seed=seed)
            times = []
            for _ in range(steps):
                a = np.stack([rng.uniform(0, 1, B), rng.uniform(-2, 2, B)], axis=1).astype(np.float32)
                t0 = time.perf_counter()
                env.step(a)
                times.append(time.perf_counter() - t0)
            med[name] = float(np.median(times))
        s, v = med["SyncVectorEnv"], med["CrowdNavVectorEnv"]
        rows.append([B, 1e3 * s, B / s, 1e3 * v, B / v, s / v])
    print_table("Vector environment step (random_crowd, random actions): SyncVectorEnv vs CrowdNavVectorEnv",
                ["scenes", "sync ms/step", "sync steps/s", "vector ms/step", "vector steps/s", "speed-up"], rows)

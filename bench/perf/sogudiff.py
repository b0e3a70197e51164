"""SoGuDiff speed: one planning step per stage, the escape fallback, lockstep refill."""

from __future__ import annotations

import os
import statistics
import time

import numpy as np

from bench.perf.common import print_table


def fast_settings() -> dict:
    """The sampler settings of ``conf/planner/sogudiff_fast.yaml`` (solver, timestep_spacing, ddim_steps)."""
    from importlib.resources import files

    import yaml

    d = yaml.safe_load((files("conf") / "planner" / "sogudiff_fast.yaml").read_text())
    return {k: d[k] for k in ("solver", "timestep_spacing", "ddim_steps")}


def _single_step_rows(planner, label: str, num_scenes: int, steps: int) -> tuple[float, list]:
    """Median act() latency over ``steps`` steps of ``num_scenes`` episodes, and one row per stage."""
    from envs.scenarios import get_scene
    from envs.simulator import CrowdSim, SimConfig
    from planners.base import SceneInfo

    cfg = SimConfig()
    stages, totals = {"sample_ms": [], "select_ms": [], "project_ms": []}, []
    for sc in [get_scene("random_crowd", i) for i in range(num_scenes)]:
        sim = CrowdSim(sc, cfg)
        planner.reset(SceneInfo.from_scene(sc, cfg, 0, sc.index))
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
    rows = [[f"{label}: act (one episode)", single, 1e3 * float(np.quantile(totals[5:], 0.9))]]
    rows += [[f"{label}: {k.replace('_ms', '')}", statistics.median(v[5:]), float(np.quantile(v[5:], 0.9))]
             for k, v in stages.items()]
    return single, rows


def _batch_row(planner, label: str, batch: int, single: float) -> list:
    """Median act_batch latency per episode-step over ``batch`` lockstep episodes (first call excluded)."""
    from envs.scenarios import get_scene
    from envs.simulator import CrowdSim, SimConfig
    from planners.base import SceneInfo

    cfg = SimConfig()
    scenes = [get_scene("random_crowd", i) for i in range(batch)]
    sims = [CrowdSim(sc, cfg) for sc in scenes]
    planner.reset_batch([SceneInfo.from_scene(sc, cfg, 0, i) for i, sc in enumerate(scenes)])
    per, parts = [], {k: [] for k in ("sample_ms", "select_ms", "project_ms")}
    for j in range(11):
        obs = [s.observation() for s in sims]
        t0 = time.perf_counter()
        acts = planner.act_batch(obs, list(range(batch)))
        if j > 0:  # the first call compiles (bf16) or warms up
            per.append((time.perf_counter() - t0) / batch)
            for k in parts:
                parts[k].append(float(np.mean([planner.step_info_for(i).get(k, float("nan")) for i in range(batch)])))
        for s, (v, w) in zip(sims, acts):
            if not s.done:
                s.step(v, w)
    med = 1e3 * statistics.median(per)
    split = ", ".join(f"{k.replace('_ms', '')} {statistics.median(v):.1f}" for k, v in parts.items())
    return [f"{label}: act_batch, per episode-step (B={batch})", med, f"ratio to its act {med / single:.2f} ({split})"]


def bench_sogudiff(num_scenes: int = 8, steps: int = 20) -> None:
    """One SoGuDiff planning step (N=5, 6 variants, selection, projection), per stage, and act_batch per
    episode-step, for the paper's sampler (20 DDIM steps) and the fast one (``planner=sogudiff_fast``) side
    by side in one process; the batched bfloat16 runtime where the CPU has native bfloat16."""
    from bench.provenance import cpu_description
    from planners.sogudiff.planner import SoGuDiffPlanner

    fast = fast_settings()
    fast_label = f"fast ({fast['solver']}, {fast['timestep_spacing']}, {fast['ddim_steps']} steps)"
    samplers = [("paper (ddim, leading, 20 steps)", SoGuDiffPlanner(threads=1)),
                (fast_label, SoGuDiffPlanner(threads=1, **fast))]
    rows, singles = [], {}
    for label, planner in samplers:
        singles[label], stage_rows = _single_step_rows(planner, label, num_scenes, steps)
        rows += stage_rows
    rows.append(["fast / paper, act", singles[fast_label] / singles[samplers[0][0]], ""])
    for label, planner in samplers:
        for batch in (8, 32):
            rows.append(_batch_row(planner, label, batch, singles[label]))
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    if cores > 1:  # the batch's scenes on one thread per core (planner.scene_threads)
        threaded = SoGuDiffPlanner(threads=1, scene_threads=cores, **fast)
        rows.append(_batch_row(threaded, f"{fast_label}, {cores} scene threads", 32, singles[fast_label]))
    try:
        from planners.sogudiff.runtime.bf16 import check_compiler, cpu_has_fast_bf16

        check_compiler()
        if not cpu_has_fast_bf16():
            raise RuntimeError("no AMX / AVX512-BF16 on this CPU, where bfloat16 is emulated and slower")
        bp = SoGuDiffPlanner(backend="bf16", threads=2)
        for batch in (8, 32):
            rows.append(_batch_row(bp, "paper, bf16 backend, 2 threads", batch, singles[samplers[0][0]]))
    except RuntimeError as exc:
        print(f"(bf16 rows skipped: {exc})")
    print_table(f"SoGuDiff planning step (ms; N=5, per-axis CFG, selector, projection; one thread) on "
                f"{cpu_description()}", ["stage", "median ms", "p90 ms / note"], rows)


def bench_escape(calls: int = 40, headings: int = 8, seed: int = 0) -> None:
    """The escape fallback (planners.sogudiff.projection.escape) against one candidate projection, on the
    perf problems of ``bench.perf.projection`` (all 30 slots) with the nearest pedestrian moved 1.0-1.3 m ahead and
    walking at the robot at 0.6-1.0 m/s, so that the controlled stop loses the clearance and the whole fan of
    ``headings`` escape projections runs.  Medians; the ratio is per problem, paired."""
    from planners.sogudiff.projection.escape import choose_escape
    from planners.sogudiff.projection.ocp import FeasibilityProjection
    from bench.perf.projection import make_problem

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


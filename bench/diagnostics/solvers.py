"""Few-step samplers against the paper's 20 DDIM steps, open loop, on the same scenes and the same noise.

    python -m bench.diagnostics.solvers [--checkpoint NAME|PATH] [--scenes 100] [--configs ddim:leading:10 ...]

For every ``solver:spacing:steps`` configuration (see
:func:`planners.sogudiff.model.diffusion.sampler_schedule`) and every style of
:data:`bench.diagnostics.openloop.STYLES`, it samples the N candidates of each ``geometric_100`` scene at
t = 0 with the noise the paper sampler gets, and reports

* the plan difference to the paper sampler's candidates: the mean and the 95th percentile, over
  candidates, of the mean waypoint distance (m), and the mean final-waypoint distance;
* the open-loop style measures of :mod:`bench.diagnostics.openloop` (clearance at prox +-1, pass side at
  pass +-1, progress at yield +-1, group gap at group +-1), so an axis whose effect shrinks shows up here
  before any closed-loop run;
* the median latency of one guided sample (B = 1, N = 5, one thread).

It screens configurations; the closed-loop equivalence on ``geometric_100`` is the evaluator's job
(``docs/performance.md``).
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from bench.diagnostics.openloop import STYLES, conditioning, mean_measure, scene_arguments, scene_measures
from bench.provenance import cpu_description

REFERENCE = "ddim:leading:20"
DEFAULT_CONFIGS = (REFERENCE, "ddim:leading:10", "ddim:matched:10", "dpmpp_2m:matched:10", "dpmpp_2m:matched:8",
                   "dpmpp_2m:leading:10", "dpmpp_2m:matched:6", "ddim:matched:5", "dpmpp_2m:matched:5")
#: (style, measure) pairs shown beside the plan difference
MEASURES = (("prox-1", "clearance"), ("prox+1", "clearance"), ("pass-1", "pass_side"), ("pass+1", "pass_side"),
            ("yield-1", "progress"), ("yield+1", "progress"), ("group-1", "group_gap"), ("group+1", "group_gap"))


def parse_config(text: str) -> tuple[str, str, int]:
    """``solver:spacing:steps`` -> its parts (checked by the sampler)."""
    parts = text.split(":")
    if len(parts) != 3 or not parts[2].isdigit():
        raise ValueError(f"sampler configuration {text!r}; expected solver:spacing:steps, e.g. dpmpp_2m:matched:10")
    return parts[0], parts[1], int(parts[2])


def run(checkpoint=None, configs=DEFAULT_CONFIGS, n_scenes: int = 100, num_samples: int = 5, seed: int = 0) -> list:
    from envs.scenarios import get_scene
    from envs.simulator import CrowdSim, SimConfig
    from planners.sogudiff.planner import resolve_checkpoint
    from planners.sogudiff.runtime.sampler import GuidedSampler

    path = str(resolve_checkpoint(checkpoint))
    scenes = [get_scene("geometric_100", i) for i in range(n_scenes)]
    cond = conditioning(scenes)
    gids = [CrowdSim(sc, SimConfig()).observation().pedestrian_group_ids for sc in scenes]
    configs = [REFERENCE] + [c for c in configs if c != REFERENCE]
    samples, rows = {}, []
    for name in configs:
        solver, spacing, steps = parse_config(name)
        sampler = GuidedSampler(path, num_samples=num_samples, ddim_steps=steps, solver=solver,
                                timestep_spacing=spacing, threads=1)
        row = {"config": name, "measures": {}}
        diffs, finals = [], []
        for style_name, style in STYLES.items():
            st = np.repeat(np.asarray(style, dtype=np.float32)[None], len(scenes), axis=0)
            traj = np.asarray(sampler.sample(cond, st, seed=seed))  # [B, N, 32, 2]
            samples[(name, style_name)] = traj
            ref = samples[(REFERENCE, style_name)]
            d = np.linalg.norm(traj - ref, axis=-1)  # [B, N, 32]
            diffs.append(d.mean(-1).ravel())
            finals.append(d[..., -1].ravel())
            per_scene = [scene_measures(traj[b], cond["obstacles"][b], cond["obstacle_mask"][b], sc.category, gids[b])
                         for b, sc in enumerate(scenes)]
            for s_name, key in MEASURES:
                if s_name == style_name:
                    row["measures"][(s_name, key)] = mean_measure(per_scene, key)
        diffs, finals = np.concatenate(diffs), np.concatenate(finals)
        row.update(mean_m=float(diffs.mean()), p95_m=float(np.quantile(diffs, 0.95)), final_m=float(finals.mean()))
        one = {k: v[:1] for k, v in cond.items()}
        sampler.sample(one, np.zeros((1, 4), np.float32), seed=1)  # warm-up (numba compiles on first use)
        times = []
        for i in range(20):
            t0 = time.perf_counter()
            sampler.sample(one, np.array([[0.5, 0, 0, 0]], np.float32), seed=i)
            times.append(time.perf_counter() - t0)
        row["latency_ms"] = 1e3 * float(np.median(times))
        rows.append(row)
        print(f"{name}: mean {row['mean_m']:.3f} m, {row['latency_ms']:.1f} ms", flush=True)
    return rows


def table(rows: list) -> str:
    head = ["sampler (solver:spacing:steps)", "plan diff mean / p95 (m)", "final wp diff (m)"]
    head += [f"{s} {k}" for s, k in MEASURES] + ["ms / sample (B=1)"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        cells = [r["config"], f"{r['mean_m']:.3f} / {r['p95_m']:.3f}", f"{r['final_m']:.3f}"]
        cells += [f"{r['measures'][m]:+.3f}" for m in MEASURES] + [f"{r['latency_ms']:.1f}"]
        lines.append("| " + " | ".join(cells) + " |")
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    lines.append("")
    lines.append(f"CPU: {cpu_description()}, one thread, load average {load:.1f} on {os.cpu_count()} CPUs")
    return "\n".join(lines)


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    scene_arguments(p)
    p.add_argument("--configs", nargs="+", default=list(DEFAULT_CONFIGS), help="solver:spacing:steps ...")
    args = p.parse_args(argv)
    try:
        for c in args.configs:
            parse_config(c)
    except ValueError as exc:
        raise SystemExit(f"error: {exc}")
    print(table(run(args.checkpoint, args.configs, args.scenes, args.samples, args.seed)))


if __name__ == "__main__":
    main()

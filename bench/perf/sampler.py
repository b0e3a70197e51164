"""Latency of one guided sample: ``python -m bench.perf.sampler [--config default] [--backend fused] ...``.

Random weights of a model config (or a checkpoint), one table row per (U-Net widths, DDIM steps):
parameters, FLOPs of one sample-forward, and the wall-clock and CPU time of ``GuidedSampler.sample``.
"""

from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np
import torch
import yaml

from planners.sogudiff.data.dataset import NormStats
from planners.sogudiff.model.diffusion import alphas_cumprod
from planners.sogudiff.model.guidance import VARIANTS
from planners.sogudiff.model.network import ModelConfig, SoGuDiffModel, count_parameters
from planners.sogudiff.model.checkpoint import SoGuDiffCheckpoint, load_checkpoint
from planners.sogudiff.runtime.sampler import BACKENDS, GuidedSampler


def count_flops(model: SoGuDiffModel, num_samples: int = 5, variants: int = 6, batch: int = 1) -> dict:
    """FLOPs (2 per multiply-add, matrix products and convolutions only) of one sample-forward of the
    U-Net (K/V precomputed), of one batched denoising step as the sampler runs it (prefix shared over the
    variants), and of the conditioning (token encoder + K/V) per call."""
    from torch.utils.flop_counter import FlopCounterMode

    var = VARIANTS["per_axis"][-variants:]
    bv = batch * len(var)
    cond = {"start": torch.zeros(batch, 2), "goal": torch.ones(batch, 2), "obstacles": torch.zeros(batch, 10, 4),
            "obstacle_mask": torch.ones(batch, 10, dtype=torch.bool), "map": torch.zeros(batch, 50, 50),
            "has_map": torch.ones(batch, dtype=torch.bool)}
    scene_keep = torch.tensor([v.scene for v in var] * batch)
    style_keep = torch.tensor([v.style for v in var] * batch)
    index = torch.arange(batch).repeat_interleave(len(var))
    with torch.no_grad():
        with FlopCounterMode(display=False) as fc:
            kv, bias = model.context_cache(cond, torch.zeros(bv, 4), scene_keep, style_keep, index)
        ctx = fc.get_total_flops()
        tt = model.unet.time_cache(torch.tensor([50]))
        with FlopCounterMode(display=False) as fc:
            model.unet(torch.zeros(batch * num_samples, 2, model.cfg.horizon), tt, kv, bias, variants=len(var),
                       group=num_samples)
        step = fc.get_total_flops()
        kv1 = [(k[:1], v[:1]) for k, v in kv]
        with FlopCounterMode(display=False) as fc:
            model.unet(torch.zeros(1, 2, model.cfg.horizon), tt, kv1, bias[:1])
        single = fc.get_total_flops()
    return {"per_sample_forward": single, "per_step": step, "conditioning": ctx,
            "per_step_per_sample_forward": step / (batch * num_samples * len(var))}


def benchmark(sampler: GuidedSampler, batch: int = 1, calls: int = 30, style=(0.5, 0.0, 0.0, 0.0), seed: int = 0,
              warmup: int = 3) -> dict:
    """Latency of ``sampler.sample`` on a fixed scene (1-3 pedestrians, a map): wall-clock median,
    10th/90th percentiles and process CPU time, in milliseconds, over ``calls`` calls after ``warmup``."""
    rng = np.random.default_rng(seed)
    mask = np.zeros((batch, 10), bool)
    mask[:, :3] = True
    cond = {"start": np.tile([0.6, 0.0], (batch, 1)), "goal": rng.uniform(2, 6, (batch, 2)),
            "obstacles": np.where(mask[..., None], rng.normal(0, 2, (batch, 10, 4)), 0.0), "obstacle_mask": mask,
            "map": (rng.random((batch, 50, 50)) > 0.9).astype(np.uint8), "has_map": np.ones(batch, bool)}
    styles = np.tile(np.asarray(style, float), (batch, 1))
    t0 = time.perf_counter()
    sampler.sample(cond, styles, seed=seed)
    first = time.perf_counter() - t0
    for i in range(warmup - 1):
        sampler.sample(cond, styles, seed=seed + i)
    wall, cpu = [], []
    for i in range(calls):
        t, c = time.perf_counter(), time.process_time()
        sampler.sample(cond, styles, seed=seed + i)
        wall.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    wall, cpu = np.array(wall) * 1e3, np.array(cpu) * 1e3
    return {"first_call_s": first, "median_ms": float(np.median(wall)), "p10_ms": float(np.percentile(wall, 10)),
            "p90_ms": float(np.percentile(wall, 90)), "cpu_median_ms": float(np.median(cpu)), "calls": calls}


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m bench.perf.sampler",
                                 description="Latency of one guided sample (N candidates, DDIM, per-axis CFG)")
    ap.add_argument("--checkpoint", default=None, help="a checkpoint (default: random weights of --config)")
    ap.add_argument("--config", default="default", help="conf/sogudiff_model/<name>.yaml")
    ap.add_argument("--channels", action="append", default=None,
                    help="override the U-Net widths, e.g. 32,48,64 (repeat for a trade-off table)")
    ap.add_argument("--backend", default="fused", choices=BACKENDS)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--steps", type=int, nargs="+", default=[5, 10, 20])
    ap.add_argument("--batch", type=int, default=1)
    ap.add_argument("--num-samples", type=int, default=5)
    ap.add_argument("--calls", type=int, default=30)
    args = ap.parse_args(argv)
    from importlib.resources import files

    conf_dir = files("conf") / "sogudiff_model"  # the shipped configs (package data)
    rows = []
    widths = args.channels or [None]
    for width in widths:
        if args.checkpoint:
            ck = load_checkpoint(args.checkpoint)
        else:
            d = yaml.safe_load((conf_dir / f"{args.config}.yaml").read_text())
            if width:
                d["channels"] = [int(c) for c in width.split(",")]
            torch.manual_seed(0)
            cfg = ModelConfig.from_dict(d)
            ck = SoGuDiffCheckpoint(model=SoGuDiffModel(cfg).eval(), config=cfg, norm_stats=NormStats.identity(),
                                    cfg_mode="union", alphas_cumprod=alphas_cumprod())
        fl = count_flops(ck.model, args.num_samples, variants=5, batch=args.batch)
        for steps in args.steps:
            sampler = GuidedSampler(ck, num_samples=args.num_samples, ddim_steps=steps, threads=args.threads,
                                    backend=args.backend)
            r = benchmark(sampler, batch=args.batch, calls=args.calls)
            rows.append({"channels": list(ck.config.channels), "params_M": count_parameters(ck.model) / 1e6,
                         "MFLOP_sample_fwd": fl["per_sample_forward"] / 1e6,
                         "MFLOP_step_eff": fl["per_step"] / 1e6, "MFLOP_cond": fl["conditioning"] / 1e6,
                         "steps": steps, **r})
            print(json.dumps(rows[-1]), flush=True)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"\nbackend={args.backend} threads={args.threads} B={args.batch} N={args.num_samples} "
          f"(load average {load:.2f} on {os.cpu_count()} CPUs)")
    print("| U-Net widths | params | MFLOP/sample-fwd | DDIM steps | median ms | p10 | p90 | CPU ms |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {tuple(r['channels'])} | {r['params_M']:.2f} M | {r['MFLOP_sample_fwd']:.2f} | {r['steps']} | "
              f"{r['median_ms']:.1f} | {r['p10_ms']:.1f} | {r['p90_ms']:.1f} | {r['cpu_median_ms']:.1f} |")
    return rows


if __name__ == "__main__":
    main()

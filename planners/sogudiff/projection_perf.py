"""Solve-time distribution of the feasibility projection per solver variant.

Run: ``python -m planners.sogudiff.projection_perf [--calls 60] [--seed 0]``.

Every problem uses all 30 obstacle slots (10 pedestrians, 20 static map cells) with
2-3 pedestrians crossing the reference, so that 2-3 clearance constraints are active
at the solution.  Each variant solves the same problems in the same order, from the
candidate warm start (the projection keeps no state between calls, as in the paper).
The objective gap is (J_variant - J_ipopt) / |J_ipopt| with J evaluated by
:meth:`FeasibilityProjection.objective` on the returned (rolled-out) trajectory and
J_ipopt from IPOPT run to convergence (tol 1e-8) on the same inputs.

Timings are single-threaded: OPENBLAS_NUM_THREADS etc. are pinned to 1 (the script
re-executes itself once to set them before numpy loads).
"""

from __future__ import annotations

import argparse
import os
import sys

_THREAD_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS")

if __name__ == "__main__" and any(os.environ.get(k) != "1" for k in _THREAD_VARS):
    env = dict(os.environ, **{k: "1" for k in _THREAD_VARS})
    os.execve(sys.executable, [sys.executable, "-m", "planners.sogudiff.projection_perf", *sys.argv[1:]], env)

import math  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

from planners.sogudiff.projection import FeasibilityProjection, ProjectionConfig, SOLVERS  # noqa: E402


def make_problem(rng: np.random.Generator, config: ProjectionConfig = ProjectionConfig(), n_cross: int = None):
    """A random projection problem: (reference [32, 2], v0, w0, pedestrians [10, 4], static cells [20, 2]).

    The reference is a constant-curvature arc at 0.6-1.0 m/s with 1 cm noise;
    ``n_cross`` (2 or 3 when None) pedestrians are timed to stand on the reference at
    distinct nodes, the others walk 3-6 m away; the 20 static cells form a wall 1.2-1.6 m
    to one side of the path.
    """
    N, dt = config.horizon_intervals, config.dt
    t = np.arange(N + 1) * dt
    speed = rng.uniform(0.6, 1.0)
    kappa = rng.uniform(-0.6, 0.6)
    th = kappa * speed * t
    ref = np.zeros((N + 1, 2))
    ref[1:, 0] = np.cumsum(speed * np.cos(th[:-1]) * dt)
    ref[1:, 1] = np.cumsum(speed * np.sin(th[:-1]) * dt)
    ref[1:] += rng.normal(0, 0.01, size=(N, 2))
    ref[0] = 0.0
    v0 = float(np.clip(speed + rng.normal(0, 0.1), 0.0, 1.0))
    w0 = float(kappa * speed + rng.normal(0, 0.1))
    n_cross = int(rng.integers(2, 4)) if n_cross is None else n_cross
    peds = np.zeros((config.num_pedestrian_slots, 4))
    nodes = rng.choice(np.arange(12, N), size=n_cross, replace=False)
    for i, k in enumerate(nodes):
        sp = rng.uniform(0.0, 1.2)
        ang = rng.uniform(-math.pi, math.pi)
        vel = sp * np.array([math.cos(ang), math.sin(ang)])
        meet = ref[k] + rng.uniform(-0.25, 0.25, size=2)
        p0 = meet - vel * t[k]
        if np.hypot(*p0) < 0.8:  # keep the start clear of the robot
            p0 = meet
            vel = 0.0 * vel
        peds[i, :2], peds[i, 2:] = p0, vel
    for i in range(n_cross, config.num_pedestrian_slots):
        ang = rng.uniform(-math.pi, math.pi)
        rad = rng.uniform(3.0, 6.0)
        peds[i, :2] = rad * np.array([math.cos(ang), math.sin(ang)])
        peds[i, 2:] = rng.normal(0, 0.5, size=2)
    side = rng.choice([-1.0, 1.0])
    off = rng.uniform(1.2, 1.6)
    s = np.linspace(-0.6, 3.2, config.num_static_slots)
    h0 = th[N // 2]
    nrm = np.array([-math.sin(h0), math.cos(h0)])
    tan = np.array([math.cos(h0), math.sin(h0)])
    base = ref[N // 2] - tan * ref[N // 2] @ tan
    cells = base[None, :] + side * off * nrm[None, :] + s[:, None] * tan[None, :]
    return ref, v0, w0, peds, cells


def _percentiles(x):
    x = np.asarray(x, dtype=float)
    return float(np.median(x)), float(np.percentile(x, 90)), float(np.max(x))


def run(calls: int = 60, seed: int = 0, solvers=SOLVERS, warmup: int = 3):
    """Time every solver variant on the same problems; returns {solver: summary dict}."""
    rng = np.random.default_rng(seed)
    problems = [make_problem(rng) for _ in range(calls)]
    ref_proj = FeasibilityProjection(ProjectionConfig(solver="ipopt"))
    ref_obj = []
    for prob in problems:
        ref_obj.append(ref_proj.solve(*prob).objective)
    ref_obj = np.array(ref_obj)
    out = {}
    for name in solvers:
        t0 = time.perf_counter()
        proj = FeasibilityProjection(ProjectionConfig(solver=name))
        for prob in problems[:warmup]:  # jit / first-call costs
            proj.solve(*prob)
        build_s = time.perf_counter() - t0
        ms, gaps, acc, iters, active, pens = [], [], [], [], [], []
        for prob, jref in zip(problems, ref_obj):
            res = proj.solve(*prob)
            ms.append(res.solve_ms)
            gaps.append((res.objective - jref) / abs(jref))
            acc.append(res.accepted)
            iters.append(res.iterations)
            pens.append(res.max_penetration)
            ref_xy, _, _, peds, cells = prob
            pts = np.concatenate([peds[:, None, :2] + np.arange(32)[None, :, None] * 0.05 * peds[:, None, 2:],
                                  np.repeat(cells[:, None, :], 32, axis=1)])
            d = np.hypot(res.states[None, 1:, 0] - pts[:, 1:, 0], res.states[None, 1:, 1] - pts[:, 1:, 1])
            active.append(int(np.sum(np.min(d, axis=1) < 0.65 + 1e-3)))
        med, p90, mx = _percentiles(ms)
        g = np.array(gaps)
        out[name] = dict(median_ms=med, p90_ms=p90, max_ms=mx, build_s=build_s, accepted=int(np.sum(acc)),
                         calls=calls, gap_median=float(np.median(g)), gap_max=float(np.max(g)),
                         iters_median=float(np.median(iters)), active_median=float(np.median(active)),
                         pen_max=float(np.max(pens)))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=60)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--solvers", nargs="*", default=list(SOLVERS), choices=list(SOLVERS))
    args = ap.parse_args(argv)
    res = run(args.calls, args.seed, args.solvers)
    print(f"projection solve time, {args.calls} problems, 30 slots used, 2-3 crossing pedestrians, "
          f"threads={os.environ.get('OPENBLAS_NUM_THREADS')}")
    print(f"{'solver':<10} {'median ms':>9} {'p90 ms':>7} {'max ms':>7} {'build+warmup s':>14} {'accepted':>9} "
          f"{'iters':>5} {'active':>6} {'gap median':>11} {'gap max':>9} {'pen max':>8}")
    for name, r in res.items():
        print(f"{name:<10} {r['median_ms']:9.2f} {r['p90_ms']:7.2f} {r['max_ms']:7.2f} {r['build_s']:14.2f} "
              f"{r['accepted']:>4}/{r['calls']:<4} {r['iters_median']:5.0f} {r['active_median']:6.0f} "
              f"{r['gap_median']:11.2e} {r['gap_max']:9.2e} {r['pen_max']:8.3f}")


if __name__ == "__main__":
    main()

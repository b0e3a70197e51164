"""Solve-time distribution of the feasibility projection per solver variant.

Run: ``python -m bench.perf.projection [--calls 60] [--seed 0] [--variants gn_sqp ipopt]``.

Every problem uses all 30 obstacle slots (10 pedestrians, 20 static map cells) with
2-3 pedestrians beside the reference, so that 1-3 clearance constraints are active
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
    os.execve(sys.executable, [sys.executable, "-m", "bench.perf.projection", *sys.argv[1:]], env)

import math  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

from planners.sogudiff.projection.ocp import FeasibilityProjection, ProjectionConfig  # noqa: E402


def make_problem(rng: np.random.Generator, config: ProjectionConfig = ProjectionConfig(), n_cross: int = None):
    """A random projection problem: (reference [32, 2], v0, w0, pedestrians [10, 4], static cells [20, 2]).

    The reference is a constant-curvature arc at 0.6-1.0 m/s with 1 cm noise;
    ``n_cross`` (2 or 3 when None) pedestrians, standing or walking along the path at
    0.2-0.5 m/s, are 0.15-0.45 m beside the reference at distinct nodes >= 20 (t >= 1 s),
    so the projection has to bend the path; the others walk 3-6 m away; the 20 static
    cells form a wall 1.2-1.6 m to one side of the path.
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
    nodes = rng.choice(np.arange(20, N + 1), size=n_cross, replace=False)
    for i, k in enumerate(nodes):
        k = int(k)
        tang = ref[min(k + 1, N)] - ref[k - 1]
        tang /= max(np.hypot(*tang), 1e-9)
        nrm = np.array([-tang[1], tang[0]])
        # standing, or walking roughly along the path (being overtaken) at 0.2-0.5 m/s
        if rng.random() < 0.5:
            vel = np.zeros(2)
        else:
            ang = math.atan2(tang[1], tang[0]) + rng.uniform(-math.pi / 4, math.pi / 4)
            vel = rng.uniform(0.2, 0.5) * np.array([math.cos(ang), math.sin(ang)])
        meet = ref[k] + rng.choice([-1.0, 1.0]) * rng.uniform(0.15, 0.45) * nrm
        peds[i, :2], peds[i, 2:] = meet - t[k] * vel, vel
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


#: Variants timed by default: label -> config.  gn_sqp is the default solver (the paper's 5-iteration
#: budget); gn_sqp_20 shows what a larger budget buys; ipopt is the converged reference; sqpmethod is
#: CasADi's own SQP with OSQP and the Gauss-Newton Hessian (5 iterations).
VARIANTS = {
    "gn_sqp": ProjectionConfig(solver="gn_sqp"),
    "gn_sqp_20": ProjectionConfig(solver="gn_sqp", max_sqp_iters=20),
    "ipopt": ProjectionConfig(solver="ipopt"),
    "sqpmethod": ProjectionConfig(solver="sqpmethod"),
}


def _active_count(res, prob, clearance=0.65):
    """Obstacle slots within 1 mm of the clearance at some node >= 1 (active clearance constraints)."""
    _, _, _, peds, cells = prob
    k = np.arange(res.states.shape[0])[None, :, None] * 0.05
    pts = np.concatenate([peds[:, None, :2] + k * peds[:, None, 2:], np.repeat(cells[:, None, :], k.shape[1], 1)])
    d = np.hypot(res.states[None, 1:, 0] - pts[:, 1:, 0], res.states[None, 1:, 1] - pts[:, 1:, 1])
    return int(np.sum(np.min(d, axis=1) < clearance + 1e-3))


def run(calls: int = 60, seed: int = 0, variants=None, warmup: int = 3, slow_calls: int = 20, repeat: int = 1):
    """Time every variant on the same problems; returns {label: summary dict}.

    The CasADi variants (ipopt, sqpmethod: hundreds of ms per call) are timed on the first
    ``slow_calls`` problems only; the objective gaps use IPOPT on every problem.  With
    ``repeat > 1`` each problem is solved that many times and the fastest time is kept (an
    estimate of the uncontended time on a shared machine; the solves are deterministic).
    """
    variants = VARIANTS if variants is None else variants
    rng = np.random.default_rng(seed)
    problems = [make_problem(rng) for _ in range(calls)]
    ref_proj = FeasibilityProjection(ProjectionConfig(solver="ipopt"))
    ref_res = [ref_proj.solve(*prob) for prob in problems]
    ref_obj = np.array([r.objective for r in ref_res])
    out = {}
    for name, cfg in variants.items():
        t0 = time.perf_counter()
        proj = FeasibilityProjection(cfg)
        for prob in problems[:warmup]:  # jit / first-call costs
            proj.solve(*prob)
        build_s = time.perf_counter() - t0
        n = calls if cfg.solver == "gn_sqp" else min(calls, slow_calls)
        ms, gaps, acc, iters, active, agree = [], [], [], [], [], []
        for prob, jref, rref in zip(problems[:n], ref_obj, ref_res):
            res = proj.solve(*prob)
            best = res.solve_ms
            for _ in range(repeat - 1 if cfg.solver == "gn_sqp" else 0):
                best = min(best, proj.solve(*prob).solve_ms)
            ms.append(best)
            gaps.append((res.objective - jref) / abs(jref))
            acc.append(res.accepted)
            agree.append(res.accepted == rref.accepted)
            iters.append(res.iterations)
            active.append(_active_count(res, prob))
        med, p90, mx = _percentiles(ms)
        g = np.array(gaps)
        out[name] = dict(median_ms=med, p90_ms=p90, max_ms=mx, build_s=build_s, accepted=int(np.sum(acc)),
                         calls=n, agree=int(np.sum(agree)), gap_median=float(np.median(g)),
                         gap_p90=float(np.percentile(g, 90)), gap_max=float(np.max(g)),
                         iters_median=float(np.median(iters)), active_median=float(np.median(active)))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=60)
    ap.add_argument("--slow-calls", type=int, default=20, help="problems timed for the CasADi variants")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--repeat", type=int, default=1, help="gn_sqp variants: keep the fastest of this many solves")
    ap.add_argument("--variants", nargs="*", default=list(VARIANTS), choices=list(VARIANTS))
    args = ap.parse_args(argv)
    res = run(args.calls, args.seed, {k: VARIANTS[k] for k in args.variants}, slow_calls=args.slow_calls,
              repeat=max(1, args.repeat))
    print(f"projection solve time per call (ms, single thread, Python prep included, fastest of "
          f"{max(1, args.repeat)} for gn_sqp), seed {args.seed}; "
          f"30 obstacle slots used, 2-3 pedestrians beside the reference")
    print(f"{'variant':<10} {'median':>7} {'p90':>7} {'max':>7} {'build+warm s':>12} {'calls':>5} "
          f"{'accepted':>8} {'=ipopt':>6} {'iters':>5} {'active':>6} {'gap med':>9} {'gap p90':>9} {'gap max':>9}")
    for name, r in res.items():
        print(f"{name:<10} {r['median_ms']:7.2f} {r['p90_ms']:7.2f} {r['max_ms']:7.2f} {r['build_s']:12.2f} "
              f"{r['calls']:5d} {r['accepted']:8d} {r['agree']:6d} {r['iters_median']:5.0f} "
              f"{r['active_median']:6.0f} {r['gap_median']:9.1e} {r['gap_p90']:9.1e} {r['gap_max']:9.1e}")
    print("gap = (J - J_ipopt) / |J_ipopt| (J of eq. 3 on the rolled-out trajectory); '=ipopt': same accept/reject "
          "decision as the converged IPOPT reference; active: slots within 1 mm of the 0.65 m clearance")


if __name__ == "__main__":
    main()

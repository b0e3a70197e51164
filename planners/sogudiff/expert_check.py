"""Check that the "default" expert budget keeps the style effects of the "paper" budget, and time it.

Usage::

    python -m planners.sogudiff.expert_check check  [--n-scenes 20] [--out DIR]
    python -m planners.sogudiff.expert_check timing [--n-scenes 50] [--budget default]

Scenes come from the ``geometric`` style suite (``envs.scenarios.get_scene`` if
the registry exists, else ``envs.scenarios.geometric.generate``), taken evenly over
its 500 indices, converted to the robot's ego frame; if neither is importable a
set of 20 hand-made head-on / crossing / group / overtaking scenes is used.

Open-loop style metrics on the best mode (plan = the 32 plan steps; window = the
plan plus the 23-step constant-velocity tail of the cost, pedestrians at constant
velocity):

* ``prox``: mean over the plan steps of the minimum centre distance to a pedestrian [m];
* ``pass``: for oncoming pedestrians (moving, heading within 30 deg of -x), the sign of
  the robot's lateral offset sigma = rel . l_j at the closest approach in the window
  (+1 = the robot passes on the pedestrian's left, the right-hand convention), averaged
  over those pedestrians; scenes without one are skipped;
* ``yield``: minimum time to contact (R_c = 0.5 m) over the plan steps and pedestrians,
  capped at 5 s [s];
* ``group``: split rate - the fraction of window steps at which the robot is between the
  members of a group pair (pairs with sep0 < 3.66 m and |dv| <= 0.67 m/s): its unclipped
  projection u onto the segment p_i -> p_j lies in [0, 1] and its distance to the segment
  is < 1.22 m (the GSR test of facts 7.2, open loop); scenes without a pair are skipped.
  Deference (s_group = +1) lowers it, so its effect is negative.

The effect of an axis is ``mean over scenes of metric(s_axis = +1) - metric(s_axis = -1)``
(other axes 0).  The check passes when, for every axis, the default budget's effect
has the same sign as the paper budget's and at least 70 % of its size.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

from planners.base import STYLE_AXES
from planners.sogudiff import cost as C
from planners.sogudiff.expert import SamplingExpert, warmup

TTC_CAP = 5.0
MIN_RATIO = 0.70


# --------------------------------------------------------------------------------------
# scenes
# --------------------------------------------------------------------------------------
def _load_geometric():
    try:
        from envs.scenarios import get_scene  # the suite registry (when it exists)

        return lambda i: get_scene("geometric", i)
    except ImportError:
        pass
    try:
        from envs.scenarios.geometric import generate

        return generate
    except ImportError:
        return None


def scene_to_ego(scene) -> dict:
    """An ``envs.types.Scene`` (world frame) as the expert's ego-frame inputs.

    The map crop samples the world occupancy at the ego cell centres
    ((col - 25 + 0.5) * 0.2, (row - 25 + 0.5) * 0.2), as ``envs.simulator.local_map`` does.
    """
    x, y, th = scene.robot_start
    c, s = math.cos(th), math.sin(th)
    R = np.array([[c, s], [-s, c]])
    goal = R @ (scene.goal - np.array([x, y]))
    pos = (scene.ped_positions - np.array([x, y])) @ R.T
    vel = scene.ped_velocities @ R.T
    peds = np.concatenate([pos, vel], axis=1) if scene.num_pedestrians else np.zeros((0, 4))
    occ = None
    if scene.occupancy is not None:
        X, Y = C.cell_centres()
        wx = x + c * X - s * Y
        wy = y + s * X + c * Y
        occ = scene.occupancy.is_occupied(np.stack([wx, wy], axis=-1)).astype(np.float32)
    return {"v0": float(scene.robot_speed), "w0": float(scene.robot_omega), "goal": goal, "peds": peds,
            "occ": occ, "category": scene.category, "name": f"{scene.suite}[{scene.index}]",
            "groups": np.asarray(scene.ped_group_ids)}


def hand_made_scenes() -> list:
    """20 ego-frame scenes (v0 = 0.6, goal (6, 0)): head-on, crossing, groups, overtaking."""
    out = []

    def add(cat, peds):
        out.append({"v0": 0.6, "w0": 0.0, "goal": np.array([6.0, 0.0]), "peds": np.asarray(peds, float),
                    "occ": None, "category": cat, "name": f"hand[{len(out)}]", "groups": None})

    for off, d, v in [(0.0, 4.0, 0.8), (0.15, 3.5, 1.1), (-0.15, 5.0, 0.5), (0.3, 4.5, 0.8), (0.0, 3.0, 0.5)]:
        add("passing", [[d, off, -v, 0.0]])
    for cx, side, v in [(2.5, 1, 0.8), (3.5, -1, 1.1), (3.0, 1, 0.5), (4.0, -1, 0.8), (2.5, -1, 1.1)]:
        dy = cx / 0.8 * v
        add("yield", [[cx, side * dy, 0.0, -side * v]])
    for off, sp, v, d in [(0.0, 1.5, 0.0, 2.6), (0.0, 1.8, 0.4, 3.6), (0.9, 1.35, 0.8, 4.2), (-0.9, 2.1, 0.4, 3.0),
                          (0.0, 2.4, 0.0, 2.2)]:
        add("group", [[d, off - sp / 2, -v, 0.0], [d, off + sp / 2, -v, 0.0]])
    for lat, v, d in [(0.0, 0.35, 2.2), (0.3, 0.5, 2.8), (-0.3, 0.0, 2.0), (0.0, 0.6, 3.4), (0.3, 0.35, 4.0)]:
        add("overtaking", [[d, lat, v, 0.0]])
    return out


def sample_scenes(n: int) -> tuple[list, str]:
    """``n`` scenes evenly over the geometric suite (or the hand-made set); returns (scenes, source)."""
    gen = _load_geometric()
    if gen is None:
        scenes = hand_made_scenes()
        return scenes[:n] if n < len(scenes) else scenes, "hand-made (geometric suite not importable)"
    idx = np.unique(np.round(np.linspace(0, 499, n)).astype(int))
    return [scene_to_ego(gen(int(i))) for i in idx], "geometric"


# --------------------------------------------------------------------------------------
# open-loop style metrics
# --------------------------------------------------------------------------------------
def _window_xy(mode) -> np.ndarray:
    states = np.concatenate([mode.traj_full[1:], mode.final_state[None]], axis=0)[None]
    px, py, _, _, times = C._window(states, C.K_TAIL, C.DT)
    return np.stack([px[0], py[0]], axis=1), times


def style_metrics(mode, peds: np.ndarray) -> dict:
    """The four open-loop metrics of the module docstring for one mode (NaN where not applicable)."""
    out = {a: math.nan for a in STYLE_AXES}
    if peds.shape[0] == 0:
        return out
    xy, times = _window_xy(mode)
    H = C.HORIZON
    pj = peds[None, :, :2] + peds[None, :, 2:] * times[:, None, None]  # [T, M, 2]
    rel = xy[:, None, :] - pj
    d = np.linalg.norm(rel, axis=2)
    out["prox"] = float(d[:H].min(axis=1).mean())
    speed = np.linalg.norm(peds[:, 2:], axis=1)
    h = np.where(speed[:, None] > 1e-9, peds[:, 2:] / np.maximum(speed[:, None], 1e-9), 0.0)
    oncoming = (speed > C.V_MIN) & (h[:, 0] <= -math.cos(math.radians(30.0)))
    if oncoming.any():
        signs = []
        for j in np.flatnonzero(oncoming):
            t = int(np.argmin(d[:, j]))
            sigma = rel[t, j, 1] * h[j, 0] - rel[t, j, 0] * h[j, 1]
            signs.append(np.sign(sigma))
        out["pass"] = float(np.mean(signs))
    states = np.concatenate([mode.traj_full[1:], mode.final_state[None]], axis=0)
    vx = states[:, 3] * np.cos(states[:, 2])
    vy = states[:, 3] * np.sin(states[:, 2])
    tau = C.time_to_contact(rel[:H, :, 0], rel[:H, :, 1], vx[:, None] - peds[None, :, 2],
                            vy[:, None] - peds[None, :, 3])
    out["yield"] = float(min(np.min(tau), TTC_CAP))
    pairs = C.group_pairs(peds)
    if len(pairs):
        split = np.zeros(xy.shape[0], dtype=bool)
        for i, j in pairs:
            a, e = pj[:, i], pj[:, j] - pj[:, i]
            q = xy - a
            u = (q * e).sum(1) / np.maximum((e * e).sum(1), 1e-12)
            d_seg = np.linalg.norm(q - np.clip(u, 0, 1)[:, None] * e, axis=1)
            split |= (u >= 0) & (u <= 1) & (d_seg < C.D_PER)
        out["group"] = float(split.mean())
    return out


def axis_styles() -> list:
    """(axis, sign, style) for s_axis = -1 and +1, other axes 0."""
    out = []
    for k, axis in enumerate(STYLE_AXES):
        for sign in (-1.0, 1.0):
            s = np.zeros(4)
            s[k] = sign
            out.append((axis, sign, s))
    return out


def run_budget(budget: str, scenes: list, seed: int = 0) -> tuple[dict, list]:
    """metric[axis][sign] -> list over scenes (NaN kept), and the per-(scene, style) plan times."""
    expert = SamplingExpert(budget, seed=seed)
    styles = axis_styles()
    metrics = {a: {-1.0: [], 1.0: []} for a in STYLE_AXES}
    times = []
    for k, sc in enumerate(scenes):
        res = expert.plan_styles(sc["v0"], sc["w0"], sc["goal"], sc["peds"], sc["occ"], [s for _, _, s in styles],
                                 rng_seed=k)
        for (axis, sign, _), r in zip(styles, res):
            metrics[axis][sign].append(style_metrics(r.best_mode, sc["peds"])[axis])
            times.append(r.timings["style_total"] + r.timings["scene_total"] / len(styles))
    return metrics, times


def effect(metrics: dict, axis: str) -> tuple[float, int]:
    hi = np.asarray(metrics[axis][1.0])
    lo = np.asarray(metrics[axis][-1.0])
    ok = np.isfinite(hi) & np.isfinite(lo)
    if not ok.any():
        return math.nan, 0
    return float(np.mean(hi[ok] - lo[ok])), int(ok.sum())


def _cache_key(scenes, seed) -> str:
    return f"{seed}:" + ",".join(sc["name"] for sc in scenes)


def check(n_scenes: int, out_dir, seed: int = 0, paper_cache=None, budget: str = "default") -> bool:
    """Run both budgets on the sample and print the style-effect table; True when every axis passes.

    ``paper_cache`` (a JSON file) stores the paper-budget metrics of this exact sample and
    seed and reuses them on the next call (the paper budget takes minutes).
    """
    scenes, source = sample_scenes(n_scenes)
    print(f"scenes: {len(scenes)} from {source}; styles: s_axis = -1 / +1 per axis; seed {seed}")
    warm = warmup()
    print(f"numba warm-up (compile or cache load): {warm:.2f} s")
    rows = []
    results = {}
    key = _cache_key(scenes, seed)
    cached = None
    if paper_cache is not None and Path(paper_cache).exists():
        blob = json.loads(Path(paper_cache).read_text())
        if blob.get("key") == key:
            cached = ({a: {float(k): v for k, v in d.items()} for a, d in blob["metrics"].items()}, blob["times"])
    for name in ("paper", budget):
        if name == "paper" and cached is not None:
            results["paper"] = cached
            print(f"paper: reused {paper_cache}, median {np.median(cached[1]) * 1e3:.1f} ms per (scene, style)")
            continue
        t = time.perf_counter()
        metrics, times = run_budget(name, scenes, seed)
        results[name] = (metrics, times)
        print(f"{name}: {time.perf_counter() - t:.1f} s total, median {np.median(times) * 1e3:.1f} ms per "
              f"(scene, style; pool shared over the 8 styles)")
        if name == "paper" and paper_cache is not None:
            Path(paper_cache).parent.mkdir(parents=True, exist_ok=True)
            Path(paper_cache).write_text(json.dumps({"key": key, "metrics": metrics, "times": times}))
    if budget != "default":
        results["default"] = results[budget]
    ok_all = True
    lines = ["| axis | metric | n | paper: s=-1 | paper: s=+1 | paper effect | default: s=-1 | default: s=+1 | "
             "default effect | ratio | ok |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    names = {"prox": "mean min clearance [m]", "pass": "passing side sign", "yield": "min TTC [s] (cap 5)",
             "group": "group split rate"}
    for axis in STYLE_AXES:
        mp, md = results["paper"][0], results["default"][0]
        ep, n = effect(mp, axis)
        ed, _ = effect(md, axis)
        ratio = ed / ep if ep and np.isfinite(ep) and ep != 0 else math.nan
        ok = bool(np.isfinite(ratio) and ratio >= MIN_RATIO)
        ok_all &= ok
        mean = lambda m, s: float(np.nanmean(m[axis][s])) if np.isfinite(m[axis][s]).any() else math.nan  # noqa
        row = {"axis": axis, "metric": names[axis], "n": n, "paper_lo": mean(mp, -1.0), "paper_hi": mean(mp, 1.0),
               "paper_effect": ep, "default_lo": mean(md, -1.0), "default_hi": mean(md, 1.0),
               "default_effect": ed, "ratio": ratio, "ok": ok}
        rows.append(row)
        lines.append(f"| {axis} | {names[axis]} | {n} | {row['paper_lo']:.3f} | {row['paper_hi']:.3f} | {ep:+.3f} | "
                     f"{row['default_lo']:.3f} | {row['default_hi']:.3f} | {ed:+.3f} | {ratio:.2f} | "
                     f"{'yes' if ok else 'NO'} |")
    table = "\n".join(lines)
    print(table)
    print("PASS" if ok_all else "FAIL", f"(every axis: same sign and >= {MIN_RATIO:.0%} of the paper effect)")
    if out_dir is not None:
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        (out / "expert_check.md").write_text(f"scenes: {len(scenes)} from {source}\n\n{table}\n")
        summary = {"rows": rows, "source": source, "n_scenes": len(scenes),
                   "median_ms": {b: float(np.median(results[b][1]) * 1e3) for b in results}}
        (out / "expert_check.json").write_text(json.dumps(summary, indent=2))
        print(f"wrote {out / 'expert_check.md'} and {out / 'expert_check.json'}")
    return ok_all


def timing(n_scenes: int, budget: str, seed: int = 0) -> dict:
    """Median / p90 seconds of ``plan`` per (scene, style) with single plan() calls (no sharing across styles)."""
    scenes, source = sample_scenes(n_scenes)
    warm = warmup()
    expert = SamplingExpert(budget, seed=seed)
    styles = [np.zeros(4)] + [s for _, _, s in axis_styles()]
    times, per_m = [], {}
    for k, sc in enumerate(scenes):
        style = styles[k % len(styles)]
        t = time.perf_counter()
        expert.plan(sc["v0"], sc["w0"], sc["goal"], sc["peds"], sc["occ"], style, rng_seed=k)
        dt = time.perf_counter() - t
        times.append(dt)
        per_m.setdefault(sc["peds"].shape[0], []).append(dt)
    # worst case: 10 pedestrians around the robot
    rng = np.random.default_rng(seed)
    t10 = []
    for k in range(10):
        peds = np.c_[rng.uniform(1.0, 5.0, (10, 1)), rng.uniform(-3, 3, (10, 1)), rng.normal(0, 0.7, (10, 2))]
        t = time.perf_counter()
        expert.plan(0.6, 0.0, [6.0, 0.0], peds, None, styles[k % len(styles)], rng_seed=k)
        t10.append(time.perf_counter() - t)
    summary = {"budget": budget, "source": source, "n": len(times), "warmup_s": warm,
               "median_ms": float(np.median(times) * 1e3), "p90_ms": float(np.percentile(times, 90) * 1e3),
               "max_ms": float(np.max(times) * 1e3),
               "median_ms_by_num_peds": {int(m): float(np.median(v) * 1e3) for m, v in sorted(per_m.items())},
               "median_ms_10_peds": float(np.median(t10) * 1e3)}
    print(json.dumps(summary, indent=2))
    return summary


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    pc = sub.add_parser("check", help="paper vs default style effects")
    pc.add_argument("--n-scenes", type=int, default=20)
    pc.add_argument("--out", default=None, help="directory for expert_check.md / .json (optional)")
    pc.add_argument("--seed", type=int, default=0)
    pc.add_argument("--paper-cache", default=None, help="JSON file to store / reuse the paper-budget metrics")
    pc.add_argument("--budget", default="default", help="the budget compared with 'paper'")
    pt = sub.add_parser("timing", help="per-(scene, style) plan time")
    pt.add_argument("--n-scenes", type=int, default=50)
    pt.add_argument("--budget", default="default")
    pt.add_argument("--seed", type=int, default=0)
    a = p.parse_args(argv)
    if a.n_scenes < 1:
        raise ValueError(f"--n-scenes = {a.n_scenes}; must be >= 1")
    if a.cmd == "check":
        return 0 if check(a.n_scenes, a.out, a.seed, a.paper_cache, a.budget) else 1
    timing(a.n_scenes, a.budget, a.seed)
    return 0


if __name__ == "__main__":
    sys.exit(main())

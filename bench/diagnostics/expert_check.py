"""Check that the "default" expert budget keeps the style effects of the "paper" budget, and time it.

Usage::

    python -m bench.diagnostics.expert_check check  [--n-scenes 20] [--out DIR]
    python -m bench.diagnostics.expert_check timing [--n-scenes 50] [--budget default]

Scenes come from the ``geometric`` style suite (``envs.scenarios.get_scene`` if
the registry exists, else ``envs.scenarios.geometric.generate``), converted to the
robot's ego frame.  ``check`` takes, per axis, ``--n-scenes`` scenes evenly from the
category that probes it (prox: all 500; pass: ``passing``; yield: ``yield``; group:
``group``) and plans each with s_axis = -1 and +1 (other axes 0); ``timing`` takes
scenes evenly over all 500.  If the suite is not importable, 20 hand-made head-on /
crossing / group / overtaking scenes are used instead.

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
* ``group``: group-zone intrusion - g_group evaluated at s_group = +1 (D_grp = 3.66 m):
  mean over the window of max over pairs of 4u(1-u) * clip((3.66 - d_seg) / 3.16, 0, 1),
  pairs with sep0 < 3.66 m and |dv| <= 0.67 m/s; scenes without a pair are skipped.
  Deference (s_group = +1) lowers it, so its effect is negative.  Two more group rows are
  printed for information (not part of the verdict): the split rate (fraction of window
  steps with the robot's unclipped projection u in [0, 1] and d_seg < 1.22 m, the GSR test
  of bench.metrics, open loop) and the minimum distance to a group segment over the window.

The effect of an axis is ``mean over scenes of metric(s_axis = +1) - metric(s_axis = -1)``
(other axes 0).  The check passes when, for every axis, the default budget's effect
has the same sign as the paper budget's and at least 70 % of its size, i.e.
``effect_default / effect_paper >= 0.7``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

from planners.base import STYLE_AXES
from planners.sogudiff.expert import cost as C
from planners.sogudiff.expert import fields
from planners.sogudiff.expert.sampling import SamplingExpert, warmup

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
        X, Y = fields.cell_centres()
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


#: scenes used for each axis: the geometric category that probes it (None = all categories)
AXIS_CATEGORY = {"prox": None, "pass": "passing", "yield": "yield", "group": "group"}


def _evenly(items: list, n: int) -> list:
    if n >= len(items):
        return list(items)
    idx = np.unique(np.round(np.linspace(0, len(items) - 1, n)).astype(int))
    return [items[i] for i in idx]


def sample_scenes(n: int) -> tuple[list, str]:
    """``n`` scenes evenly over the geometric suite (or the hand-made set); returns (scenes, source)."""
    gen = _load_geometric()
    if gen is None:
        return _evenly(hand_made_scenes(), n), "hand-made (geometric suite not importable)"
    idx = np.unique(np.round(np.linspace(0, 499, n)).astype(int))
    return [scene_to_ego(gen(int(i))) for i in idx], "geometric"


def sample_axis_scenes(n: int) -> tuple[dict, str]:
    """Per axis, ``n`` scenes taken evenly from the category that probes it (``AXIS_CATEGORY``)."""
    gen = _load_geometric()
    if gen is None:
        pool, source = hand_made_scenes(), "hand-made (geometric suite not importable)"
    else:
        pool, source = [scene_to_ego(gen(i)) for i in range(500)], "geometric"
    sets = {}
    for axis, cat in AXIS_CATEGORY.items():
        items = [sc for sc in pool if cat is None or sc["category"] == cat]
        sets[axis] = _evenly(items, n)
    return sets, source


# --------------------------------------------------------------------------------------
# open-loop style metrics
# --------------------------------------------------------------------------------------
#: metric per axis: (key, label, expected sign of the effect of raising the axis)
PRIMARY = {"prox": ("prox", "mean min clearance [m]"), "pass": ("pass", "passing side sign"),
           "yield": ("yield", "min TTC [s] (cap 5)"), "group": ("group", "group-zone intrusion")}
INFO = {"group": [("group_split", "group split rate (info)"), ("group_dist", "min dist. to group segment [m] (info)")]}


def style_metrics(plan: np.ndarray, peds: np.ndarray) -> dict:
    """Open-loop metrics of one plan ``[33, 5]`` (x0 and the states at steps 1..32); NaN where not applicable.

    See the module docstring; keys prox, pass, yield, group, group_split, group_dist.
    """
    keys = ("prox", "pass", "yield", "group", "group_split", "group_dist")
    out = {k: math.nan for k in keys}
    if peds.shape[0] == 0:
        return out
    states = np.asarray(plan)[1:][None]
    px, py, _, _, times = C.social_window(states, C.K_TAIL, C.DT)
    xy = np.stack([px[0], py[0]], axis=1)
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
    st = states[0]
    vx = st[:, 3] * np.cos(st[:, 2])
    vy = st[:, 3] * np.sin(st[:, 2])
    tau = C.time_to_contact(rel[:H, :, 0], rel[:H, :, 1], vx[:, None] - peds[None, :, 2],
                            vy[:, None] - peds[None, :, 3])
    out["yield"] = float(min(np.min(tau), TTC_CAP))
    pairs = C.group_pairs(peds)
    if len(pairs):
        out["group"] = float(C.social_terms(states, peds, [0, 0, 0, 1])["group"][0])
        split = np.zeros(xy.shape[0], dtype=bool)
        best = math.inf
        for i, j in pairs:
            a, e = pj[:, i], pj[:, j] - pj[:, i]
            q = xy - a
            u = (q * e).sum(1) / np.maximum((e * e).sum(1), 1e-12)
            d_seg = np.linalg.norm(q - np.clip(u, 0, 1)[:, None] * e, axis=1)
            split |= (u >= 0) & (u <= 1) & (d_seg < C.D_PER)
            best = min(best, float(d_seg.min()))
        out["group_split"] = float(split.mean())
        out["group_dist"] = best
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


def run_budget(budget, scene_sets: dict, seed: int = 0) -> tuple[dict, list]:
    """Best-mode plans per axis ``[n, 2, 33, 5]`` (x0 + steps 1..32) for s_axis = -1, +1, and the seconds per style.

    The two styles of a scene share its pool (``plan_styles``); a style's time is its own
    work plus half of the scene's shared work.
    """
    expert = SamplingExpert(budget, seed=seed)
    styles = axis_styles()
    plans, times = {}, []
    for a, axis in enumerate(STYLE_AXES):
        pair = [s for ax, _, s in styles if ax == axis]
        scenes = scene_sets[axis]
        out = np.zeros((len(scenes), 2, C.HORIZON + 1, 5))
        for k, sc in enumerate(scenes):
            res = expert.plan_styles(sc["v0"], sc["w0"], sc["goal"], sc["peds"], sc["occ"], pair,
                                     rng_seed=1000 * a + k)
            for q, r in enumerate(res):
                m = r.best_mode
                out[k, q] = np.concatenate([m.traj_full, m.final_state[None]], axis=0)
                times.append(r.timings["style_total"] + r.timings["scene_total"] / len(pair))
        plans[axis] = out
    return plans, times


def metrics_of(plans: dict, scene_sets: dict) -> dict:
    """metric key -> {sign: [value per scene]}, each axis's metrics on that axis's scenes and styles."""
    out = {}
    for axis in STYLE_AXES:
        for key, _ in [PRIMARY[axis]] + INFO.get(axis, []):
            out[key] = {sign: [style_metrics(plans[axis][k, q], sc["peds"])[key]
                               for k, sc in enumerate(scene_sets[axis])] for q, sign in enumerate((-1.0, 1.0))}
    return out


def effect(metrics: dict, key: str) -> tuple[float, int]:
    hi = np.asarray(metrics[key][1.0])
    lo = np.asarray(metrics[key][-1.0])
    ok = np.isfinite(hi) & np.isfinite(lo)
    if not ok.any():
        return math.nan, 0
    return float(np.mean(hi[ok] - lo[ok])), int(ok.sum())


def _cache_key(scene_sets: dict, seed) -> str:
    return f"{seed}:" + ";".join(f"{a}=" + ",".join(sc["name"] for sc in scene_sets[a]) for a in STYLE_AXES)


def check(n_scenes: int, out_dir, seed: int = 0, paper_cache=None, budget="default") -> bool:
    """Run the paper budget and ``budget`` on the sample and print the style-effect table.

    ``n_scenes`` scenes per axis (``sample_axis_scenes``).  Returns True when every
    axis passes (same sign, >= 70 % of the paper effect).  ``paper_cache`` (a .npz
    file) stores the paper-budget plans of this exact sample and seed and reuses them
    on the next call (the paper budget takes minutes).
    """
    scene_sets, source = sample_axis_scenes(n_scenes)
    sizes = {a: len(v) for a, v in scene_sets.items()}
    print(f"scenes from {source} per axis {sizes} (categories {AXIS_CATEGORY}); styles s_axis = -1 / +1; "
          f"seed {seed}")
    warm = warmup()
    print(f"numba warm-up (compile or cache load): {warm:.2f} s")
    key = _cache_key(scene_sets, seed)
    plans = {}
    if paper_cache is not None and Path(paper_cache).exists():
        with np.load(paper_cache, allow_pickle=False) as z:
            if str(z["key"]) == key:
                plans["paper"] = ({a: z[f"plans_{a}"] for a in STYLE_AXES}, list(z["times"]))
                print(f"paper: reused {paper_cache}, median {np.median(z['times']) * 1e3:.1f} ms per (scene, style)")
    label = budget if isinstance(budget, str) else "candidate"
    for name, b in (("paper", "paper"), (label, budget)):
        if name in plans:
            continue
        t = time.perf_counter()
        plans[name] = run_budget(b, scene_sets, seed)
        print(f"{name}: {time.perf_counter() - t:.1f} s total, median {np.median(plans[name][1]) * 1e3:.1f} ms per "
              f"(scene, style; pool shared by the 2 styles of a scene)")
        if name == "paper" and paper_cache is not None:
            Path(paper_cache).parent.mkdir(parents=True, exist_ok=True)
            np.savez_compressed(paper_cache, key=key, times=np.asarray(plans["paper"][1]),
                                **{f"plans_{a}": plans["paper"][0][a] for a in STYLE_AXES})
    mp = metrics_of(plans["paper"][0], scene_sets)
    md = metrics_of(plans[label][0], scene_sets)
    ok_all = True
    rows = []
    lines = [f"| axis | metric | n | paper: s=-1 | paper: s=+1 | paper effect | {label}: s=-1 | {label}: s=+1 | "
             f"{label} effect | ratio | ok |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for axis in STYLE_AXES:
        for key_, name in [PRIMARY[axis]] + INFO.get(axis, []):
            primary = key_ == PRIMARY[axis][0]
            ep, n = effect(mp, key_)
            ed, _ = effect(md, key_)
            ratio = ed / ep if np.isfinite(ep) and ep != 0 else math.nan
            ok = bool(np.isfinite(ratio) and ratio >= MIN_RATIO)
            if primary:
                ok_all &= ok

            def mean(m, sgn):
                v = np.asarray(m[key_][sgn], dtype=float)
                return float(np.nanmean(v)) if np.isfinite(v).any() else math.nan

            row = {"axis": axis, "metric": name, "n": n, "paper_lo": mean(mp, -1.0), "paper_hi": mean(mp, 1.0),
                   "paper_effect": ep, "budget_lo": mean(md, -1.0), "budget_hi": mean(md, 1.0),
                   "budget_effect": ed, "ratio": ratio, "ok": ok, "primary": primary}
            rows.append(row)
            verdict = ("yes" if ok else "NO") if primary else "-"
            lines.append(f"| {axis} | {name} | {n} | {row['paper_lo']:.3f} | {row['paper_hi']:.3f} | {ep:+.3f} | "
                         f"{row['budget_lo']:.3f} | {row['budget_hi']:.3f} | {ed:+.3f} | {ratio:.2f} | {verdict} |")
    table = "\n".join(lines)
    print(table)
    print("PASS" if ok_all else "FAIL", f"(every primary metric: same sign and >= {MIN_RATIO:.0%} of the paper effect)")
    if out_dir is not None:
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        med = {n: float(np.median(plans[n][1]) * 1e3) for n in plans}
        (out / "expert_check.md").write_text(f"scenes per axis: {sizes} from {source}; seed {seed}\n"
                                             f"median ms per (scene, style): {med}\n\n{table}\n")
        summary = {"rows": rows, "source": source, "n_scenes": sizes, "median_ms": med, "pass": ok_all}
        (out / "expert_check.json").write_text(json.dumps(summary, indent=2))
        print(f"wrote {out / 'expert_check.md'} and {out / 'expert_check.json'}")
    return ok_all


def timing(n_scenes: int, budget: str, seed: int = 0) -> dict:
    """Median / p90 wall ms (and median process CPU ms) of single ``plan`` calls per (scene, style), no sharing."""
    scenes, source = sample_scenes(n_scenes)
    warm = warmup()
    expert = SamplingExpert(budget, seed=seed)
    styles = [np.zeros(4)] + [s for _, _, s in axis_styles()]
    times, cpu, per_m = [], [], {}
    for k, sc in enumerate(scenes):
        style = styles[k % len(styles)]
        t, c = time.perf_counter(), time.process_time()
        expert.plan(sc["v0"], sc["w0"], sc["goal"], sc["peds"], sc["occ"], style, rng_seed=k)
        dt = time.perf_counter() - t
        cpu.append(time.process_time() - c)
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
               "max_ms": float(np.max(times) * 1e3), "median_cpu_ms": float(np.median(cpu) * 1e3),
               "load_average_1min": os.getloadavg()[0] if hasattr(os, "getloadavg") else None,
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
    pc.add_argument("--paper-cache", default=None, help=".npz file to store / reuse the paper-budget plans")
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

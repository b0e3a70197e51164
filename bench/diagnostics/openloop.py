"""Open-loop style check of a checkpoint: guided samples on ``geometric`` scenes, no projection.

    python -m bench.diagnostics.openloop [--checkpoint NAME|PATH] [--scenes 100] [--samples 5] [--steps 20]

For every scene of ``geometric_100`` (robot-centric conditioning at t = 0, as the
planner builds it) it draws N guided candidates per style and measures, in the
ego frame with pedestrians at constant velocity (t = k * 0.05 s):

* ``clearance``: the minimum robot-pedestrian centre distance over the plan,
  averaged over candidates (prox should raise it);
* ``pass side``: on ``passing`` scenes, the sign of ``(p - q) . l`` at the closest
  approach to the nearest oncoming pedestrian (``l`` its left normal; +1 = the
  right-hand convention, as PSB), averaged over candidates; "flip" is the share of
  scenes whose mean sign is > 0 at pass +1 and < 0 at pass -1;
* ``progress``: the forward distance covered in 1.55 s on ``yield`` scenes
  (yield +1 should slow down before crossers);
* ``group gap``: on ``group`` scenes, the minimum distance to the segment between
  the two members of a group pair (group +1 should raise it).

It also times one guided sample (B = 1) of the checkpoint.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from planners.base import STYLE_AXES
from planners.sogudiff.conditioning import PLAN_DT as DT

STYLES = {"neutral": (0, 0, 0, 0)}
for _i, _a in enumerate(STYLE_AXES):
    for _v in (-1, 1):
        _s = [0, 0, 0, 0]
        _s[_i] = _v
        STYLES[f"{_a}{_v:+d}"] = tuple(_s)


def conditioning(scenes):
    from planners.sogudiff.conditioning import ego_conditioning

    rows = [ego_conditioning(s) for s in scenes]
    return {
        "start": np.stack([r[0] for r in rows]), "goal": np.stack([r[1] for r in rows]),
        "obstacles": np.stack([r[2] for r in rows]), "obstacle_mask": np.stack([r[3] for r in rows]),
        "map": np.stack([r[4] for r in rows]).astype(np.float32), "has_map": np.array([r[5] for r in rows]),
    }


def _ped_tracks(obst: np.ndarray, mask: np.ndarray, T: int) -> np.ndarray:
    t = np.arange(T)[:, None, None] * DT
    peds = obst[mask]
    return peds[None, :, :2] + t * peds[None, :, 2:]  # [T, M, 2]


#: which pedestrian a passing side is taken against: the nearest one walking towards the robot (ego vx < -0.05)
#: or the nearest one ahead walking its way (x > 0, vx > 0.05: an overtaking)
ENCOUNTERS = ("oncoming", "ahead")


def passing_side(traj: np.ndarray, obst: np.ndarray, mask: np.ndarray, encounter: str = "oncoming"):
    """Mean passing side of candidates ``traj [N, T, 2]`` (ego frame) against the encounter's pedestrian:
    the sign of ``(p - q) . l`` at each candidate's closest approach, ``l`` the pedestrian's left normal
    (+1 = the right-hand convention of PSB, for head-on and overtaking alike); None without such a pedestrian."""
    if encounter not in ENCOUNTERS:
        raise ValueError(f"encounter = {encounter!r}; allowed: {list(ENCOUNTERS)}")
    peds = obst[mask]
    vel = peds[:, 2:]
    pick = vel[:, 0] < -0.05 if encounter == "oncoming" else (vel[:, 0] > 0.05) & (peds[:, 0] > 0.0)
    idx = np.flatnonzero(pick)
    if not idx.size:
        return None
    j = idx[np.argmin(np.linalg.norm(peds[idx, :2], axis=1))]
    N, T, _ = traj.shape
    q = _ped_tracks(obst, mask, T)[:, j]  # [T, 2]
    k = np.argmin(np.linalg.norm(traj - q[None], axis=-1), axis=1)
    rel = traj[np.arange(N), k] - q[k]
    h = vel[j] / np.linalg.norm(vel[j])
    return float(np.mean(np.sign(rel @ np.array([-h[1], h[0]]))))


def scene_measures(traj: np.ndarray, obst: np.ndarray, mask: np.ndarray, category: str, group_ids) -> dict:
    """Per-scene open-loop measures of candidates ``traj [N, T, 2]`` (ego frame)."""
    N, T, _ = traj.shape
    out = {}
    if mask.any():
        q = _ped_tracks(obst, mask, T)
        d = np.linalg.norm(traj[:, :, None, :] - q[None], axis=-1)  # [N, T, M]
        out["clearance"] = float(d.min(axis=(1, 2)).mean())
        if category == "passing":
            side = passing_side(traj, obst, mask, "oncoming")
            if side is not None:
                out["pass_side"] = side
        if category == "group":
            ids = np.asarray(group_ids)[mask]
            pairs = [(a, b) for a in range(len(ids)) for b in range(a + 1, len(ids))
                     if ids[a] >= 0 and ids[a] == ids[b]]
            if pairs:
                gaps = []
                for a, b in pairs:
                    qa, qb = q[:, a], q[:, b]
                    ab = qb - qa
                    u = np.clip(np.einsum("ntk,tk->nt", traj - qa[None], ab) / np.maximum(
                        np.einsum("tk,tk->t", ab, ab), 1e-9), 0, 1)
                    seg = qa[None] + u[..., None] * ab[None]
                    gaps.append(np.linalg.norm(traj - seg, axis=-1).min(axis=1))
                out["group_gap"] = float(np.min(gaps, axis=0).mean())
    if category == "yield":
        out["progress"] = float(traj[:, -1, 0].mean())
    return out


def run(checkpoint=None, n_scenes: int = 100, num_samples: int = 5, ddim_steps: int = 20, seed: int = 0) -> dict:
    from envs.scenarios import get_scene
    from planners.sogudiff.planner import resolve_checkpoint
    from planners.sogudiff.runtime.sampler import GuidedSampler

    path = str(resolve_checkpoint(checkpoint))
    sampler = GuidedSampler(path, num_samples=num_samples, ddim_steps=ddim_steps)
    scenes = [get_scene("geometric_100", i) for i in range(n_scenes)]
    cond = conditioning(scenes)
    per_style = {}
    for name, style in STYLES.items():
        st = np.repeat(np.asarray(style, dtype=np.float32)[None], len(scenes), axis=0)
        traj = np.asarray(sampler.sample(cond, st, seed=seed))  # [B, N, 32, 2]
        rows = []
        for b, sc in enumerate(scenes):
            from envs.simulator import CrowdSim, SimConfig

            gids = CrowdSim(sc, SimConfig()).observation().pedestrian_group_ids
            rows.append(scene_measures(traj[b], cond["obstacles"][b], cond["obstacle_mask"][b], sc.category, gids))
        per_style[name] = rows
    one = {k: v[:1] for k, v in cond.items()}
    sampler.sample(one, np.zeros((1, 4), np.float32), seed=1)  # warm-up
    times = []
    for i in range(30):
        t0 = time.perf_counter()
        sampler.sample(one, np.zeros((1, 4), np.float32), seed=i)
        times.append(time.perf_counter() - t0)
    return {"per_style": per_style, "latency_ms": 1e3 * float(np.median(times)),
            "latency_p90_ms": 1e3 * float(np.quantile(times, 0.9)), "checkpoint": path}


def mean_measure(rows, key):
    """The mean of measure ``key`` over the scenes that have it (NaN when none has)."""
    vals = [r[key] for r in rows if key in r]
    return float(np.mean(vals)) if vals else float("nan")


def table(result: dict) -> str:
    ps = result["per_style"]
    lines = ["| style | clearance (m) | pass side | progress on yield scenes (m) | group gap (m) |",
             "|---|---|---|---|---|"]
    for name, rows in ps.items():
        lines.append(f"| {name} | {mean_measure(rows, 'clearance'):.3f} | {mean_measure(rows, 'pass_side'):+.3f} | "
                     f"{mean_measure(rows, 'progress'):.3f} | {mean_measure(rows, 'group_gap'):.3f} |")
    plus, minus = ps["pass+1"], ps["pass-1"]
    flips = [(p["pass_side"] > 0) and (m["pass_side"] < 0) for p, m in zip(plus, minus)
             if "pass_side" in p and "pass_side" in m]
    lines.append("")
    lines.append(f"pass +1 vs -1 flips the planned passing side in {sum(flips)}/{len(flips)} head-on scenes; "
                 f"one guided sample (N=5, 20 DDIM steps, 6 variants, B=1): median "
                 f"{result['latency_ms']:.1f} ms, p90 {result['latency_p90_ms']:.1f} ms")
    return "\n".join(lines)


def scene_arguments(p: argparse.ArgumentParser) -> None:
    """The options every open-loop check takes: checkpoint, number of geometric_100 scenes, candidates, seed."""
    p.add_argument("--checkpoint", default=None, help="a shipped checkpoint name or a path (default: the default)")
    p.add_argument("--scenes", type=int, default=100, help="the first K geometric_100 scenes")
    p.add_argument("--samples", type=int, default=5, help="candidates N per scene")
    p.add_argument("--seed", type=int, default=0)


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    scene_arguments(p)
    p.add_argument("--steps", type=int, default=20)
    p.add_argument("--out", default=None, help="also write the table to this Markdown file")
    args = p.parse_args(argv)
    res = run(args.checkpoint, args.scenes, args.samples, args.steps, args.seed)
    text = table(res)
    print(text)
    if args.out:
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        Path(args.out).write_text(text + "\n")


if __name__ == "__main__":
    main()

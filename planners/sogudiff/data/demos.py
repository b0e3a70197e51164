"""Demonstration generator: style-labelled expert trajectories from the ``training`` suite.

A Hydra app; each job writes one shard, so a sweep over shards runs in parallel
locally (joblib) or on a cluster (submitit)::

    python -m planners.sogudiff.data.demos -m shard='range(0,48)' hydra/launcher=joblib   # ~100k single-axis demos
    python -m planners.sogudiff.data.demos arm=joint out_dir=data/demos/joint shard=0     # the joint-label ablation arm
    python -m bench.diagnostics.demos_card data/demos/single_axis                  # manifest + data-set card
    python -m planners.sogudiff.data.demos -m shard='range(0,32)' source=training_encounters axes=[pass] \
        out_dir=data/demos/pass_encounters hydra/launcher=joblib                      # the pass-axis supplement
    python -m planners.sogudiff.data.demos -m shard='range(0,12)' source=crossing_encounters axes=[yield] \
        out_dir=data/demos/yield_encounters hydra/launcher=joblib                     # the yield-axis supplement

Per scene (paper Sec. IV-D): the neutral style plus
``styles_per_scene - 1`` further styles.  Arm ``single_axis``: one axis drawn
uniformly from ``axes`` (default all four), its value U(-1, 1), the others 0 (the
released model's labels).  Scenes come from the ``training`` stream, or from
``source=training_encounters`` (:mod:`envs.scenarios.encounters`, head-on and
overtaking encounters whose passing side is open) for the pass-axis supplement, or
``source=crossing_encounters`` / ``group_encounters``
(:mod:`envs.scenarios.style_encounters`: crossers or a group on the robot's way) for
the yield- and group-axis supplements.  Arm
``joint``: all four axes U(-1, 1), or a random corner (+-1)^4 with probability
``corner_prob``.  The :class:`~planners.sogudiff.expert.sampling.SamplingExpert` returns
several distinct low-cost modes per (scene, style); each mode is one
demonstration.  A scene whose best answer is the braking sequence is stored
with ``stopping = True``.

Shard file ``shard_XXXXX.npz`` (fields documented in
:mod:`planners.sogudiff.data.dataset`): ``traj_xy [K,32,2]``, ``start [K,2]``,
``goal [K,2]``, ``obstacles [K,10,4]``, ``obstacle_mask [K,10]``,
``scene_map_index [K]``, ``maps [S,50,50]``, ``has_map [K]``, ``style [K,4]``,
``arm [K]``, ``cost [K]``, ``stopping [K]``, ``scene_id [K]``, ``mode [K]``,
written atomically with a ``shard_XXXXX.json`` sidecar (counts and timing).
A finished shard is skipped on rerun (resumable shard by shard).  The output
directory's ``generator.json`` pins the generator version and config; a job
with a different config is refused.
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
import time
from pathlib import Path
from typing import Sequence

import numpy as np
from omegaconf import DictConfig, OmegaConf

from planners.apps import run_app
from planners.base import STYLE_AXES as AXES
from planners.sogudiff.conditioning import ARMS, ego_conditioning

GENERATOR_VERSION = 1
ARM_CHOICES = ("single_axis", "joint")
SOURCE_CHOICES = ("training", "training_encounters", "crossing_encounters", "group_encounters")


def check_axes(axes) -> tuple[int, ...]:
    """Indices of the style axes ``axes`` (names from :data:`AXES`, no repeats, at least one)."""
    names = list(axes)
    bad = [a for a in names if a not in AXES]
    if bad or not names or len(set(names)) != len(names):
        raise ValueError(f"axes = {names!r}; allowed: a non-empty list without repeats from {list(AXES)}")
    return tuple(AXES.index(a) for a in names)


def draw_styles(rng: np.random.Generator, arm: str, n: int, corner_prob: float = 0.2,
                axes: Sequence[str] = AXES) -> list[tuple[np.ndarray, int]]:
    """``n`` (style, arm code) pairs for one scene: neutral first, then ``n - 1`` draws of ``arm``
    (arm ``single_axis``: the axis uniform over ``axes``)."""
    if arm not in ARM_CHOICES:
        raise ValueError(f"arm = {arm!r}; allowed: {list(ARM_CHOICES)}")
    axis_ids = check_axes(axes)
    out = [(np.zeros(4), ARMS["neutral"])]
    for _ in range(n - 1):
        s = np.zeros(4)
        if arm == "single_axis":
            s[axis_ids[int(rng.integers(len(axis_ids)))]] = rng.uniform(-1.0, 1.0)
            out.append((s, ARMS["axis"]))
        elif rng.random() < corner_prob:
            out.append((rng.choice([-1.0, 1.0], size=4), ARMS["corner"]))
        else:
            out.append((rng.uniform(-1.0, 1.0, size=4), ARMS["joint"]))
    return out


def generator_config(cfg: DictConfig) -> dict:
    """The keys that define a data set.  ``source`` and ``axes`` appear only when they differ from the
    defaults (``training``, all four axes), so directories made before they existed stay valid."""
    keys = ("arm", "scenes_per_shard", "first_scene", "styles_per_scene", "budget", "seed", "corner_prob")
    c = OmegaConf.to_container(cfg)
    gen = {"version": GENERATOR_VERSION, **{k: c[k] for k in keys}}
    if c.get("source", "training") != "training":
        gen["source"] = c["source"]
    if list(c.get("axes", AXES)) != list(AXES):
        gen["axes"] = list(c["axes"])
    return gen


def check_generator(out_dir: Path, gen: dict) -> None:
    """Write ``generator.json`` on first use; refuse a directory made by a different config.

    Safe when several shard jobs of one sweep start at once: each writes its own temporary file, and
    every job compares its config with the file that won."""
    path = out_dir / "generator.json"
    if not path.exists():
        out_dir.mkdir(parents=True, exist_ok=True)
        tmp = out_dir / f".generator.{os.getpid()}.tmp"
        tmp.write_text(json.dumps(gen, indent=1, sort_keys=True))
        os.replace(tmp, path)
    old = json.loads(path.read_text())
    if old != gen:
        diff = sorted(k for k in set(old) | set(gen) if old.get(k) != gen.get(k))
        raise ValueError(f"{out_dir} holds demonstrations from a different generator config (differs in {diff}: "
                         f"{ {k: old.get(k) for k in diff} } vs { {k: gen.get(k) for k in diff} }); use another "
                         f"out_dir")


def generate_shard(cfg: DictConfig) -> Path:
    """Generate (or skip, when done) the shard ``cfg.shard``."""
    from envs.scenarios import get_scene
    from planners.sogudiff.expert.sampling import SamplingExpert, get_budget

    if cfg.arm not in ARM_CHOICES:
        raise ValueError(f"arm = {cfg.arm!r}; allowed: {list(ARM_CHOICES)}")
    get_budget(cfg.budget)
    source = cfg.get("source", "training")
    if source not in SOURCE_CHOICES:
        raise ValueError(f"source = {source!r}; allowed: {list(SOURCE_CHOICES)}")
    axes = list(cfg.get("axes", AXES))
    check_axes(axes)
    if int(cfg.styles_per_scene) < 1 or int(cfg.scenes_per_shard) < 1 or int(cfg.shard) < 0:
        raise ValueError("styles_per_scene, scenes_per_shard must be >= 1 and shard >= 0")
    out_dir = Path(cfg.out_dir)
    gen = generator_config(cfg)
    check_generator(out_dir, gen)
    shard = int(cfg.shard)
    path = out_dir / f"shard_{shard:05d}.npz"
    side = out_dir / f"shard_{shard:05d}.json"
    if path.exists() and side.exists():
        print(f"[demos] shard {shard} already done: {path}")
        return path
    expert = SamplingExpert(budget=cfg.budget, seed=int(cfg.seed))
    first = int(cfg.first_scene) + shard * int(cfg.scenes_per_shard)
    scene_ids = range(first, first + int(cfg.scenes_per_shard))
    fields = {k: [] for k in ("traj_xy", "start", "goal", "obstacles", "obstacle_mask", "scene_map_index",
                              "has_map", "style", "arm", "cost", "stopping", "scene_id", "mode")}
    maps = []
    t0 = time.perf_counter()
    progress = None
    if bool(cfg.get("progress", True)):
        from tqdm import tqdm

        progress = tqdm(total=len(scene_ids), desc=f"shard {shard}", unit="scene", file=sys.stderr,
                        mininterval=2.0)
    for sid in scene_ids:
        scene = get_scene(source, sid)
        start, goal, obst, mask, occ, has_map = ego_conditioning(scene)
        rng = np.random.default_rng([int(cfg.seed), sid, 7])
        styles = draw_styles(rng, cfg.arm, int(cfg.styles_per_scene), float(cfg.corner_prob), axes)
        results = expert.plan_styles(float(start[0]), float(start[1]), goal, obst[mask],
                                     occ if has_map else None, [s for s, _ in styles], rng_seed=sid)
        map_index = len(maps)
        maps.append(occ)
        for (style, arm_code), res in zip(styles, results):
            for k, mode in enumerate(res.modes):
                fields["traj_xy"].append(mode.traj_full[:, :2].astype(np.float32))
                fields["start"].append(start)
                fields["goal"].append(goal)
                fields["obstacles"].append(obst)
                fields["obstacle_mask"].append(mask)
                fields["scene_map_index"].append(map_index)
                fields["has_map"].append(has_map)
                fields["style"].append(style.astype(np.float32))
                fields["arm"].append(arm_code)
                fields["cost"].append(np.float32(mode.cost))
                fields["stopping"].append(bool(res.stopping_optimal))
                fields["scene_id"].append(sid)
                fields["mode"].append(k)
        if progress is not None:
            progress.update(1)
    if progress is not None:
        progress.close()
    dtypes = {"scene_map_index": np.int32, "has_map": bool, "arm": np.int8, "cost": np.float32, "stopping": bool,
              "scene_id": np.int64, "mode": np.int8, "obstacle_mask": bool}
    arrays = {k: np.asarray(v, dtype=dtypes.get(k, np.float32)) for k, v in fields.items()}
    arrays["maps"] = np.asarray(maps, dtype=np.uint8).reshape(-1, 50, 50)
    tmp = out_dir / f".shard_{shard:05d}.tmp.npz"
    np.savez_compressed(tmp, **arrays)
    os.replace(tmp, path)
    elapsed = time.perf_counter() - t0
    counts = {name: int(np.sum(arrays["arm"] == code)) for name, code in ARMS.items()}
    meta = {"shard": shard, "scenes": [first, first + len(scene_ids)], "samples": int(arrays["arm"].shape[0]),
            "counts": counts, "stopping": int(arrays["stopping"].sum()), "seconds": elapsed,
            "config_hash": hashlib.sha1(json.dumps(gen, sort_keys=True).encode()).hexdigest()[:12]}
    side.write_text(json.dumps(meta, indent=1))
    print(f"[demos] shard {shard}: {meta['samples']} demonstrations from {len(scene_ids)} scenes in "
          f"{elapsed:.1f} s -> {path}")
    return path


def app(cfg: DictConfig) -> None:
    """The Hydra task: one shard."""
    generate_shard(cfg)


def main():
    run_app(app, "demos")


if __name__ == "__main__":
    main()

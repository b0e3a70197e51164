"""Progress-matched curation of a demonstration set (a data step of ours; not in the paper).

A styled demonstration is kept only if its plan loses at most ``max_loss`` metres of progress
towards the goal against the mean of its scene's neutral demonstrations; neutral demonstrations,
and styled ones of a scene without a neutral one, are always kept.  Progress is the final
waypoint of the 32-waypoint (1.6 s) plan projected on the unit goal direction, in the ego frame:
``progress = traj_xy[-1] . goal / |goal|``.

Why: per-axis guidance (eq. (2)) applies the delta between the styled and the style-free
prediction at w = 5, so whatever else the expert's styled plans systematically do is amplified
with the style.  On the 3,000 ``training_encounters`` scenes of the pass supplement the expert
realises pass = +-1 with plans 0.13 m slower than neutral on average (0.88 vs 1.08 m over 1.6 s);
a model trained on them steers the passing side but stalls (the superseded ``allenc`` checkpoint,
docs/decisions.md).  Keeping the styled plans that pass on the requested side *without* slowing down
keeps 63 % of them at ``max_loss = 0.1`` and widens their lateral separation (final lateral offset +0.18 / -0.21 m at
pass -1 / +1, against +0.15 / -0.17 m before).  Axes whose style means slowing down (yield) should
not be filtered this way: ``--axes`` limits the filter to the styled demonstrations of the named
axes (e.g. ``--axes prox``: the expert often realises prox = +1 by standing still, 0.23 m slower than
neutral on average in the ``training`` stream, and guidance then stalls the robot at prox +1).

    python -m planners.sogudiff.data.filters data/demos/pass_encounters_12 \\
        data/demos/pass_encounters_12_matched --max-loss 0.1
    python -m planners.sogudiff.data.filters data/demos/single_axis data/demos/single_axis_prox025 \\
        --max-loss 0.25 --axes prox

The output directory gets the same shard layout (shard_00000.npz / .json, ..., generator.json) plus
``filter.json`` with the parameters and counts; a rerun with the same parameters is a no-op, with
other parameters it is refused.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

import numpy as np

from planners.base import STYLE_AXES
from planners.sogudiff.data.dataset import DemoDataset
from planners.sogudiff.conditioning import ARMS

FILTER_VERSION = 1


def _check_max_loss(max_loss: float) -> None:
    if not (np.isfinite(max_loss) and max_loss >= 0):
        raise ValueError(f"max_loss = {max_loss!r}; allowed: a finite number of metres >= 0")


def progress(traj_xy: np.ndarray, goal: np.ndarray) -> np.ndarray:
    """Progress of each plan towards its goal [K] (m): ``traj_xy[:, -1] . goal / |goal|``."""
    g = np.asarray(goal, dtype=np.float64)
    direction = g / np.maximum(np.linalg.norm(g, axis=1, keepdims=True), 1e-9)
    return (np.asarray(traj_xy, dtype=np.float64)[:, -1] * direction).sum(1)


def _check_axes(axes) -> tuple[str, ...]:
    axes = tuple(STYLE_AXES if axes is None else axes)
    unknown = [a for a in axes if a not in STYLE_AXES]
    if unknown or not axes:
        raise ValueError(f"axes = {list(axes)!r}; allowed: a non-empty subset of {list(STYLE_AXES)}")
    return tuple(a for a in STYLE_AXES if a in axes)


def keep_mask(arrays: dict, max_loss: float, axes=None) -> np.ndarray:
    """bool [K]: neutral demonstrations, and styled ones within ``max_loss`` m of their scene's neutral
    mean progress (styled ones of a scene without a neutral demonstration are kept).  With ``axes``,
    only styled demonstrations with a non-zero style value on one of those axes are filtered."""
    _check_max_loss(max_loss)
    axes = _check_axes(axes)
    prog = progress(arrays["traj_xy"], arrays["goal"])
    scene = np.asarray(arrays["scene_id"])
    neutral = np.asarray(arrays["arm"]) == ARMS["neutral"]
    cols = [STYLE_AXES.index(a) for a in axes]
    subject = ~neutral
    if axes != tuple(STYLE_AXES):
        subject &= (np.abs(np.asarray(arrays["style"])[:, cols]) > 1e-6).any(axis=1)
    keep = np.ones(len(prog), dtype=bool)
    for sid in np.unique(scene):
        rows = scene == sid
        base = prog[rows & neutral]
        if base.size:
            keep[rows & subject] = prog[rows & subject] >= base.mean() - max_loss
    return keep


def _filter_shard(src: Path, dst: Path, max_loss: float, axes=None) -> dict:
    data = DemoDataset._read_shard(src)
    keep = keep_mask(data, max_loss, axes)
    out = {k: (v if k == "maps" else v[keep]) for k, v in data.items()}
    tmp = dst.parent / f".{dst.name}.tmp"  # not matched by shard_*.npz if the run is interrupted
    with open(tmp, "wb") as fh:
        np.savez_compressed(fh, **out)
    tmp.replace(dst)
    arm = out["arm"]
    counts = {name: int((arm == code).sum()) for name, code in ARMS.items()}
    return {"source": src.name, "samples_in": int(len(keep)), "samples": int(keep.sum()), "counts": counts}


def filter_dir(src: Path, dst: Path, max_loss: float, axes=None) -> dict:
    """Write the progress-matched copy of ``src`` into ``dst``; returns the ``filter.json`` content."""
    src, dst = Path(src), Path(dst)
    _check_max_loss(max_loss)
    axes = _check_axes(axes)
    shards = sorted(src.glob("shard_*.npz"))
    if not shards:
        raise ValueError(f"{src}: no shard_*.npz files (expected a directory written by planners.sogudiff.data.demos)")
    if src.resolve() == dst.resolve():
        raise ValueError(f"{dst}: the output directory must differ from the source")
    params = {"version": FILTER_VERSION, "source": str(src), "max_loss": float(max_loss),
              "rule": "styled kept if progress >= neutral mean progress of the scene - max_loss",
              "axes": list(axes)}
    record = dst / "filter.json"
    if record.exists():
        old = json.loads(record.read_text())
        old.setdefault("axes", list(STYLE_AXES))  # records written before --axes existed filtered every axis
        if {k: old.get(k) for k in params} != params:
            raise ValueError(f"{dst} already holds a filtered set with other parameters "
                             f"({ {k: old.get(k) for k in params} }); choose another output directory")
        if len(old.get("shards", [])) == len(shards):
            return old
    dst.mkdir(parents=True, exist_ok=True)
    if (src / "generator.json").exists():
        shutil.copyfile(src / "generator.json", dst / "generator.json")
    per_shard = []
    for path in shards:
        info = _filter_shard(path, dst / path.name, max_loss, axes)
        meta_src = path.with_suffix(".json")
        meta = json.loads(meta_src.read_text()) if meta_src.exists() else {}
        meta.update({"samples": info["samples"], "counts": info["counts"], "filtered_from": info["samples_in"]})
        (dst / meta_src.name).write_text(json.dumps(meta, indent=1))
        per_shard.append(info)
    total_in = sum(s["samples_in"] for s in per_shard)
    total = sum(s["samples"] for s in per_shard)
    result = dict(params, shards=per_shard, samples_in=total_in, samples=total)
    record.write_text(json.dumps(result, indent=1))
    return result


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("src", type=Path, help="demonstration directory (shard_*.npz)")
    parser.add_argument("dst", type=Path, help="output directory")
    parser.add_argument("--max-loss", type=float, default=0.1, help="metres of progress a styled plan may lose")
    parser.add_argument("--axes", nargs="+", default=None, metavar="AXIS",
                        help="filter only the styled demonstrations of these axes "
                             f"(default: all of {list(STYLE_AXES)})")
    args = parser.parse_args(argv)
    try:
        result = filter_dir(args.src, args.dst, args.max_loss, args.axes)
    except ValueError as err:
        print(f"demos_filter: {err}", file=sys.stderr)
        return 2
    print(f"{args.dst}: kept {result['samples']:,} of {result['samples_in']:,} demonstrations "
          f"(max_loss {result['max_loss']} m)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

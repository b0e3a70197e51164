"""The data card of a demonstration directory: its ``manifest.json`` and the printed card
(``python -m bench.diagnostics.demos_card <directory>`` writes and prints both).

The manifest lists the finished shards, counts per arm, style histograms per
axis (10 bins over [-1, 1], non-zero values only), the stopping count, total
generation time and the generator config (``generator.json``).  It is what
:mod:`planners.sogudiff.data.dataset` reads.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from planners.base import STYLE_AXES
from planners.sogudiff.conditioning import ARMS


def build_manifest(root) -> dict:
    root = Path(root)
    gen_path = root / "generator.json"
    if not gen_path.exists():
        raise ValueError(f"{root} has no generator.json: not a demonstration directory")
    generator = json.loads(gen_path.read_text())
    shards, counts, seconds, samples, stopping, scenes = [], {k: 0 for k in ARMS}, 0.0, 0, 0, 0
    hist = {a: np.zeros(10, dtype=np.int64) for a in STYLE_AXES}
    for side in sorted(root.glob("shard_*.json")):
        npz = side.with_suffix(".npz")
        if not npz.exists():
            continue
        meta = json.loads(side.read_text())
        shards.append(npz.name)
        for k, v in meta["counts"].items():
            counts[k] += int(v)
        seconds += float(meta["seconds"])
        samples += int(meta["samples"])
        stopping += int(meta["stopping"])
        scenes += int(meta["scenes"][1] - meta["scenes"][0])
        with np.load(npz) as z:
            style = z["style"]
        for i, a in enumerate(STYLE_AXES):
            v = style[:, i]
            hist[a] += np.histogram(v[np.abs(v) > 1e-6], bins=10, range=(-1, 1))[0]
    manifest = {"shards": shards, "counts": counts, "samples": samples, "scenes": scenes, "stopping": stopping,
                "generation_seconds": seconds, "style_histograms": {a: h.tolist() for a, h in hist.items()},
                "generator": generator}
    tmp = root / "manifest.json.tmp"
    tmp.write_text(json.dumps(manifest, indent=1))
    os.replace(tmp, root / "manifest.json")
    return manifest


def card(manifest: dict) -> str:
    c = manifest["counts"]
    lines = [
        f"demonstrations: {manifest['samples']} from {manifest['scenes']} scenes in {len(manifest['shards'])} shards",
        f"  single-axis labels (neutral + axis): {c['neutral'] + c['axis']}  (neutral {c['neutral']}, axis "
        f"{c['axis']}); joint {c['joint']}, corner {c['corner']}",
        f"  stopping demonstrations: {manifest['stopping']}",
        f"  generation time: {manifest['generation_seconds'] / 3600:.2f} CPU-hours "
        f"({manifest['generation_seconds'] / max(manifest['scenes'], 1):.2f} s per scene)",
        f"  generator: {manifest['generator']}",
        "  style histograms (non-zero values, 10 bins over [-1, 1]):",
    ]
    for a, h in manifest["style_histograms"].items():
        lines.append(f"    {a:6s} {h}")
    return "\n".join(lines)

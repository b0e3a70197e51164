"""The benchmark evaluator: a Hydra app that runs one planner on one suite range per job.

Usage::

    python -m bench.evaluate planner=orca suite=random_crowd suite.stop=50
    python -m bench.evaluate -m experiment=table1_baselines hydra/launcher=joblib
    python -m bench.evaluate planner=custom planner._target_=my_pkg.MyPlanner +planner.some_arg=1

Each job writes ``episodes.parquet`` (one row per episode: suite, index, seed,
category, planner name, label and config hash, style, outcome, every metric of
:mod:`bench.metrics`, latency, git commit) and ``config.yaml`` into its own output
directory (``results/<name>/...``, see ``conf/evaluate.yaml``).  A rerun skips
the stored episodes; a rerun with a different config in the same directory is
refused.  After a multirun, ``bench.callbacks.ReportOnMultirunEnd`` aggregates
the sweep with :mod:`bench.report`.

Everything is validated before the first episode: the suite range, style values
(each in [-1, 1]) and every ``*weight*`` key of the planner config (>= 0).
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any, Optional

import numpy as np
from omegaconf import DictConfig, ListConfig, OmegaConf

from planners.base import STYLE_AXES, validate_style

if TYPE_CHECKING:  # the heavy modules are imported by the job itself, so that a launcher's parent starts fast
    import pandas as pd

    from envs.simulator import SimConfig

REPO_ROOT = Path(__file__).resolve().parent.parent


def git_commit() -> str:
    try:
        out = subprocess.run(["git", "rev-parse", "--short=12", "HEAD"], cwd=REPO_ROOT, capture_output=True,
                             text=True, timeout=5)
        return out.stdout.strip() or "unknown"
    except Exception:
        return "unknown"


# -- validation ------------------------------------------------------------------------------
def suite_range(suite_cfg) -> tuple[str, int, int]:
    """(name, start, stop) of the suite config, checked against the suite's size."""
    from envs.scenarios import list_suites, suite_size

    name = str(suite_cfg.name)
    if name not in list_suites() and not name.startswith("yaml:"):
        raise ValueError(f"suite.name: unknown suite {name!r}; known suites: {list_suites()}")
    size = suite_size(name)
    start = int(suite_cfg.get("start", 0) or 0)
    stop = suite_cfg.get("stop", None)
    if stop is None:
        if size is None:
            raise ValueError(f"suite.stop: the suite {name!r} is unbounded; set suite.stop to an end index")
        stop = size
    stop = int(stop)
    upper = size if size is not None else None
    if start < 0 or stop <= start or (upper is not None and stop > upper):
        allowed = f"0 <= start < stop <= {upper}" if upper is not None else "0 <= start < stop"
        raise ValueError(f"suite.start/suite.stop = {start}/{stop} is outside the suite {name!r}: {allowed}")
    return name, start, stop


def suite_indices(suite_cfg) -> tuple[str, list[int]]:
    """(name, scene indices) of one job: the range of :func:`suite_range`, or every ``parts``-th index of it.

    ``suite.parts`` = P > 1 with ``suite.part`` = k in [0, P) takes the indices
    start + k, start + k + P, ...; interleaving balances easy and hard scenes, so P
    jobs of one planner run in about the same time (for parallel launchers).  The
    parts of a sweep land in separate job directories; reports pool them.
    """
    name, start, stop = suite_range(suite_cfg)
    parts = suite_cfg.get("parts", 1)
    part = suite_cfg.get("part", 0)
    parts = 1 if parts is None else parts
    part = 0 if part is None else part
    if isinstance(parts, bool) or not isinstance(parts, int) or parts < 1:
        raise ValueError(f"suite.parts = {parts!r}: must be an integer >= 1")
    if isinstance(part, bool) or not isinstance(part, int) or not 0 <= part < parts:
        raise ValueError(f"suite.part = {part!r}: must be an integer in [0, {parts}) (suite.parts = {parts})")
    return name, list(range(start + part, stop, parts))


def planner_style(planner_cfg) -> Optional[np.ndarray]:
    """The style vector of a style-aware planner config (key ``style``), or None."""
    if "style" not in planner_cfg or planner_cfg.style is None:
        return None
    style = planner_cfg.style
    if isinstance(style, (DictConfig, dict)):
        style = OmegaConf.to_container(style) if isinstance(style, DictConfig) else style
    elif isinstance(style, ListConfig):
        style = list(style)
    return validate_style(style, name="planner.style")


def validate_planner_config(planner_cfg) -> None:
    if "_target_" not in planner_cfg or planner_cfg._target_ in (None, "???"):
        raise ValueError("planner._target_ is not set: give the import path of the planner class "
                         "(e.g. planner=custom planner._target_=my_pkg.MyPlanner)")
    planner_style(planner_cfg)

    def check(node, path):
        if isinstance(node, DictConfig):
            for k in node.keys():
                check(node[k], f"{path}.{k}")
        elif "weight" in path.rsplit(".", 1)[-1].lower():
            values = list(node) if isinstance(node, ListConfig) else [node]
            for v in values:
                if isinstance(v, (int, float)) and not isinstance(v, bool) and (not math.isfinite(v) or v < 0):
                    raise ValueError(f"{path} = {v!r}: guidance and cost weights must be finite and >= 0")

    check(planner_cfg, "planner")


def planner_label(cfg, name: str, style: Optional[np.ndarray]) -> str:
    if cfg.get("label"):
        return str(cfg.label)
    if style is None:
        return name
    active = [f"{a}={v:+g}" for a, v in zip(STYLE_AXES, style) if abs(v) > 1e-9]
    return f"{name} ({', '.join(active) if active else 'neutral'})"


def sim_config(env_cfg) -> SimConfig:
    from envs.simulator import SimConfig

    kwargs = OmegaConf.to_container(env_cfg, resolve=True) if env_cfg is not None else {}
    allowed = {"dt", "time_limit", "goal_tolerance", "robot_visible", "num_observed"}
    unknown = sorted(set(kwargs) - allowed)
    if unknown:
        raise ValueError(f"env: unknown key(s) {unknown}; allowed keys are {sorted(allowed)}")
    return SimConfig(**kwargs)


# -- the job -------------------------------------------------------------------------------------
def evaluate(cfg: DictConfig, output_dir, planner=None) -> pd.DataFrame:
    """Run one evaluation job; returns the job's episode table (stored rows included)."""
    from hydra.utils import instantiate

    from bench.runner import run_episodes
    from bench.store import ResultStore, config_hash
    from envs.scenarios import get_scene

    suite, indices = suite_indices(cfg.suite)
    validate_planner_config(cfg.planner)
    style = planner_style(cfg.planner)
    sim_cfg = sim_config(cfg.get("env"))
    run = cfg.run
    base_seed = int(run.seed)
    if planner is None:
        planner = instantiate(cfg.planner, _convert_="all")
    # a planner's state that its config does not name (e.g. the content of a weights file) joins the hash,
    # so a rerun with new weights in the same directory is refused instead of skipping "done" episodes
    fingerprint = getattr(planner, "fingerprint", None)
    hashed_cfg = {"planner": cfg.planner, "env": cfg.get("env"), "seed": base_seed}
    if fingerprint:
        hashed_cfg["planner_fingerprint"] = str(fingerprint)
    chash = config_hash(OmegaConf.to_yaml(OmegaConf.create(hashed_cfg), resolve=True))
    store = ResultStore(output_dir, chash, OmegaConf.to_yaml(cfg, resolve=True))
    todo = [i for i in indices if not store.has(suite, i, base_seed)]
    meta = getattr(planner, "metadata", None)
    name = getattr(meta, "name", None) or type(planner).__name__
    label = planner_label(cfg, name, style)
    commit = git_commit()
    total = len(indices)
    progress = None
    if bool(run.get("progress", True)) and todo:
        from tqdm import tqdm

        progress = tqdm(total=total, initial=total - len(todo), desc=f"{label} on {suite}", unit="ep",
                        file=sys.stderr, dynamic_ncols=True, mininterval=1.0)
    style_cols = {f"style_{a}": (float(style[i]) if style is not None else float("nan"))
                  for i, a in enumerate(STYLE_AXES)}
    last_flush = time.monotonic()
    flush_cost = 0.0
    n_new = 0
    try:
        scenes = (get_scene(suite, i) for i in todo)
        for log, metrics in run_episodes(planner, scenes, sim_cfg, batch_size=int(run.batch_size),
                                         base_seed=base_seed):
            row: dict[str, Any] = {
                "suite": suite, "index": int(log.index), "seed": base_seed, "category": log.category,
                "planner": name, "planner_label": label, "config_hash": chash, **style_cols,
                "outcome": log.outcome.value, **metrics,
                "error_message": log.error[-4000:] if log.error else "",
                "git_commit": commit, "job_dir": str(output_dir),
            }
            for key, vals in log.extras.items():
                if isinstance(vals, np.ndarray) and vals.size and np.issubdtype(vals.dtype, np.number):
                    row[f"info_{key}"] = float(np.nanmean(vals))
            store.add([row])
            if bool(run.get("save_logs", False)):
                log.save_npz(store.log_path(suite, log.index, base_seed))
            n_new += 1
            if progress is not None:
                progress.update(1)
            # flush at most every flush_seconds, and never spend more than ~5 % of the run rewriting the file
            if time.monotonic() - last_flush > max(float(run.get("flush_seconds", 2.0)), 20.0 * flush_cost):
                t_flush = time.monotonic()
                store.flush()
                last_flush = time.monotonic()
                flush_cost = last_flush - t_flush
    finally:
        store.flush()
        if progress is not None:
            progress.close()
    df = store.dataframe()
    print(summary_line(df, label, suite, output_dir, n_new))
    return df


def summary_line(df: pd.DataFrame, label: str, suite: str, output_dir, n_new: int) -> str:
    if df.empty:
        return f"[{label}] no episodes stored in {output_dir}"
    from envs.types import Outcome

    err = df["outcome"] == Outcome.ERROR.value
    ok = df[~err]
    n = len(ok)
    pct = lambda col: 100.0 * float(ok[col].mean()) if n else float("nan")  # noqa: E731
    ttg = float(ok["ttg"].mean()) if n else float("nan")
    return (f"[{label}] {suite}: {len(df)} episodes ({n_new} new, {int(err.sum())} errors) "
            f"SR {pct('success'):.1f}% TR {pct('timeout'):.1f}% CR {pct('collision'):.1f}% "
            f"TTG {ttg:.2f}s -> {output_dir}")


def skip_final_collection() -> None:
    """Freeze the garbage collector when this process exits, so that the interpreter's last full
    collection (0.2 s with numba, pandas and the kernels loaded) is skipped; objects are still freed
    by reference counting, atexit handlers and file flushes still run.  Registered by the parent and
    by every job, so that joblib's worker processes, which the parent waits for, exit fast too."""
    import atexit
    import gc

    atexit.unregister(gc.freeze)
    atexit.register(gc.freeze)


def _hydra_main():
    import hydra
    from hydra.core.hydra_config import HydraConfig

    @hydra.main(version_base="1.3", config_path="../conf", config_name="evaluate")
    def app(cfg: DictConfig):
        skip_final_collection()
        evaluate(cfg, HydraConfig.get().runtime.output_dir)

    return app


def main():
    os.environ.setdefault("HYDRA_FULL_ERROR", "0")
    skip_final_collection()
    _hydra_main()()


if __name__ == "__main__":
    main()

"""The benchmark evaluator: a Hydra app that runs one planner on one suite range per job.

Usage::

    python -m bench.evaluate planner=orca suite=random_crowd suite.stop=50
    python -m bench.evaluate -m experiment=table1_baselines hydra/launcher=joblib
    python -m bench.evaluate planner=custom planner._target_=my_pkg.MyPlanner +planner.some_arg=1

Each job writes ``episodes.parquet`` (one row per episode: suite, index, seed,
category, planner name, label and config hash, style, outcome, every metric of
:mod:`bench.metrics`, latency, the planner's recovered faults, git commit) and
``config.yaml`` into its own output directory (``results/<name>/...``, see
``conf/evaluate.yaml``).  Every episode is stored as soon as it ends
(:class:`bench.store.ResultStore`), so a killed job loses nothing it finished; a
rerun skips the stored episodes; a rerun with a different config in the same
directory is refused.  The closing line gives SR/TR/CR/ER over all episodes (an
episode whose planner raised is a failure); a job whose episodes all ended in
an error exits non-zero.  After a multirun, ``bench.callbacks.ReportOnMultirunEnd``
aggregates the sweep with :mod:`bench.report`.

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
def _yaml_suite_argv(args: list[str]) -> list[str]:
    """Command-line overrides with ``suite=yaml:<path>`` (or a comma sweep of such files) given as ``suite.name=``.

    ``suite=`` picks a config of the ``conf/suite/`` group, so Hydra would look for a config named
    ``yaml:<path>``; a scene file is a value of ``suite.name`` on the default suite config instead.
    ``+suite=``, ``++suite=`` and ``~suite=`` overrides and every other argument are left as they are.
    """
    out = []
    for arg in args:
        if arg.startswith("suite="):
            value = arg[len("suite="):]
            is_yaml = [v.strip().strip("'\"").startswith("yaml:") for v in value.split(",")]
            if all(is_yaml):
                arg = f"suite.name={value}"
            elif any(is_yaml):
                raise ValueError(f"{arg}: a sweep cannot mix suite configs and yaml: files; give the suites as "
                                 f"suite.name=<name>,yaml:<path>,... instead")
        out.append(arg)
    return out


def job_dirname(override_dirname: str) -> str:
    """A path-safe job directory name from ``hydra.job.override_dirname``: each ``yaml:<path>`` value becomes
    ``yaml:<file stem>``, so that the folders of a scene file's path do not nest the job directory; every other
    override is kept exactly as it is (existing results folders are named by them).  A sweep's job sees its
    overrides with Hydra's escapes (``yaml\\:a/b.yaml``); both spellings give ``yaml:b``."""
    import re

    def stem(match) -> str:
        path = re.sub(r"\\(.)", r"\1", match.group(1))
        return f"yaml:{Path(path).stem or path}"

    return re.sub(r"yaml\\?:((?:\\.|[^,'\"\\])*)", stem, override_dirname)


def register_resolvers() -> None:
    """Register ``${job_dirname:...}`` (used by ``conf/evaluate.yaml``'s job directories) once per process;
    Hydra hands registered resolvers on to the processes of its launchers."""
    if not OmegaConf.has_resolver("job_dirname"):
        OmegaConf.register_new_resolver("job_dirname", job_dirname)


def _index_value(suite_cfg, key: str, allowed: str):
    """``suite.<key>`` as an int, or None where it is unset; anything else (3.5, "abc", true) is an error."""
    value = suite_cfg.get(key, None)
    if value is not None and (isinstance(value, bool) or not isinstance(value, int)):
        raise ValueError(f"suite.{key} = {value!r}: must be an integer scene index ({allowed})")
    return value


def suite_range(suite_cfg) -> tuple[str, int, int]:
    """(name, start, stop) of the suite config, checked against the suite's size.

    A ``yaml:<path>`` suite is loaded and every one of its scenes validated here, before the first episode,
    so that a broken file fails at once with the list of all its broken scenes.  ``suite.mode`` (the recorded-crowd
    suites only: ``replay`` or ``orca_seeded``) selects the registered suite of that pedestrian mode
    (:func:`envs.scenarios.suite_with_mode`), whose name is the one in the results.
    """
    from envs.scenarios import list_suites, load_yaml_suite, suite_size, suite_with_mode

    name = str(suite_cfg.name)
    if name not in list_suites() and not name.startswith("yaml:"):
        raise ValueError(f"suite.name: unknown suite {name!r}; known suites: {list_suites()} (or 'yaml:<path>')")
    mode = suite_cfg.get("mode", None)
    if mode is not None:
        name = suite_with_mode(name, str(mode))
    size = len(load_yaml_suite(name[len("yaml:"):])) if name.startswith("yaml:") else suite_size(name)
    allowed = (f"0 <= start < stop <= {size}, stop null = to the end" if size is not None
               else "0 <= start < stop; the suite is unbounded")
    start = _index_value(suite_cfg, "start", allowed)
    start = 0 if start is None else start
    stop = _index_value(suite_cfg, "stop", allowed)
    if stop is None:
        if size is None:
            raise ValueError(f"suite.stop: the suite {name!r} is unbounded; set suite.stop to an end index")
        stop = size
    if start < 0 or stop <= start or (size is not None and stop > size):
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
def evaluate(cfg: DictConfig, output_dir, planner=None, overrides: Optional[list[str]] = None) -> pd.DataFrame:
    """Run one evaluation job; returns the job's episode table (stored rows included).

    Each run appends its provenance (``overrides``, the job's command-line overrides; wall time, machine,
    commit, checkpoint) to ``<output_dir>/runs.jsonl`` (:func:`bench.provenance.record_run`)."""
    from hydra.utils import instantiate

    from bench.runner import run_episodes
    from bench.store import ResultStore, config_hash
    from envs.scenarios import get_scene

    started, t_start = time.time(), time.monotonic()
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
    on_step = None
    if progress is not None:
        note = planner.startup_note() if callable(getattr(planner, "startup_note", None)) else None
        progress.set_postfix_str(f"first step: {note}" if note else "first step", refresh=True)
        on_step = _step_counter(progress)
    try:
        if suite.startswith("yaml:"):  # read and parse the file once, not once per episode
            from envs.scenarios import load_yaml_suite

            file_scenes = load_yaml_suite(suite[len("yaml:"):])
            scenes = (file_scenes[i] for i in todo)
        else:
            scenes = (get_scene(suite, i) for i in todo)
        for log, metrics in run_episodes(planner, scenes, sim_cfg, batch_size=int(run.batch_size),
                                         base_seed=base_seed, on_step=on_step):
            row: dict[str, Any] = {
                "suite": suite, "index": int(log.index), "seed": base_seed, "category": log.category,
                "planner": name, "planner_label": label, "config_hash": chash, **style_cols,
                "outcome": log.outcome.value, **metrics,
                "error_message": log.error[-4000:] if log.error else "",
                "faults": int(log.faults), "fault_message": log.fault_message[-2000:],
                "git_commit": commit, "job_dir": str(output_dir),
            }
            for key, vals in log.extras.items():
                if isinstance(vals, np.ndarray) and vals.size and np.issubdtype(vals.dtype, np.number):
                    row[f"info_{key}"] = float(np.nanmean(vals))
            if bool(run.get("save_logs", False)):  # the log first: a stored row always has its log
                log.save_npz(store.log_path(suite, log.index, base_seed))
            store.add([row])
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
        store.close()
        if progress is not None:
            progress.close()
        from bench.provenance import record_run

        try:  # a provenance line that cannot be written must not hide the stored episodes or the job's error
            record_run(output_dir, overrides if overrides is not None else sys.argv[1:], started,
                       time.monotonic() - t_start, n_new, commit, getattr(planner, "checkpoint", None), fingerprint)
        except OSError as exc:
            print(f"[{label}] could not record the run in {output_dir}: {exc}", file=sys.stderr)
    df = store.dataframe()
    print(summary_line(df, label, suite, output_dir, n_new))
    mine = df[df["index"].isin(indices)] if len(df) else df
    if len(mine) and (mine["outcome"] == "error").all():
        first = str(mine["error_message"].iloc[0]).strip().splitlines()
        raise EpisodeErrors(f"[{label}] all {len(mine)} episodes of {suite} ended in an error; the first: "
                            f"{first[-1] if first else '(no message)'} (tracebacks in the error_message column "
                            f"of {store.path})")
    return df


class EpisodeErrors(RuntimeError):
    """Every episode of a job raised: the job fails (non-zero exit) after storing them."""


def _step_counter(progress):
    """An ``on_step`` callback that shows the lockstep step count on the progress bar (at most once a second),
    so that a long first batch is seen to move."""
    state = {"steps": 0, "shown": 0.0}

    def on_step(n_running: int) -> None:
        state["steps"] += 1
        now = time.monotonic()
        if now - state["shown"] >= 1.0:
            state["shown"] = now
            progress.set_postfix_str(f"step {state['steps']}, {n_running} running", refresh=True)

    return on_step


def summary_line(df: pd.DataFrame, label: str, suite: str, output_dir, n_new: int) -> str:
    """One line per job: SR/TR/CR/ER over every stored episode (an error is a failed episode), TTG over
    successes, and the number of episodes in which the planner recovered from faults of its own."""
    if df.empty:
        return f"[{label}] no episodes stored in {output_dir}"
    from envs.types import Outcome

    n = len(df)
    outcome = df["outcome"].astype(str)
    pct = lambda *kinds: 100.0 * float(outcome.isin([k.value for k in kinds]).sum()) / n  # noqa: E731
    success = outcome == Outcome.SUCCESS.value
    ttg = float(df.loc[success, "ttg"].mean()) if success.any() else float("nan")
    errors = int((outcome == Outcome.ERROR.value).sum())
    faulty = int((df["faults"].fillna(0) > 0).sum()) if "faults" in df else 0
    return (f"[{label}] {suite}: {n} episodes ({n_new} new, {errors} errors, {faulty} with planner faults) "
            f"SR {pct(Outcome.SUCCESS):.1f}% TR {pct(Outcome.TIMEOUT):.1f}% "
            f"CR {pct(Outcome.COLLISION, Outcome.COLLISION_MAP):.1f}% ER {pct(Outcome.ERROR):.1f}% "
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

    register_resolvers()

    @hydra.main(version_base="1.3", config_path="pkg://conf", config_name="evaluate")
    def app(cfg: DictConfig):
        skip_final_collection()
        hc = HydraConfig.get()
        evaluate(cfg, hc.runtime.output_dir, overrides=list(hc.overrides.task))

    return app


def main():
    os.environ.setdefault("HYDRA_FULL_ERROR", "0")
    try:
        sys.argv[1:] = _yaml_suite_argv(sys.argv[1:])
    except ValueError as err:
        sys.exit(f"Error: {err}")
    skip_final_collection()
    _hydra_main()()


if __name__ == "__main__":
    main()

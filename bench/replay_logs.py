"""Episode logs for stored rows that were run without ``run.save_logs``: replay the episodes and keep a log only
where the replay reproduces the stored row.

    python -m bench.replay_logs JOB_DIR [--index 3 --index 17 ...]

An episode's seed is a function of the episode alone (:func:`bench.runner.episode_seed`), so running it
again from the job's resolved config (``<job>/config.yaml``) gives the same episode.  The replayed
episode is compared with the stored row before its log is written to ``<job>/logs/`` (where the results
page looks for it): the outcome and the number of steps must be equal and every metric within
:data:`RTOL` (float rounding on another CPU); an episode that does not replay is reported and gets no
log, so a GIF never shows an episode other than the one the table counted.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Iterable, Optional

import pandas as pd

#: relative tolerance of a replayed metric against the stored one
RTOL = 1e-6
#: metrics compared (beside outcome and num_steps)
COMPARED = ("ttg", "pl", "mean_d", "psi", "psb", "tcr", "pcr", "gsr")


def _same(a, b) -> bool:
    a, b = float(a), float(b)
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return abs(a - b) <= RTOL * max(1.0, abs(a), abs(b))


def mismatch(stored: dict, outcome: str, metrics: dict) -> Optional[str]:
    """Why a replayed episode differs from its stored row (None when it reproduces it)."""
    if str(stored["outcome"]) != outcome:
        return f"outcome {outcome} vs stored {stored['outcome']}"
    if int(stored["num_steps"]) != int(metrics["num_steps"]):
        return f"{int(metrics['num_steps'])} steps vs stored {int(stored['num_steps'])}"
    for m in COMPARED:
        if m in stored and not _same(stored[m], metrics[m]):
            return f"{m} {metrics[m]!r} vs stored {stored[m]!r}"
    return None


def replay(job_dir, indices: Optional[Iterable[int]] = None, planner=None) -> dict:
    """Replay the stored episodes ``indices`` (default: all) of one job; write a log for each that reproduces
    its row.  Returns ``{index: None | reason it did not replay}``; episodes that already have a log are
    skipped (not in the result)."""
    from hydra.utils import instantiate
    from omegaconf import OmegaConf

    from bench.evaluate import register_resolvers, sim_config
    from bench.runner import run_episodes
    from bench.store import read_job
    from envs.scenarios import get_scene, load_yaml_suite

    job = Path(job_dir)
    cfg_path = job / "config.yaml"
    if not cfg_path.is_file():
        raise ValueError(f"{str(job)!r} has no config.yaml (the evaluator writes it beside episodes.parquet); "
                         f"pass a job directory of bench.evaluate")
    register_resolvers()
    cfg = OmegaConf.load(cfg_path)
    rows = read_job(job)
    seed = int(cfg.run.seed)
    rows = rows[rows["seed"] == seed].set_index("index")
    wanted = list(rows.index) if indices is None else [int(i) for i in indices]
    unknown = [i for i in wanted if i not in rows.index]
    if unknown:
        raise ValueError(f"episode(s) {unknown} are not stored in {str(job)!r} (seed {seed})")
    suite = str(rows["suite"].iloc[0])
    logs = job / "logs"
    todo = [i for i in wanted if not (logs / f"{suite}_{i}_{seed}.npz").is_file()]
    if not todo:
        return {}
    if suite.startswith("yaml:"):
        file_scenes = load_yaml_suite(suite[len("yaml:"):])
        scenes = [file_scenes[i] for i in todo]
    else:
        scenes = [get_scene(suite, i) for i in todo]
    if planner is None:
        planner = instantiate(cfg.planner, _convert_="all")
    result = {}
    logs.mkdir(exist_ok=True)
    for log, metrics in run_episodes(planner, scenes, sim_config(cfg.get("env")), batch_size=1, base_seed=seed):
        why = mismatch(rows.loc[int(log.index)].to_dict(), log.outcome.value, metrics)
        if why is None:
            log.save_npz(logs / f"{suite}_{int(log.index)}_{seed}.npz")
        result[int(log.index)] = why
    return result


def replay_rows(rows: pd.DataFrame) -> dict:
    """Replay the episodes of ``rows`` (rows of :func:`bench.report.load_results`, any jobs) that have no log;
    returns ``{(job dir, index): None | reason}``."""
    out = {}
    for job, part in rows.groupby(rows["source_dir"].astype(str)):
        indices = sorted(int(i) for i in part["index"])
        try:
            result = replay(job, indices)
        except ValueError as exc:  # not a job of the evaluator (no config.yaml), or rows it does not hold
            result = {i: str(exc) for i in indices}
        for index, why in result.items():
            out[(job, index)] = why
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m bench.replay_logs", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("job_dir")
    p.add_argument("--index", type=int, action="append", default=None, help="an episode index (repeatable)")
    args = p.parse_args(argv)
    result = replay(args.job_dir, args.index)
    bad = {i: why for i, why in result.items() if why}
    print(f"{len(result) - len(bad)} episode(s) replayed and logged, {len(bad)} did not replay"
          + "".join(f"\n  #{i}: {why}" for i, why in sorted(bad.items())))
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Where the rows of a results directory came from: the command, commit, config and checkpoint hashes,
machine and wall time of each job.

The evaluator appends one JSON line per run of a job to ``<job dir>/runs.jsonl``
(:func:`record_run`): the job's command-line overrides, the start time (Unix seconds), the wall time, the number
of episodes it added, the commit, the checkpoint and its fingerprint (the SHA-256
prefix that also enters the config hash) and the machine (:func:`machine_info`).
:func:`job_provenance` reads it back together with what every job directory holds
anyway (``store.json``'s config hash, ``config.yaml``, Hydra's
``.hydra/overrides.yaml`` or the sweep's ``multirun.yaml``, the rows' ``git_commit``);
whatever a directory does not hold is reported as None (the page says "not
recorded"), never guessed.
"""

from __future__ import annotations

import json
import os
import platform
import sys
from pathlib import Path
from typing import Optional

import yaml

RUNS_FILE = "runs.jsonl"


def cpu_model() -> str:
    """The CPU's model name from /proc/cpuinfo (Linux), else platform.processor(), else "unknown"."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def cpu_isa() -> list[str]:
    """The vector extensions that decide which kernels are fast here: those of avx2, avx512f, avx512_bf16 and
    amx_bf16 that /proc/cpuinfo lists (empty where it cannot be read)."""
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        return []
    flags = next((line.split(":", 1)[1].split() for line in text.splitlines() if line.startswith("flags")), [])
    return [f for f in ("avx2", "avx512f", "avx512_bf16", "amx_bf16") if f in flags]


def cpu_description() -> str:
    """``"<model name> (<extensions>)"``, the CPU named beside every timing."""
    return f"{cpu_model()} ({', '.join(cpu_isa()) or 'no AVX2'})"


def machine_info() -> dict:
    """CPU model, logical CPUs this process may use, OS and Python: enough to compare timings, no host name."""
    try:
        cpus = len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        cpus = os.cpu_count() or 0
    return {"cpu": cpu_model(), "cpus": cpus, "platform": platform.platform(), "python": sys.version.split()[0]}


def record_run(job_dir, overrides, started: float, wall_s: float, episodes_new: int, commit: str,
               checkpoint: Optional[str] = None, fingerprint: Optional[str] = None) -> Path:
    """Append this run of a job to ``<job_dir>/runs.jsonl`` (one JSON object per line); ``overrides`` are the
    job's own command-line overrides, so that ``python -m bench.evaluate <overrides>`` reruns it alone."""
    path = Path(job_dir) / RUNS_FILE
    entry = {"overrides": [str(a) for a in overrides], "started": float(started), "wall_s": round(float(wall_s), 3),
             "episodes_new": int(episodes_new), "commit": str(commit),
             "checkpoint": None if checkpoint is None else str(checkpoint),
             "checkpoint_fingerprint": None if fingerprint is None else str(fingerprint),
             "machine": machine_info()}
    with open(path, "a", encoding="utf-8") as f:
        f.write(json.dumps(entry) + "\n")
    return path


def read_runs(job_dir) -> list[dict]:
    """The entries of ``runs.jsonl`` (a torn or foreign line is skipped); [] when there is none."""
    path = Path(job_dir) / RUNS_FILE
    if not path.is_file():
        return []
    out = []
    for line in path.read_text(encoding="utf-8").splitlines():
        try:
            entry = json.loads(line)
        except json.JSONDecodeError:
            continue
        if isinstance(entry, dict):
            out.append(entry)
    return out


def _yaml(path: Path):
    try:
        return yaml.safe_load(path.read_text(encoding="utf-8")) if path.is_file() else None
    except (OSError, yaml.YAMLError):
        return None


def _overrides_command(overrides, multirun: bool) -> Optional[str]:
    if not isinstance(overrides, list) or not all(isinstance(o, str) for o in overrides):
        return None
    return "python -m bench.evaluate " + ("-m " if multirun else "") + " ".join(overrides)


def sweep_command(root) -> Optional[str]:
    """The command of a Hydra multirun from its ``multirun.yaml`` (task and launcher overrides), or None."""
    cfg = _yaml(Path(root) / "multirun.yaml")
    try:
        ov = cfg["hydra"]["overrides"]
    except (TypeError, KeyError):
        return None
    extra = [o for o in (ov.get("hydra") or []) if isinstance(o, str) and not o.startswith("hydra.mode=")]
    return _overrides_command(list(ov.get("task") or []) + extra, multirun=True)


def job_provenance(job_dir, commits=()) -> dict:
    """What ``job_dir`` records of its provenance: ``config_hash`` (store.json), ``planner`` (the config's
    ``_target_``), ``checkpoint`` (the last run's resolved path, else the config's value; None = the planner's
    default), ``command`` (the last run's overrides, else Hydra's ``.hydra/overrides.yaml``), ``commits``
    (given: the rows' git_commit values, plus those of the runs), ``checkpoint_fingerprint``, ``machine``
    (last run), ``wall_s`` (sum over the runs) and ``runs`` (their number); None where nothing records it."""
    job_dir = Path(job_dir)
    store = _yaml(job_dir / "store.json")  # JSON is YAML
    cfg = _yaml(job_dir / "config.yaml")
    planner = cfg.get("planner") if isinstance(cfg, dict) else None
    runs = read_runs(job_dir)
    last = runs[-1] if runs else {}
    command = _overrides_command(last.get("overrides"), multirun=False) if "overrides" in last else \
        _overrides_command(_yaml(job_dir / ".hydra" / "overrides.yaml"), multirun=False)
    fingerprints = sorted({r["checkpoint_fingerprint"] for r in runs if r.get("checkpoint_fingerprint")})
    all_commits = sorted({str(c) for c in commits if c} | {str(r["commit"]) for r in runs if r.get("commit")})
    return {
        "config_hash": store.get("config_hash") if isinstance(store, dict) else None,
        "planner": planner.get("_target_") if isinstance(planner, dict) else None,
        "checkpoint": (last.get("checkpoint") or (planner.get("checkpoint") if isinstance(planner, dict) else None)),
        "checkpoint_fingerprint": ", ".join(fingerprints) or None,
        "command": command,
        "commits": all_commits,
        "machine": last.get("machine"),
        "wall_s": sum(float(r.get("wall_s", 0.0)) for r in runs) if runs else None,
        "runs": len(runs),
    }

"""Per-job result store: one Parquet file of episode rows plus the resolved config.

Layout of a job directory::

    config.yaml          the resolved job config (planner, suite range, env, run)
    store.json           {"config_hash": ..., "version": 1}
    episodes.parquet     one row per finished episode
    logs/<suite>_<index>_<seed>.npz   optional per-episode EpisodeLogs (run.save_logs=true)

Rows are keyed by ``(suite, index, seed)``.  The Parquet file is rewritten
atomically (temporary file + rename) after every flushed batch, so an
interrupted job keeps every episode it finished; a rerun of the same job skips
the stored keys and never duplicates a row.  Episodes stored as errors (the
planner raised) are run again by a rerun, and their row is replaced.  A rerun with a different config
hash in the same directory is refused.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path
from typing import Iterable

import pandas as pd

STORE_VERSION = 1
KEY_COLUMNS = ("suite", "index", "seed")


def config_hash(payload: str) -> str:
    return hashlib.sha1(payload.encode("utf-8")).hexdigest()[:12]


class ConfigMismatchError(RuntimeError):
    pass


class ResultStore:
    def __init__(self, job_dir, config_hash: str, config_yaml: str = ""):
        self.dir = Path(job_dir)
        self.dir.mkdir(parents=True, exist_ok=True)
        self.config_hash = config_hash
        meta_path = self.dir / "store.json"
        if meta_path.exists():
            try:
                meta = json.loads(meta_path.read_text())
            except json.JSONDecodeError as exc:
                raise ConfigMismatchError(f"{meta_path} is not valid JSON ({exc}); remove it or use another "
                                          f"output directory") from exc
            if meta.get("config_hash") != config_hash:
                raise ConfigMismatchError(
                    f"the results directory {self.dir} holds a run with config hash {meta.get('config_hash')!r}, "
                    f"but this job's config hashes to {config_hash!r}; refusing to mix results. Use another "
                    f"output directory (hydra.run.dir=... or a different name=...) or delete the old one.")
        else:
            meta_path.write_text(json.dumps({"config_hash": config_hash, "version": STORE_VERSION}))
        if config_yaml:
            (self.dir / "config.yaml").write_text(config_yaml)
        self.path = self.dir / "episodes.parquet"
        self._rows: list[dict] = []
        self._error_keys: set = set()
        if self.path.exists():
            try:
                df = pd.read_parquet(self.path)
            except Exception as exc:
                raise ValueError(f"cannot read the results file {self.path}: {exc}") from exc
            missing = [c for c in KEY_COLUMNS if c not in df.columns]
            if missing:
                raise ValueError(f"the results file {self.path} is not an episodes table (missing columns "
                                 f"{missing})")
            self._rows = df.to_dict("records")
        self._keys = {self.key(r) for r in self._rows if not self._is_error(r)}
        self._error_keys = {self.key(r) for r in self._rows if self._is_error(r)}

    @staticmethod
    def _is_error(row: dict) -> bool:
        return str(row.get("outcome", "")) == "error"

    @staticmethod
    def key(row: dict) -> tuple:
        return (str(row["suite"]), int(row["index"]), int(row["seed"]))

    def has(self, suite: str, index: int, seed: int) -> bool:
        return (str(suite), int(index), int(seed)) in self._keys

    def __len__(self) -> int:
        return len(self._rows)

    def add(self, rows: Iterable[dict]) -> None:
        for row in rows:
            k = self.key(row)
            if k in self._keys:
                continue
            if k in self._error_keys:  # drop the earlier error row of this episode
                self._rows = [r for r in self._rows if self.key(r) != k]
                self._error_keys.discard(k)
            (self._error_keys if self._is_error(row) else self._keys).add(k)
            self._rows.append(row)

    def flush(self) -> None:
        if not self._rows:
            return
        df = pd.DataFrame(self._rows)
        tmp = self.path.with_suffix(".parquet.tmp")
        df.to_parquet(tmp, index=False)
        os.replace(tmp, self.path)

    def dataframe(self) -> pd.DataFrame:
        return pd.DataFrame(self._rows)

    def log_path(self, suite: str, index: int, seed: int) -> Path:
        d = self.dir / "logs"
        d.mkdir(exist_ok=True)
        return d / f"{suite}_{index}_{seed}.npz"

"""Per-job result store: one Parquet file of episode rows plus the resolved config.

Layout of a job directory::

    config.yaml          the resolved job config (planner, suite range, env, run)
    store.json           {"config_hash": ..., "version": 1}
    episodes.parquet     one row per finished episode, sorted by (suite, index, seed)
    episodes.journal     rows added since the last rewrite of episodes.parquet (JSON lines; removed at the end)
    logs/<suite>_<index>_<seed>.npz   optional per-episode EpisodeLogs (run.save_logs=true)
    runs.jsonl           one line per run of the job: overrides, wall time, machine, commit, checkpoint
                         (written by the evaluator, read by bench.provenance; not by this module)

Rows are keyed by ``(suite, index, seed)``.  Each row is appended to the journal
the moment it is added (one short write, no rewrite), so a job killed at any
point keeps every episode it finished; :meth:`ResultStore.flush` (every few
seconds and at the end) rewrites the Parquet file with every row and empties the
journal.  The Parquet file and ``store.json`` are written atomically (temporary
file + rename); a torn last journal line (a kill in mid-write) is ignored.
A rerun of the same job merges the journal, skips the stored keys and never
duplicates a row.
Episodes stored as errors (the planner raised) are run again by a rerun, and
their row is replaced.

An episodes file is trusted only after :func:`validate_episodes` has checked
its whole schema (:data:`EPISODE_COLUMNS`) and the config hash of every row, when
the store opens it for a rerun and when :func:`bench.report.load_results` reads
it alike (both through :func:`load_episodes`); rows are checked again before
every write.  A file that fails is refused with one line naming the file and the
first mismatch, and is left as it is.

Config hashes:

* a rerun with a different config hash in the same directory is refused
  (:class:`ConfigMismatchError`), whether the hash comes from ``store.json`` or
  from a row of ``episodes.parquet``;
* a ``store.json`` that is not a JSON object with a non-empty string
  ``config_hash`` is refused, by the store and by the report: it was not written
  by this module, so it cannot tell which job the directory holds;
* a directory whose ``episodes.parquet`` has no ``store.json`` beside it (e.g.
  the file was copied alone) is resumed when every row carries this job's hash,
  and ``store.json`` is then written; the report validates such a file without
  a hash to compare with.

Column kinds and the dtypes accepted for them (pandas stores strings as
``object`` or as a string dtype depending on version and options):

* ``str``: a pandas string dtype (``str``/``string``, Python or Arrow storage) or
  ``object`` holding only Python ``str`` values and nulls; required string
  columns may hold no null;
* ``int``: an integer dtype (NumPy or nullable, signed or unsigned; not bool,
  not float even when the values are whole numbers) without nulls;
* ``number``: a float or integer dtype (NaN allowed); bool, complex and
  ``object`` are refused.

A column that holds no value is not judged by its dtype: every column of a file
with no rows (pandas gives empty columns dtype ``object``), and a column of only
nulls where nulls are allowed (every ``number`` column and the optional ``str``
columns: an all-None column comes back as ``object`` or ``float64``).  Besides
the kinds, ``outcome`` must be an :class:`envs.types.Outcome` value.  Columns
outside the schema are refused, except ``info_<name>`` (``number``: the mean of
a planner's per-step diagnostic ``<name>``).
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path
from typing import Iterable, Optional

import numpy as np
import pandas as pd

from bench.metrics import DIAGNOSTIC_COLUMNS, METRIC_COLUMNS
from envs.types import Outcome

STORE_VERSION = 1
KEY_COLUMNS = ("suite", "index", "seed")
STYLE_COLUMNS = ["style_prox", "style_pass", "style_yield", "style_group"]
INFO_PREFIX = "info_"

#: Every column the evaluator writes, with its kind ("str", "int" or "number"); see the module docstring.
EPISODE_COLUMNS: dict[str, str] = {
    "suite": "str", "index": "int", "seed": "int", "category": "str",
    "planner": "str", "planner_label": "str", "config_hash": "str",
    **{c: "number" for c in STYLE_COLUMNS},  # NaN for planners without a style
    "outcome": "str",  # an envs.types.Outcome value
    **{c: "number" for c in METRIC_COLUMNS},  # 0/1 flags are floats too
    **{c: "number" for c in DIAGNOSTIC_COLUMNS},  # optional: absent from rows stored before they existed
    "error_message": "str", "git_commit": "str", "job_dir": "str",
    "faults": "number",  # steps in which the planner swallowed an exception of its own
    "fault_message": "str",  # the first such exception, "" if none
}
#: Columns an episodes file must have; the others of EPISODE_COLUMNS (and any ``info_<name>``) are optional.
REQUIRED_COLUMNS = ["suite", "index", "seed", "planner", "planner_label", "config_hash", "outcome", *METRIC_COLUMNS]
OPTIONAL_COLUMNS = [c for c in EPISODE_COLUMNS if c not in REQUIRED_COLUMNS]
OUTCOME_VALUES = [o.value for o in Outcome]

_KIND_TEXT = {"str": "a string", "int": "an integer", "number": "a number (float or integer)"}


def config_hash(payload: str) -> str:
    return hashlib.sha1(payload.encode("utf-8")).hexdigest()[:12]


class ConfigMismatchError(RuntimeError, ValueError):
    """A results directory or file belongs to another config (or cannot say which): refusing to mix results.

    Also a ValueError, so that callers that report bad input as one line (``python -m bench.report``) do so."""


class EpisodesFileError(ValueError):
    """An episodes table that does not follow :data:`EPISODE_COLUMNS`."""


# --- schema ------------------------------------------------------------------------------------
def column_kind(name: str) -> Optional[str]:
    """The kind of column ``name`` ("str", "int" or "number"), None for a column outside the schema."""
    if name in EPISODE_COLUMNS:
        return EPISODE_COLUMNS[name]
    if name.startswith(INFO_PREFIX) and len(name) > len(INFO_PREFIX):
        return "number"
    return None


def _is_string_dtype(dtype) -> bool:
    if isinstance(dtype, pd.StringDtype):
        return True
    if isinstance(dtype, pd.ArrowDtype):
        import pyarrow as pa

        t = dtype.pyarrow_dtype
        return pa.types.is_string(t) or pa.types.is_large_string(t) or \
            (hasattr(pa.types, "is_string_view") and pa.types.is_string_view(t))
    return False


def _kind_error(frame: pd.DataFrame, col: str, dtype, kind: str, required: bool) -> Optional[str]:
    """Why column ``col`` (of ``dtype``) of ``frame`` is not a valid column of ``kind`` (module docstring), or None.

    The column itself is only taken out of the frame when its dtype does not settle the question."""
    if len(frame) == 0:
        return None
    api = pd.api.types
    if kind == "number" and (api.is_float_dtype(dtype) or api.is_integer_dtype(dtype)) \
            and not api.is_bool_dtype(dtype):
        return None
    series = frame[col]
    nullable = kind == "number" or (kind == "str" and not required)
    if kind == "str":
        ok = _is_string_dtype(dtype) or \
            (api.is_object_dtype(dtype) and api.infer_dtype(series, skipna=True) in ("string", "empty"))
    elif kind == "int":
        ok = api.is_integer_dtype(dtype) and not api.is_bool_dtype(dtype)
    else:
        ok = False  # a number column of a float or integer dtype returned above
    if not ok:
        if nullable and bool(series.isna().all()):  # no value to judge (an all-None column)
            return None
        if api.is_object_dtype(dtype) and kind == "str":
            bad = next(v for v in series if not (isinstance(v, str) or (api.is_scalar(v) and pd.isna(v))))
            return f"column {col!r} holds {bad!r} ({type(bad).__name__}), expected {_KIND_TEXT[kind]}"
        return f"column {col!r} has dtype {dtype}, expected {_KIND_TEXT[kind]}"
    if not nullable and not (isinstance(dtype, np.dtype) and dtype.kind in "iu"):  # NumPy ints hold no null
        isna = series.isna().to_numpy(dtype=bool)
        if isna.any():
            return f"column {col!r} has a missing value in row {int(isna.argmax())}, expected {_KIND_TEXT[kind]}"
    return None


def validate_episodes(frame: pd.DataFrame, name, config_hash: Optional[str] = None,
                      hash_source: str = "the expected config hash") -> None:
    """Check ``frame`` against :data:`EPISODE_COLUMNS`; raise on the first mismatch, with ``name`` first.

    Checks, in this order: every :data:`REQUIRED_COLUMNS` column is present; each
    column, in the frame's order, belongs to the schema and holds values of its
    kind; ``outcome`` holds :class:`envs.types.Outcome` values; and, when
    ``config_hash`` is given, every row carries it (``hash_source`` says where it
    came from, for the message).  Rows count from 0.  Raises
    :class:`EpisodesFileError` for a schema mismatch and
    :class:`ConfigMismatchError` for a row of another config, both ValueErrors.
    """
    if not isinstance(frame, pd.DataFrame):
        raise EpisodesFileError(f"{name}: expected a pandas DataFrame, got {type(frame).__name__}")
    columns = [str(c) for c in frame.columns]
    if len(set(columns)) != len(columns):
        dup = next(c for c in columns if columns.count(c) > 1)
        raise EpisodesFileError(f"{name}: column {dup!r} appears more than once")
    for col in REQUIRED_COLUMNS:
        if col not in columns:
            raise EpisodesFileError(f"{name}: column {col!r} missing; an episodes file needs the columns "
                                    f"{REQUIRED_COLUMNS}")
    for col, dtype in zip(columns, frame.dtypes):
        kind = column_kind(col)
        if kind is None:
            raise EpisodesFileError(f"{name}: column {col!r} is not an episodes column; allowed are "
                                    f"{list(EPISODE_COLUMNS)} and {INFO_PREFIX}<name>")
        problem = _kind_error(frame, col, dtype, kind, col in REQUIRED_COLUMNS)
        if problem:
            raise EpisodesFileError(f"{name}: {problem}")
    outcome = frame["outcome"]
    bad = ~outcome.isin(OUTCOME_VALUES).to_numpy(dtype=bool)
    if bad.any():
        i = int(bad.argmax())
        raise EpisodesFileError(f"{name}: column 'outcome' has {outcome.iloc[i]!r} in row {i}, expected one of "
                                f"{OUTCOME_VALUES}")
    if config_hash is not None:
        hashes = frame["config_hash"]
        bad = (hashes != config_hash).to_numpy(dtype=bool)
        if bad.any():
            i = int(bad.argmax())
            raise ConfigMismatchError(
                f"{name}: row {i} has config_hash {hashes.iloc[i]!r}, but {hash_source} is {config_hash!r}; "
                f"refusing to mix results of different configs. Use another output directory or delete the old one.")


def load_episodes(path, config_hash: Optional[str] = None, hash_source: str = "the expected config hash"
                  ) -> pd.DataFrame:
    """Read the episodes file ``path`` and :func:`validate_episodes` it (ValueError naming ``path``)."""
    path = Path(path)
    try:
        frame = pd.read_parquet(path)
    except Exception as exc:  # pyarrow raises several types for a corrupt file
        raise EpisodesFileError(f"cannot read the results file {path}: {' '.join(str(exc).split())}") from exc
    validate_episodes(frame, path, config_hash, hash_source)
    return frame


def read_job(job_dir) -> pd.DataFrame:
    """Every stored row of one job directory, for readers (the report): ``episodes.parquet`` and the rows of
    ``episodes.journal`` that a killed job had not yet rewritten into it, each validated (against the
    ``store.json`` hash when there is one) and merged as a rerun would merge them (a successful row of a key
    wins over an error row).  Writes nothing."""
    job_dir = Path(job_dir)
    stored_hash = read_store_hash(job_dir)
    source = f"the config_hash in {job_dir / 'store.json'}"
    frames = []
    parquet = job_dir / "episodes.parquet"
    if parquet.exists():
        frames.append(load_episodes(parquet, stored_hash, hash_source=source))
    journaled = read_journal(job_dir / "episodes.journal")
    if journaled:
        extra = pd.DataFrame(journaled)
        validate_episodes(extra, job_dir / "episodes.journal", stored_hash, hash_source=source)
        frames.append(extra)
    if not frames:
        raise EpisodesFileError(f"{job_dir}: no episodes.parquet or episodes.journal")
    if len(frames) == 1:
        return frames[0]
    df = pd.concat(frames, ignore_index=True)
    error_last = (df["outcome"] == Outcome.ERROR.value).to_numpy().argsort(kind="stable")
    return df.iloc[error_last].drop_duplicates(list(KEY_COLUMNS), keep="first").sort_values(
        list(KEY_COLUMNS), kind="stable").reset_index(drop=True)


# --- store.json ----------------------------------------------------------------------------------
def read_store_hash(job_dir) -> Optional[str]:
    """The config hash in ``job_dir/store.json``; None when there is no store.json.

    A store.json that is not valid JSON, or not an object with a non-empty string
    ``config_hash``, raises :class:`ConfigMismatchError`.
    """
    path = Path(job_dir) / "store.json"
    if not path.exists():
        return None
    try:
        meta = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ConfigMismatchError(f"{path} is not readable JSON ({exc}); remove it or use another output "
                                  f"directory") from exc
    h = meta.get("config_hash") if isinstance(meta, dict) else None
    if not isinstance(h, str) or not h:
        raise ConfigMismatchError(f"{path} has no config_hash (expected a JSON object with a non-empty string "
                                  f"'config_hash', got {json.dumps(meta)[:200]}), so it cannot tell which config "
                                  f"the directory holds; remove it (it is rewritten when every row of "
                                  f"episodes.parquet matches the job) or use another output directory")
    return h


def _plain_row(row: dict) -> dict:
    """A row with numpy scalars turned into Python values, for the JSON journal."""
    return {k: (v.item() if isinstance(v, np.generic) else v) for k, v in row.items()}


def read_journal(path) -> list[dict]:
    """The rows of a journal file (JSON lines); a torn last line, left by a kill in mid-write, is skipped."""
    path = Path(path)
    if not path.exists():
        return []
    rows = []
    lines = path.read_text(encoding="utf-8").split("\n")
    for i, line in enumerate(lines):
        if not line.strip():
            continue
        try:
            rows.append(json.loads(line))
        except json.JSONDecodeError:
            if i >= len(lines) - 2:  # the last line, cut short
                break
            raise EpisodesFileError(f"{path}: line {i + 1} is not a JSON row; remove the file to drop "
                                    f"the episodes it holds") from None
    return rows


def _write_atomic(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file and a rename, so a reader never sees half a file."""
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


class ResultStore:
    """The episode rows of one job directory (see the module docstring for the layout and the rules)."""

    def __init__(self, job_dir, config_hash: str, config_yaml: str = ""):
        self.dir = Path(job_dir)
        self.dir.mkdir(parents=True, exist_ok=True)
        self.config_hash = config_hash
        self.path = self.dir / "episodes.parquet"
        self.journal_path = self.dir / "episodes.journal"
        stored_hash = read_store_hash(self.dir)
        if stored_hash is not None and stored_hash != config_hash:
            raise ConfigMismatchError(
                f"the results directory {self.dir} holds a run with config hash {stored_hash!r}, "
                f"but this job's config hashes to {config_hash!r}; refusing to mix results. Use another "
                f"output directory (hydra.run.dir=... or a different name=...) or delete the old one.")
        self._rows: list[dict] = []
        if self.path.exists():
            df = load_episodes(self.path, config_hash, hash_source="this job's config hash")
            self._rows = df.to_dict("records")
        if stored_hash is None:
            _write_atomic(self.dir / "store.json", json.dumps({"config_hash": config_hash, "version": STORE_VERSION}))
        if config_yaml:
            _write_atomic(self.dir / "config.yaml", config_yaml)
        self._keys = {self.key(r) for r in self._rows if not self._is_error(r)}
        self._error_keys = {self.key(r) for r in self._rows if self._is_error(r)}
        journaled = read_journal(self.journal_path)
        if journaled:
            validate_episodes(pd.DataFrame(journaled), self.journal_path, config_hash,
                              hash_source="this job's config hash")
            self._add(journaled)
        self._journal = None  # opened at the first add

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
        """Add finished episodes (a stored successful key is kept, an error row is replaced) and journal them."""
        added = self._add(rows)
        if not added:
            return
        if self._journal is None:
            self._journal = open(self.journal_path, "a", encoding="utf-8")
        for row in added:
            self._journal.write(json.dumps(_plain_row(row), allow_nan=True) + "\n")
        self._journal.flush()

    def _add(self, rows: Iterable[dict]) -> list[dict]:
        added = []
        for row in rows:
            k = self.key(row)
            if k in self._keys:
                continue
            if k in self._error_keys:  # drop the earlier error row of this episode
                self._rows = [r for r in self._rows if self.key(r) != k]
                self._error_keys.discard(k)
            (self._error_keys if self._is_error(row) else self._keys).add(k)
            self._rows.append(row)
            added.append(row)
        return added

    def flush(self) -> None:
        """Rewrite the episodes file with every row and empty the journal; rows that a rerun would refuse are
        refused here already."""
        if not self._rows:
            return
        df = self.dataframe()
        validate_episodes(df, f"rows for {self.path}", self.config_hash, hash_source="this job's config hash")
        tmp = self.path.with_suffix(".parquet.tmp")
        df.to_parquet(tmp, index=False)
        os.replace(tmp, self.path)
        # the journal's rows are in the Parquet file now (a crash before this line only repeats them)
        if self._journal is not None:
            self._journal.truncate(0)
            self._journal.seek(0)
        elif self.journal_path.exists():
            self.journal_path.unlink()

    def close(self) -> None:
        """Flush, then close and remove the (now empty) journal file."""
        self.flush()
        if self._journal is not None:
            self._journal.close()
            self._journal = None
        if self.journal_path.exists() and self.journal_path.stat().st_size == 0:
            self.journal_path.unlink()

    def dataframe(self) -> pd.DataFrame:
        """Every row, sorted by (suite, index, seed)."""
        df = pd.DataFrame(self._rows)
        if len(df):
            df = df.sort_values(list(KEY_COLUMNS), kind="stable").reset_index(drop=True)
        return df

    def log_path(self, suite: str, index: int, seed: int) -> Path:
        d = self.dir / "logs"
        d.mkdir(exist_ok=True)
        return d / f"{suite}_{index}_{seed}.npz"

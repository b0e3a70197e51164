"""bench.store: the episodes schema, its validation on resume, and the store.json rules."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from bench import store as S
from bench.metrics import DIAGNOSTIC_COLUMNS, METRIC_COLUMNS

REPO = Path(__file__).resolve().parent.parent
HASH = "0123456789ab"


def rows(n=3, chash=HASH, **over) -> pd.DataFrame:
    """n episode rows as the evaluator writes them (faults, fault_message and one info_ column included)."""
    df = pd.DataFrame({
        "suite": "random_crowd", "index": np.arange(n), "seed": 0, "category": "random",
        "planner": "straight", "planner_label": "straight", "config_hash": chash,
        **{c: np.nan for c in S.STYLE_COLUMNS}, "outcome": "success",
        **{c: 0.0 for c in METRIC_COLUMNS + DIAGNOSTIC_COLUMNS}, "error_message": "", "faults": 0, "fault_message": "",
        "git_commit": "abc123", "job_dir": "", "info_plan_ms": 1.5,
    })
    for k, v in over.items():
        df[k] = v
    return df


def errors_of(frame, config_hash=None) -> str:
    """The message of validate_episodes on ``frame`` ("" when it passes)."""
    try:
        S.validate_episodes(frame, "f.parquet", config_hash)
    except ValueError as exc:
        return str(exc)
    return ""


def test_schema_matches_the_evaluator_row_and_the_report():
    assert S.REQUIRED_COLUMNS[:7] == ["suite", "index", "seed", "planner", "planner_label", "config_hash", "outcome"]
    assert set(S.REQUIRED_COLUMNS) <= set(S.EPISODE_COLUMNS)
    assert set(rows().columns) == set(S.EPISODE_COLUMNS) | {"info_plan_ms"}
    from bench import report as R

    assert R.REQUIRED_COLUMNS is S.REQUIRED_COLUMNS  # one definition
    assert set(R.OPTIONAL_COLUMNS) == set(S.OPTIONAL_COLUMNS)  # a default for every optional column
    assert errors_of(rows()) == ""


@pytest.mark.parametrize("mutate,message", [
    (lambda df: df.drop(columns=["success"]), "f.parquet: column 'success' missing"),
    (lambda df: df[["suite", "index", "seed"]].assign(stray=1.0), "f.parquet: column 'planner' missing"),
    (lambda df: df.assign(stray=1.0), "column 'stray' is not an episodes column"),
    (lambda df: df.assign(index=df["index"].astype(object)), "column 'index' has dtype object, expected an integer"),
    (lambda df: df.assign(index=df["index"].astype(float)), "column 'index' has dtype float64, expected an integer"),
    (lambda df: df.assign(seed=pd.array([0, None, 0], dtype="Int64")), "column 'seed' has a missing value in row 1"),
    (lambda df: df.assign(seed=True), "column 'seed' has dtype bool, expected an integer"),
    (lambda df: df.assign(planner=pd.Series(["a", None, "b"], dtype=object)),
     "column 'planner' has a missing value in row 1"),
    (lambda df: df.assign(outcome=pd.Series(["success", "error", None], dtype="string")),
     "column 'outcome' has a missing value in row 2"),
    (lambda df: df.assign(suite=pd.Series(["a", 3, "b"], dtype=object)), "column 'suite' holds 3 (int)"),
    (lambda df: df.assign(category=pd.Series(["a", 3, "b"], dtype=object)), "column 'category' holds 3 (int)"),
    (lambda df: df.assign(outcome=["success", "exploded", "error"]),
     "column 'outcome' has 'exploded' in row 1, expected one of ['running', 'success'"),
    (lambda df: df.assign(success=["1", "0", "1"]), "column 'success' has dtype"),
    (lambda df: df.assign(success=True), "column 'success' has dtype bool, expected a number"),
    (lambda df: df.assign(style_prox=["a", "b", "c"]), "column 'style_prox' has dtype"),
    (lambda df: df.assign(info_plan_ms=["slow", "", ""]), "column 'info_plan_ms' has dtype"),
    (lambda df: df.assign(faults=["1", "", ""]), "column 'faults' has dtype"),
    (lambda df: df.assign(fault_message=[1.0, 2.0, 3.0]),
     "column 'fault_message' has dtype float64, expected a string"),
    (lambda df: df.assign(error_message=0), "column 'error_message' has dtype int64, expected a string"),
])
def test_validation_names_the_first_mismatch(mutate, message):
    got = errors_of(mutate(rows()))
    assert message in got, got
    assert got.startswith("f.parquet: ") and "\n" not in got


@pytest.mark.parametrize("mutate", [
    lambda df: df,
    lambda df: df.drop(columns=S.OPTIONAL_COLUMNS + ["info_plan_ms"]),  # a file of an older version
    lambda df: df.astype({c: object for c in ("suite", "planner", "planner_label", "config_hash", "outcome")}),
    lambda df: df.astype({c: "string" for c in ("suite", "category", "outcome", "error_message")}),
    lambda df: df.astype({"suite": pd.ArrowDtype(__import__("pyarrow").string())}),
    lambda df: df.assign(category=np.nan, error_message=np.nan, fault_message=np.nan),  # all-None, read back as float
    lambda df: df.assign(category=None, git_commit=pd.Series(["x", None, np.nan], dtype=object)),  # optional: nulls
    lambda df: df.assign(style_prox=None),  # an all-None number column
    lambda df: df.assign(success=1, num_steps=np.array([10, 20, 30], dtype=np.int32)),  # ints for numbers
    lambda df: df.assign(ttg=pd.array([1.5, None, 2.0], dtype="Float64"), faults=[0.0, np.nan, 2.0]),
    lambda df: df.assign(index=np.arange(3, dtype=np.uint16), seed=pd.array([1, 2, 3], dtype="Int64")),
    lambda df: df.assign(info_a=1.0, info_b=np.int64(2), info_c=np.nan),  # any number of info_ columns
    lambda df: df.assign(psb=np.inf, gsr=np.nan),  # values are not judged, only their kind
    lambda df: df.iloc[:0],  # no rows
    lambda df: pd.DataFrame(columns=S.REQUIRED_COLUMNS),  # no rows, every column object
    lambda df: pd.DataFrame(columns=list(df.columns)).astype({"category": float, "index": float}),  # nothing to judge
])
def test_validation_accepts_every_dtype_the_rules_allow(mutate):
    assert errors_of(mutate(rows()), HASH) == ""


def test_validation_checks_the_config_hash_of_every_row():
    df = rows(4)
    df.loc[2, "config_hash"] = "ffffffffffff"
    with pytest.raises(S.ConfigMismatchError, match=r"row 2 has config_hash 'ffffffffffff', but the expected "
                                                    r"config hash is '0123456789ab'"):
        S.validate_episodes(df, "f.parquet", HASH)
    assert errors_of(df) == ""  # no hash to compare with: only the schema
    assert issubclass(S.ConfigMismatchError, ValueError) and issubclass(S.ConfigMismatchError, RuntimeError)


@pytest.mark.parametrize("frame", [rows(), rows().iloc[:0], pd.DataFrame(columns=S.REQUIRED_COLUMNS),
                                   rows(category=None, error_message=None, style_prox=None)],
                         ids=["rows", "empty typed", "empty object", "all-None columns"])
def test_files_round_trip_through_parquet(tmp_path, frame):
    path = tmp_path / "episodes.parquet"
    frame.to_parquet(path, index=False)
    back = S.load_episodes(path, HASH)
    assert len(back) == len(frame)


def test_unreadable_file_is_one_line(tmp_path):
    path = tmp_path / "episodes.parquet"
    path.write_bytes(b"PAR1 not a parquet file")
    with pytest.raises(ValueError, match=re.escape(f"cannot read the results file {path}")) as info:
        S.load_episodes(path)
    assert "\n" not in str(info.value)


# --- the store ---------------------------------------------------------------------------------
def test_resume_refuses_a_foreign_file_and_leaves_it(tmp_path):
    """The key columns and one stray column are not an episodes file: no episode is taken as done."""
    foreign = pd.DataFrame({"suite": ["random_crowd"] * 19, "index": np.arange(1, 20), "seed": 0, "junk": 1.0})
    foreign.to_parquet(tmp_path / "episodes.parquet", index=False)
    (tmp_path / "store.json").write_text(json.dumps({"config_hash": HASH, "version": 1}))
    with pytest.raises(ValueError, match=re.escape(f"{tmp_path / 'episodes.parquet'}: column 'planner' missing")):
        S.ResultStore(tmp_path, HASH)
    pd.testing.assert_frame_equal(pd.read_parquet(tmp_path / "episodes.parquet"), foreign)


def test_evaluate_rerun_refuses_a_replaced_file(tmp_path):
    from omegaconf import OmegaConf

    from bench.evaluate import evaluate

    cfg = OmegaConf.create({
        "planner": {"_target_": "planners.simple.StraightToGoal"},
        "suite": {"name": "random_crowd", "start": 0, "stop": 2},
        "env": {"dt": 0.25, "time_limit": 25.0, "robot_visible": False, "num_observed": 10},
        "run": {"batch_size": 1, "seed": 0, "save_logs": False, "progress": False, "flush_seconds": 0.0},
    })
    df = evaluate(cfg, tmp_path)
    assert len(df) == 2
    S.load_episodes(tmp_path / "episodes.parquet", S.read_store_hash(tmp_path))  # what the evaluator writes passes
    df[["suite", "index", "seed"]].assign(extra="x").to_parquet(tmp_path / "episodes.parquet", index=False)
    with pytest.raises(ValueError, match="episodes.parquet: column 'planner' missing"):
        evaluate(cfg, tmp_path)


def test_resume_refuses_rows_of_another_config(tmp_path):
    rows(3, chash="ffffffffffff").to_parquet(tmp_path / "episodes.parquet", index=False)
    (tmp_path / "store.json").write_text(json.dumps({"config_hash": HASH, "version": 1}))
    with pytest.raises(S.ConfigMismatchError, match="row 0 has config_hash 'ffffffffffff', but this job's config"):
        S.ResultStore(tmp_path, HASH)


def test_resume_keeps_valid_rows_and_redoes_errors(tmp_path):
    store = S.ResultStore(tmp_path, HASH, "planner: straight\n")
    store.add(rows(3, outcome=["success", "error", "timeout"]).to_dict("records"))
    store.flush()
    again = S.ResultStore(tmp_path, HASH)
    assert len(again) == 3 and again.has("random_crowd", 0, 0) and not again.has("random_crowd", 1, 0)
    assert (tmp_path / "config.yaml").read_text() == "planner: straight\n"


def test_rows_of_an_older_file_and_new_rows_flush_and_resume(tmp_path):
    """A rerun by a newer evaluator adds faults/fault_message to a file that lacks them: NaN/None in old rows."""
    rows(2).drop(columns=["faults", "fault_message", "info_plan_ms"]).to_parquet(tmp_path / "episodes.parquet")
    store = S.ResultStore(tmp_path, HASH)
    new = rows(4).iloc[2:].assign(faults=[0, 3], fault_message=["", "boom"], info_other=2.0)
    store.add(new.to_dict("records"))
    store.flush()
    back = S.ResultStore(tmp_path, HASH).dataframe()
    assert len(back) == 4 and back["faults"].isna().sum() == 2 and back["faults"].max() == 3


def test_flush_refuses_rows_that_a_rerun_would_refuse(tmp_path):
    store = S.ResultStore(tmp_path, HASH)
    store.add(rows(2).to_dict("records"))
    store.flush()
    before = pd.read_parquet(tmp_path / "episodes.parquet")
    store.add(rows(3).iloc[2:].assign(stray=1.0).to_dict("records"))
    with pytest.raises(ValueError, match=r"rows for .*episodes.parquet: column 'stray' is not an episodes column"):
        store.flush()
    pd.testing.assert_frame_equal(pd.read_parquet(tmp_path / "episodes.parquet"), before)
    other = S.ResultStore(tmp_path / "b", HASH)
    other.add(rows(1, chash="ffffffffffff").to_dict("records"))
    with pytest.raises(S.ConfigMismatchError, match="this job's config hash"):
        other.flush()


def test_store_json_is_written_atomically(tmp_path, monkeypatch):
    S.ResultStore(tmp_path / "ok", HASH)
    assert json.loads((tmp_path / "ok" / "store.json").read_text()) == {"config_hash": HASH, "version": 1}
    assert sorted(p.name for p in (tmp_path / "ok").iterdir()) == ["store.json"]

    def fail(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(S.os, "replace", fail)
    with pytest.raises(OSError, match="disk full"):
        S.ResultStore(tmp_path / "crash", HASH)
    assert not (tmp_path / "crash" / "store.json").exists()  # never a half-written store.json


@pytest.mark.parametrize("content,match", [
    ("{not json", "is not readable JSON"),
    (json.dumps({"version": 1}), "has no config_hash"),
    (json.dumps({"config_hash": "", "version": 1}), "has no config_hash"),
    (json.dumps({"config_hash": 12, "version": 1}), "has no config_hash"),
    (json.dumps([HASH]), "has no config_hash"),
])
def test_store_json_without_a_config_hash_is_refused(tmp_path, content, match):
    (tmp_path / "store.json").write_text(content)
    rows(2).to_parquet(tmp_path / "episodes.parquet")
    with pytest.raises(S.ConfigMismatchError, match=match) as info:
        S.ResultStore(tmp_path, HASH)
    assert str(tmp_path / "store.json") in str(info.value) and "\n" not in str(info.value)
    assert (tmp_path / "store.json").read_text() == content  # left as it was


def test_episodes_without_store_json_are_adopted_only_when_every_row_matches(tmp_path):
    rows(2).to_parquet(tmp_path / "episodes.parquet")
    store = S.ResultStore(tmp_path, HASH)
    assert len(store) == 2 and S.read_store_hash(tmp_path) == HASH  # store.json written from the job
    other = tmp_path / "other"
    other.mkdir()
    rows(2).to_parquet(other / "episodes.parquet")
    with pytest.raises(S.ConfigMismatchError, match="row 0 has config_hash '0123456789ab'"):
        S.ResultStore(other, "ffffffffffff")
    assert not (other / "store.json").exists()


def test_store_json_hash_mismatch_is_refused(tmp_path):
    S.ResultStore(tmp_path, HASH)
    with pytest.raises(S.ConfigMismatchError, match="refusing to mix results"):
        S.ResultStore(tmp_path, "ffffffffffff")


def test_committed_reference_results_validate():
    """One episodes file per reference experiment (every store.json): what older code wrote still loads."""
    root = REPO / "results" / "reference"
    files = sorted(root.rglob("episodes.parquet"))
    if not files:
        pytest.skip("no reference results in this checkout")
    for meta in root.rglob("store.json"):
        assert S.read_store_hash(meta.parent)
    first = {}
    for f in files:
        first.setdefault(f.relative_to(root).parts[0], f)
    for f in first.values():
        S.load_episodes(f, S.read_store_hash(f.parent))

"""bench.replay_logs: stored rows run without logs get their logs by replaying the episodes, and only where the
replay reproduces the row."""

import pandas as pd
import pytest

from bench.evaluate import evaluate
from bench.replay_logs import mismatch, replay
from tests.helpers import job_cfg


@pytest.fixture()
def job(tmp_path):
    evaluate(job_cfg("baselines.orca_planner.OrcaPlanner", stop=3, batch=1), tmp_path / "job")
    return tmp_path / "job"


def test_replayed_episodes_reproduce_their_rows_and_get_logs(job):
    assert not (job / "logs").exists()
    assert replay(job, [0, 2]) == {0: None, 2: None}
    assert sorted(p.name for p in (job / "logs").iterdir()) == ["random_crowd_0_0.npz", "random_crowd_2_0.npz"]
    assert replay(job, [0, 2]) == {}  # logged episodes are not replayed again
    assert replay(job) == {1: None}


def test_an_episode_that_does_not_replay_gets_no_log(job):
    path = job / "episodes.parquet"
    rows = pd.read_parquet(path)
    rows.loc[rows["index"] == 1, "pl"] += 0.5  # as if the stored row came from other code
    rows.to_parquet(path)
    result = replay(job, [1])
    assert result[1].startswith("pl ") and "vs stored" in result[1]
    assert not (job / "logs" / "random_crowd_1_0.npz").exists()


def test_bad_requests_are_refused(job, tmp_path):
    with pytest.raises(ValueError, match=r"episode\(s\) \[7\] are not stored"):
        replay(job, [7])
    with pytest.raises(ValueError, match="no config.yaml"):
        replay(tmp_path)


def test_mismatch_names_the_first_difference():
    row = {"outcome": "success", "num_steps": 40, "ttg": 10.0, "pl": float("nan")}
    assert mismatch(row, "success", {"num_steps": 40, "ttg": 10.0 + 1e-9, "pl": float("nan")}) is None
    assert mismatch(row, "timeout", {"num_steps": 40}) == "outcome timeout vs stored success"
    assert mismatch(row, "success", {"num_steps": 41, "ttg": 10.0}) == "41 steps vs stored 40"

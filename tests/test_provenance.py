"""bench.provenance: the evaluator's run records and what the results page reads back from a job directory."""

from __future__ import annotations

import json

import yaml

from bench.evaluate import evaluate
from bench.provenance import job_provenance, machine_info, read_runs, sweep_command
from tests.helpers import job_cfg


def test_every_run_of_a_job_is_recorded(tmp_path):
    job = tmp_path / "job"
    overrides = ["planner=straight", "suite=random_crowd", "suite.stop=2"]
    evaluate(job_cfg(stop=2), job, overrides=overrides)
    evaluate(job_cfg(stop=2), job, overrides=overrides)  # a rerun: nothing new, still a run
    runs = read_runs(job)
    assert [r["episodes_new"] for r in runs] == [2, 0]
    assert all(r["overrides"] == overrides and r["wall_s"] > 0 and r["machine"]["cpus"] >= 1 for r in runs)
    p = job_provenance(job, commits=["abc"])
    assert p["command"] == "python -m bench.evaluate planner=straight suite=random_crowd suite.stop=2"
    assert p["runs"] == 2 and p["wall_s"] == sum(r["wall_s"] for r in runs)
    assert p["config_hash"] == json.loads((job / "store.json").read_text())["config_hash"]
    assert p["planner"] == "planners.simple.StraightToGoal" and p["checkpoint"] is None
    assert "abc" in p["commits"] and p["machine"] == machine_info()


def test_what_a_directory_does_not_record_is_none(tmp_path):
    job = tmp_path / "job"
    (job / ".hydra").mkdir(parents=True)
    (job / ".hydra" / "overrides.yaml").write_text(yaml.safe_dump(["+variant=orca", "name=table1"]))
    (job / "runs.jsonl").write_text("not json\n")  # a foreign line is skipped
    p = job_provenance(job)
    assert p["command"] == "python -m bench.evaluate +variant=orca name=table1"
    assert p["machine"] is None and p["wall_s"] is None and p["config_hash"] is None and p["runs"] == 0


def test_sweep_command_from_multirun_yaml(tmp_path):
    (tmp_path / "multirun.yaml").write_text(yaml.safe_dump({"hydra": {"overrides": {
        "hydra": ["hydra/launcher=joblib", "hydra.mode=MULTIRUN"], "task": ["experiment=table1"]}}}))
    assert sweep_command(tmp_path) == "python -m bench.evaluate -m experiment=table1 hydra/launcher=joblib"
    assert sweep_command(tmp_path / "nothing") is None

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pandas as pd
import pytest
from omegaconf import OmegaConf

from bench.evaluate import evaluate
from bench.runner import run_episodes
from bench.store import ConfigMismatchError
from envs.scenarios import get_scene
from planners.base import Planner, PlannerMetadata
from tests.helpers import job_cfg

REPO = Path(__file__).resolve().parent.parent




class FaultyPlanner(Planner):
    """Drives straight; raises on the scene with index ``bad_index`` and interrupts at ``interrupt_at``."""

    metadata = PlannerMetadata(name="faulty")

    def __init__(self, bad_index=-1, nan_index=-1, interrupt_at=-1):
        self.bad, self.nan, self.interrupt_at, self.resets = bad_index, nan_index, interrupt_at, 0

    def reset(self, scene_info):
        if self.resets == self.interrupt_at:
            raise KeyboardInterrupt
        self.resets += 1
        self.index = scene_info.extras["index"]

    def act(self, obs):
        if self.index == self.bad:
            raise RuntimeError("planner exploded")
        if self.index == self.nan:
            return float("nan"), 0.0
        return 1.0, 0.0


def test_evaluate_end_to_end_writes_rows(tmp_path):
    df = evaluate(job_cfg(), tmp_path)
    assert len(df) == 3
    stored = pd.read_parquet(tmp_path / "episodes.parquet")
    assert list(stored["index"]) == [0, 1, 2]
    for col in ("suite", "seed", "planner", "planner_label", "config_hash", "outcome", "ttg", "mean_d", "psb",
                "latency_median_ms", "git_commit", "style_prox"):
        assert col in stored.columns
    assert (tmp_path / "config.yaml").exists()


def test_lockstep_matches_sequential():
    from planners.simple import StraightToGoal
    scenes = [get_scene("random_crowd", i) for i in range(4)]
    seq = [m for _, m in run_episodes(StraightToGoal(), scenes, batch_size=1)]
    lock = [m for _, m in sorted(run_episodes(StraightToGoal(), scenes, batch_size=4), key=lambda r: r[0].index)]
    for a, b in zip(seq, lock):
        assert a["success"] == b["success"] and a["num_steps"] == b["num_steps"]


def test_resume_after_interrupt_has_no_duplicates(tmp_path):
    cfg = job_cfg(target="tests.test_evaluate.FaultyPlanner", stop=5, interrupt_at=2)
    with pytest.raises(KeyboardInterrupt):
        evaluate(cfg, tmp_path)
    assert len(pd.read_parquet(tmp_path / "episodes.parquet")) == 2
    df = evaluate(job_cfg(target="tests.test_evaluate.FaultyPlanner", stop=5, interrupt_at=2), tmp_path,
                  planner=FaultyPlanner())
    assert len(df) == 5 and not df.duplicated(["suite", "index", "seed"]).any()
    df = evaluate(cfg, tmp_path, planner=FaultyPlanner())  # nothing left to do
    assert len(pd.read_parquet(tmp_path / "episodes.parquet")) == 5


def test_rerun_with_other_config_is_refused(tmp_path):
    evaluate(job_cfg(stop=1), tmp_path)
    with pytest.raises(ConfigMismatchError, match="refusing"):
        evaluate(job_cfg(stop=1, speed=0.5), tmp_path)


class WeightedStraight(Planner):
    """Drives straight; its ``fingerprint`` stands for weights that the config does not name."""

    metadata = PlannerMetadata(name="weighted")

    def __init__(self, weights="a"):
        self.fingerprint = weights

    def reset(self, scene_info):
        pass

    def act(self, obs):
        return 0.5, 0.0


def test_rerun_with_other_weights_is_refused(tmp_path):
    cfg = job_cfg(target="tests.test_evaluate.WeightedStraight", stop=1)
    evaluate(cfg, tmp_path, planner=WeightedStraight("a"))
    evaluate(cfg, tmp_path, planner=WeightedStraight("a"))  # same weights: nothing to redo, accepted
    with pytest.raises(ConfigMismatchError, match="refusing"):
        evaluate(cfg, tmp_path, planner=WeightedStraight("b"))  # same config, other weights


def test_planner_errors_are_rows_and_job_goes_on(tmp_path, capsys):
    df = evaluate(job_cfg(target="tests.test_evaluate.FaultyPlanner", stop=4, bad_index=1, nan_index=2), tmp_path)
    assert len(df) == 4
    by_index = df.set_index("index")
    assert by_index.loc[1, "outcome"] == "error" and "planner exploded" in by_index.loc[1, "error_message"]
    assert by_index.loc[2, "outcome"] == "error" and "non-finite" in by_index.loc[2, "error_message"]
    assert by_index.loc[0, "outcome"] != "error"
    assert "2 errors" in capsys.readouterr().out
    # a rerun retries the error episodes (e.g. after a fix) and replaces their rows
    df = evaluate(job_cfg(target="tests.test_evaluate.FaultyPlanner", stop=4, bad_index=1, nan_index=2), tmp_path,
                  planner=FaultyPlanner())
    assert len(df) == 4 and (df["outcome"] != "error").all()
    assert not df.duplicated(["suite", "index", "seed"]).any()


@pytest.mark.parametrize("cfg,match", [
    (job_cfg(stop=501), "outside the suite"),
    (job_cfg(start=-1), "outside the suite"),
    (job_cfg(suite="nope"), "known suites"),
    (job_cfg(style={"prox": 1.5}), "planner.style.prox"),
    (job_cfg(style={"speed": 0.5}), "unknown style axis"),
    (job_cfg(guidance_weight=-1.0), "planner.guidance_weight"),
    (job_cfg(target="???"), "_target_"),
    (OmegaConf.merge(job_cfg(), {"suite": {"parts": 2, "part": 2}}), "suite.part"),
    (OmegaConf.merge(job_cfg(), {"suite": {"parts": 0}}), "suite.parts"),
])
def test_bad_input_rejected_before_any_episode(tmp_path, cfg, match):
    with pytest.raises(ValueError, match=match):
        evaluate(cfg, tmp_path)
    assert not (tmp_path / "episodes.parquet").exists()


def test_suite_parts_interleave_and_cover_the_range(tmp_path):
    from bench.evaluate import suite_indices
    parts = [suite_indices(OmegaConf.create({"name": "random_crowd", "start": 3, "stop": 10, "parts": 3, "part": k}))
             for k in range(3)]
    assert [p[1] for p in parts] == [[3, 6, 9], [4, 7], [5, 8]]
    df = evaluate(OmegaConf.merge(job_cfg(stop=5), {"suite": {"parts": 2, "part": 1}}), tmp_path)
    assert sorted(df["index"]) == [1, 3]


def _run_cli(args, tmp_path, extra_env=None):
    env = dict(os.environ, **(extra_env or {}))
    return subprocess.run([sys.executable, "-m", "bench.evaluate", *args], cwd=REPO, capture_output=True,
                          text=True, env=env, timeout=300)


def test_cli_unknown_planner_lists_available(tmp_path):
    out = _run_cli(["planner=nope", f"hydra.run.dir={tmp_path}"], tmp_path)
    assert out.returncode != 0
    assert "orca" in out.stderr and "straight" in out.stderr


def test_cli_external_planner_by_target(tmp_path):
    pkg = tmp_path / "ext_pkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "mine.py").write_text(textwrap.dedent("""
        class Creeper:
            def __init__(self, speed=0.3):
                self.speed = speed
            def reset(self, scene_info):
                pass
            def act(self, obs):
                return self.speed, 0.0
    """))
    out_dir = tmp_path / "out"
    out = _run_cli(["planner=custom", "planner._target_=ext_pkg.mine.Creeper", "+planner.speed=0.5",
                    "suite.stop=2", "run.progress=false", f"hydra.run.dir={out_dir}"], tmp_path,
                   {"PYTHONPATH": str(tmp_path)})
    assert out.returncode == 0, out.stderr
    df = pd.read_parquet(out_dir / "episodes.parquet")
    assert len(df) == 2 and set(df["planner"]) == {"Creeper"}


def test_cli_joblib_multirun_two_planners(tmp_path):
    sweep = tmp_path / "sweep"
    out = _run_cli(["-m", "planner=straight,orca", "suite.stop=2", "run.progress=false", "hydra/launcher=joblib",
                    "hydra.launcher.n_jobs=2", f"hydra.sweep.dir={sweep}"], tmp_path)
    assert out.returncode == 0, out.stderr
    files = sorted(sweep.rglob("episodes.parquet"))
    assert len(files) == 2
    df = pd.concat([pd.read_parquet(f) for f in files])
    assert set(df["planner"]) == {"straight", "orca"} and len(df) == 4
    assert "[report]" in out.stdout


@pytest.mark.slow
def test_smoke_experiment_runs_every_planner(tmp_path):
    sweep = tmp_path / "smoke"
    out = _run_cli(["-m", "experiment=smoke", "suite.stop=1", f"hydra.sweep.dir={sweep}"], tmp_path)
    assert out.returncode == 0, out.stderr[-3000:]
    df = pd.concat([pd.read_parquet(f) for f in sweep.rglob("episodes.parquet")])
    assert len(df) == 16 and (df["outcome"] != "error").all()


def test_skip_final_collection_freezes_at_exit_and_keeps_flushing(tmp_path):
    """Called by the parent and every job: at exit the collector is frozen (the interpreter's final full
    collection skipped), not before, and buffered output still reaches its file."""
    script = textwrap.dedent(f"""
        import atexit, gc, sys
        from bench.evaluate import skip_final_collection
        atexit.register(lambda: print("frozen", gc.get_freeze_count() > 0, flush=True))  # runs last (LIFO)
        for _ in range(3):
            skip_final_collection()
        out = open({str(tmp_path / "late.txt")!r}, "w")
        out.write("written before exit, never flushed by hand")
        print("frozen", gc.get_freeze_count() > 0)
    """)
    out = subprocess.run([sys.executable, "-c", script], cwd=REPO, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split("\n")[:2] == ["frozen False", "frozen True"]
    assert (tmp_path / "late.txt").read_text() == "written before exit, never flushed by hand"

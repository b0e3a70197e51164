"""The evaluation loop's accounting: errors are failures, faults are counted, finished episodes are stored at
once, and an episode's result does not depend on the episodes that share its batch."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from bench.evaluate import EpisodeErrors, evaluate
from bench.runner import episode_seed, run_episodes
from envs.scenarios import get_scene
from planners.base import Planner, PlannerMetadata
from tests.helpers import job_cfg

REPO = Path(__file__).resolve().parent.parent


class Crashy(Planner):
    """Raises at the first step of every scene whose index is in ``bad``; else drives toward the goal."""

    metadata = PlannerMetadata(name="crashy")

    def __init__(self, bad=(1, 2, 4, 5, 7)):
        self.bad = set(bad)

    def reset(self, scene_info):
        self.index = scene_info.extras["index"]

    def act(self, obs):
        if self.index in self.bad:
            raise RuntimeError(f"crash on scene {self.index}")
        from planners.simple import StraightToGoal

        return StraightToGoal().act(obs)


class Recovering(Planner):
    """Drives straight and reports a recovered fault on every third step."""

    metadata = PlannerMetadata(name="recovering")

    def reset(self, scene_info):
        self.steps = 0

    def act(self, obs):
        self.steps += 1
        return 0.5, 0.0

    def step_info(self):
        return {"fault": f"solver failed at step {self.steps}"} if self.steps % 3 == 1 else {"solve_ms": 1.0}


# --- errors and faults ------------------------------------------------------------------------
def test_errors_count_as_failures_in_the_summary(tmp_path, capsys):
    df = evaluate(job_cfg("tests.test_runner.Crashy", stop=8, batch=1), tmp_path)
    line = capsys.readouterr().out
    assert len(df) == 8 and (df["outcome"] == "error").sum() == 5
    assert "SR 37.5%" in line and "ER 62.5%" in line and "5 errors" in line


def test_a_job_whose_episodes_all_error_fails(tmp_path):
    with pytest.raises(EpisodeErrors, match="all 3 episodes"):
        evaluate(job_cfg("tests.test_runner.Crashy", stop=3, bad=[0, 1, 2]), tmp_path)
    assert len(pd.read_parquet(tmp_path / "episodes.parquet")) == 3  # stored before failing


def test_cli_exits_nonzero_when_every_episode_errors(tmp_path):
    out = subprocess.run([sys.executable, "-m", "bench.evaluate", "planner=custom",
                          "planner._target_=tests.test_runner.Crashy", "+planner.bad=[0,1]", "suite.stop=2",
                          "run.progress=false", f"hydra.run.dir={tmp_path}"], cwd=REPO, capture_output=True,
                         text=True, timeout=300)
    assert out.returncode != 0
    assert "ER 100.0%" in out.stdout and "ended in an error" in out.stderr


def test_recovered_faults_are_counted_per_episode(tmp_path):
    df = evaluate(job_cfg("tests.test_runner.Recovering", stop=2), tmp_path)
    steps = df["num_steps"].to_numpy()
    assert (df["faults"].to_numpy() == (steps + 2) // 3).all() and (df["faults"] > 0).all()
    assert (df["fault_message"] == "solver failed at step 1").all()
    assert "info_solve_ms" in df.columns  # numeric diagnostics are still logged


# --- episodes are stored as they end ----------------------------------------------------------
class Lockstep(Planner):
    """Lockstep planner: heads for the goal; interrupts the run after ``interrupt_after`` act_batch calls."""

    metadata = PlannerMetadata(name="lockstep")
    supports_batch = True

    def __init__(self, interrupt_after=-1, refill=False):
        self.calls, self.interrupt_after, self.sizes = 0, interrupt_after, []
        self.supports_refill = refill

    def reset(self, scene_info):
        pass

    def act(self, obs):
        return 1.0, 0.0

    def reset_batch(self, scene_infos):
        pass

    def act_batch(self, observations, episode_ids):
        self.calls += 1
        self.sizes.append(len(observations))
        if self.calls == self.interrupt_after:
            raise KeyboardInterrupt
        from planners.simple import StraightToGoal

        return [StraightToGoal().act(o) for o in observations]


def test_lockstep_episodes_are_yielded_as_they_end():
    planner = Lockstep()
    scenes = [get_scene("random_crowd", i) for i in range(4)]
    seen = [(log.index, log.num_steps, planner.calls) for log, _ in run_episodes(planner, scenes, batch_size=4,
                                                                                   metrics_fn=lambda log: {})]
    assert sorted(i for i, _, _ in seen) == [0, 1, 2, 3]
    # the first episode to end is handed out at its last step, before the longest one has ended
    assert seen[0][2] == seen[0][1] < max(n for _, n, _ in seen)


def test_a_kill_mid_batch_keeps_the_finished_episodes(tmp_path):
    scenes = [get_scene("random_crowd", i) for i in range(4)]
    lengths = sorted(log.num_steps for log, _ in run_episodes(Lockstep(), scenes, batch_size=4,
                                                              metrics_fn=lambda log: {}))
    assert lengths[0] < lengths[-1]
    cfg = job_cfg("tests.test_runner.Lockstep", stop=4)
    with pytest.raises(KeyboardInterrupt):
        evaluate(cfg, tmp_path, planner=Lockstep(interrupt_after=lengths[-1]))  # one step before the last end
    stored = pd.read_parquet(tmp_path / "episodes.parquet")
    assert len(stored) == 3 and (stored["outcome"] != "error").all()
    df = evaluate(cfg, tmp_path, planner=Lockstep())
    assert len(df) == 4 and list(df["index"]) == [0, 1, 2, 3]


def test_journal_keeps_rows_written_before_a_kill(tmp_path):
    """A row reaches the disk when it is added, before any rewrite of the Parquet file."""
    from bench.store import ResultStore

    first = evaluate(job_cfg("planners.simple.StraightToGoal", stop=2), tmp_path / "a")
    store = ResultStore(tmp_path / "b", first["config_hash"].iloc[0])
    store.add(first.to_dict("records"))  # no flush: the process could be killed now
    assert not (tmp_path / "b" / "episodes.parquet").exists()
    from bench.report import load_results

    reported = load_results(tmp_path / "b")  # the report reads the journal of a killed job too
    assert list(reported["index"]) == [0, 1]
    again = ResultStore(tmp_path / "b", first["config_hash"].iloc[0])
    pd.testing.assert_frame_equal(again.dataframe(), first, check_dtype=False)
    again.close()
    assert (tmp_path / "b" / "episodes.parquet").exists() and not (tmp_path / "b" / "episodes.journal").exists()


def test_refill_keeps_the_lockstep_batch_full():
    scenes = [get_scene("random_crowd", i) for i in range(12)]
    plain, refill = Lockstep(), Lockstep(refill=True)
    a = {log.index: log.num_steps for log, _ in run_episodes(plain, scenes, batch_size=4, metrics_fn=lambda x: {})}
    b = {log.index: log.num_steps for log, _ in run_episodes(refill, scenes, batch_size=4, metrics_fn=lambda x: {})}
    assert a == b and len(a) == 12
    assert refill.calls < plain.calls and max(refill.sizes) == 4
    assert np.mean(refill.sizes) > np.mean(plain.sizes)


# --- per-episode seeds ------------------------------------------------------------------------
def test_episode_seed_is_a_function_of_the_episode_alone():
    a, b = get_scene("geometric", 3), get_scene("geometric_100", 3)
    assert episode_seed(0, a) == episode_seed(0, get_scene("geometric", 3))
    seeds = {episode_seed(0, a), episode_seed(1, a), episode_seed(0, b), episode_seed(0, get_scene("geometric", 4))}
    assert len(seeds) == 4
    assert 0 <= episode_seed(2**40, a) < 2**31


def test_fused_sampler_rows_do_not_depend_on_the_batch():
    """Each scene's candidates are bit for bit the same alone and inside a larger batch."""
    from envs.simulator import CrowdSim, SimConfig
    from planners.sogudiff.planner import DEFAULT_CHECKPOINT, observation_conditioning
    from planners.sogudiff.runtime.sampler import GuidedSampler

    sampler = GuidedSampler(str(DEFAULT_CHECKPOINT), num_samples=3, ddim_steps=4, threads=1)
    obs = [CrowdSim(get_scene("geometric_100", i), SimConfig()).observation() for i in range(5)]
    cond = observation_conditioning(obs)
    style = np.tile(np.array([[0.5, -1.0, 0.0, 0.0]], np.float32), (5, 1))
    seeds = [[0, 7, i] for i in range(5)]
    full = sampler.sample(cond, style, seed=seeds)
    for b in (0, 3):
        alone = sampler.sample({k: v[b:b + 1] for k, v in cond.items()}, style[b:b + 1], seed=seeds[b:b + 1])
        np.testing.assert_array_equal(alone[0], full[b])


def test_sogudiff_episode_replays_alone_as_in_the_sweep(tmp_path):
    """``suite.start=k suite.stop=k+1`` reproduces the row that episode k got inside a batched sweep."""
    kw = dict(target="planners.sogudiff.planner.SoGuDiffPlanner", suite="geometric_100", num_samples=3,
              ddim_steps=4, threads=1)
    sweep = evaluate(job_cfg(stop=4, batch=4, **kw), tmp_path / "sweep").set_index("index")
    for k in (1, 2):
        alone = evaluate(job_cfg(start=k, stop=k + 1, batch=1, **kw), tmp_path / f"alone{k}").set_index("index")
        assert alone.loc[k, "outcome"] == sweep.loc[k, "outcome"]
        for col in ("num_steps", "ttg", "pl", "mean_d", "psi", "psb", "tcr", "pcr", "gsr"):
            a, b = alone.loc[k, col], sweep.loc[k, col]
            assert (np.isnan(a) and np.isnan(b)) or a == b, (k, col, a, b)


def test_online_expert_episode_replays_alone_as_after_another():
    """The other stochastic planner (the sampling expert replanned every step) draws from the episode's own
    seed and step only: an episode run after another one equals the same episode run alone."""
    from planners.sogudiff.expert.online_expert import OnlineExpertPlanner

    scenes = [get_scene("geometric_100", i) for i in (1, 2)]
    after = {log.index: m for log, m in run_episodes(OnlineExpertPlanner(), scenes, batch_size=1)}[2]
    (_, alone), = run_episodes(OnlineExpertPlanner(), scenes[1:], batch_size=1)
    for col in ("num_steps", "ttg", "pl", "mean_d", "psi", "tcr", "pcr"):
        assert after[col] == alone[col] or (np.isnan(after[col]) and np.isnan(alone[col])), col

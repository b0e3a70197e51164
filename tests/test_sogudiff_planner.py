"""The SoGuDiff planner end to end with the shipped checkpoint."""

import math

import numpy as np
import pytest

from bench.runner import run_episodes
from envs.scenarios import get_scene
from planners.sogudiff.planner import DEFAULT_CHECKPOINT, SoGuDiffPlanner

pytestmark = pytest.mark.skipif(not DEFAULT_CHECKPOINT.exists(), reason="no shipped checkpoint")


@pytest.fixture(scope="module")
def planner():
    return SoGuDiffPlanner(num_samples=3, ddim_steps=5)


def start_episode(planner, episode_id):
    """Reset ``planner`` for ``geometric_100`` scene 50 under ``episode_id``; the scene's simulator."""
    from planners.base import SceneInfo
    from envs.simulator import CrowdSim, SimConfig

    scene = get_scene("geometric_100", 50)
    planner.reset(SceneInfo.from_scene(scene, SimConfig(), 0, episode_id))
    return CrowdSim(scene, SimConfig())


def test_drives_episodes_in_lockstep_within_limits(planner):
    scenes = [get_scene("geometric_100", i) for i in (0, 40)]
    results = list(run_episodes(planner, scenes, batch_size=2))
    assert len(results) == 2
    for log, metrics in results:
        assert log.outcome.value != "error", log.error
        assert log.num_steps > 0 and np.all(np.isfinite(log.applied_actions))
        assert metrics["num_steps"] == log.num_steps
        assert "sample_ms" in log.extras and "project_ms" in log.extras
        assert log.clipped_steps <= log.num_steps // 4  # the planner respects the limits itself
    assert planner.last_plan() is not None and planner.last_candidates().shape[1:] == (32, 2)


def test_style_can_change_mid_episode_and_is_validated(planner):
    planner.set_style({"pass": -1.0})
    assert planner.style[1] == -1.0
    with pytest.raises(ValueError, match="style.prox"):
        planner.set_style({"prox": 2.0})
    with pytest.raises(ValueError, match="guidance_mode"):
        planner.configure(guidance_mode="both")
    planner.set_style((0, 0, 0, 0))


def test_model_fault_gives_controlled_stop(planner, monkeypatch):
    sim = start_episode(planner, "fault")
    monkeypatch.setattr(planner.sampler, "sample", lambda *a, **k: np.full((1, 3, 32, 2), np.nan))
    obs = sim.observation()
    v, w = planner.act(obs)
    assert v == pytest.approx(max(0.0, obs.robot[3] - 0.375)) and math.isfinite(w)
    assert planner.step_info()["stopped"] == 1.0 and planner.step_info()["model_fault"] == 1.0


def test_swallowed_sampler_exceptions_are_counted_as_faults(planner, monkeypatch):
    """The planner stops instead of raising, and the benchmark counts every such step in ``log.faults``."""
    def boom(*args, **kwargs):
        raise RuntimeError("sampler exploded")

    monkeypatch.setattr(planner.sampler, "sample", boom)
    (log, metrics), = run_episodes(planner, [get_scene("geometric_100", 3)], batch_size=1)
    assert log.outcome.value != "error" and log.num_steps > 0
    assert log.faults == log.num_steps and "sampler exploded" in log.fault_message


def test_missing_checkpoint_is_a_clear_error(tmp_path):
    with pytest.raises(FileNotFoundError, match="checkpoint not found"):
        SoGuDiffPlanner(checkpoint=str(tmp_path / "none.pt"))
    with pytest.raises(FileNotFoundError, match="Shipped checkpoints.*'default'"):
        SoGuDiffPlanner(checkpoint="no_such_name")


def test_shipped_checkpoints_resolve_by_name():
    from planners.sogudiff.planner import DEFAULT_CHECKPOINT, resolve_checkpoint, shipped_checkpoints

    names = shipped_checkpoints()
    assert {"default", "pass", "joint"} <= set(names)
    assert resolve_checkpoint(None) == DEFAULT_CHECKPOINT == resolve_checkpoint("default")
    assert resolve_checkpoint("pass").name == "sogudiff_pass.pt"
    assert resolve_checkpoint(str(DEFAULT_CHECKPOINT)) == DEFAULT_CHECKPOINT  # a path stays a path


def test_fingerprint_is_the_checkpoint_content_hash(planner, tmp_path):
    import hashlib
    import shutil

    from planners.checkpoints import file_fingerprint
    from planners.sogudiff.planner import DEFAULT_CHECKPOINT

    assert planner.fingerprint == hashlib.sha256(DEFAULT_CHECKPOINT.read_bytes()).hexdigest()[:16]
    copy = tmp_path / "copy.pt"
    shutil.copy(DEFAULT_CHECKPOINT, copy)
    assert file_fingerprint(copy) == planner.fingerprint  # content, not path
    copy.write_bytes(copy.read_bytes() + b"\0")
    assert file_fingerprint(copy) != planner.fingerprint


@pytest.mark.parametrize("retries, expect_stop, expect_solves", [(0, True, 1), (2, False, 3), (9, False, 3)])
def test_rejected_projection_retries_other_candidates(planner, monkeypatch, retries, expect_stop, expect_solves):
    """retry_candidates = k projects up to k further candidates (selector order) before a controlled stop."""
    import dataclasses

    sim = start_episode(planner, "retry")
    real_solve = planner.projection.solve
    refs = []

    def solve(ref, *args, **kwargs):  # the first two projections are rejected, the third accepted
        refs.append(np.array(ref))
        res = real_solve(ref, *args, **kwargs)
        return dataclasses.replace(res, accepted=len(refs) > 2, reason="ok" if len(refs) > 2 else "test")

    monkeypatch.setattr(planner.projection, "solve", solve)
    monkeypatch.setattr(planner, "retry_candidates", retries)
    obs = sim.observation()
    v, w = planner.act(obs)
    info = planner.step_info()
    assert len(refs) == expect_solves and info["projection_retries"] == expect_solves - 1
    assert info["stopped"] == float(expect_stop) and info["projection_rejected"] == float(expect_stop)
    if expect_stop:
        assert v == pytest.approx(max(0.0, obs.robot[3] - 0.375))
    else:  # three different candidates (num_samples = 3) were projected
        assert len({r.tobytes() for r in refs}) == 3 and math.isfinite(v) and math.isfinite(w)


def test_retry_candidates_is_validated():
    with pytest.raises(ValueError, match="retry_candidates"):
        SoGuDiffPlanner(retry_candidates=-1)


@pytest.mark.parametrize("stop_accepted", [True, False])
def test_evasive_stop_projects_a_braking_reference_after_a_rejection(planner, monkeypatch, stop_accepted):
    """evasive_stop: after the candidate's projection is rejected, the braking reference is projected and,
    if accepted, followed instead of the controlled stop; otherwise the controlled stop as before."""
    import dataclasses

    from planners.sogudiff.projection.ocp import braking_reference

    sim = start_episode(planner, "evasive")
    obs = sim.observation()
    real_solve = planner.projection.solve
    refs = []

    def solve(ref, *args, **kwargs):  # the candidate is rejected; the braking reference as parametrised
        refs.append(np.array(ref))
        res = real_solve(ref, *args, **kwargs)
        ok = len(refs) == 2 and stop_accepted
        return dataclasses.replace(res, accepted=ok, reason="ok" if ok else "test")

    monkeypatch.setattr(planner.projection, "solve", solve)
    monkeypatch.setattr(planner, "evasive_stop", True)
    v, w = planner.act(obs)
    info = planner.step_info()
    assert len(refs) == 2
    np.testing.assert_allclose(refs[1], braking_reference(obs.robot[3], planner.projection.config))
    assert info["projection_rejected"] == 1.0
    assert info["evasive_stop"] == float(stop_accepted) and info["stopped"] == float(not stop_accepted)
    if not stop_accepted:
        assert v == pytest.approx(max(0.0, obs.robot[3] - 0.375))


@pytest.mark.parametrize("escape_found", [True, False])
def test_escape_fallback_after_a_rejection(planner, monkeypatch, escape_found):
    """escape_headings = H: a rejected step asks choose_escape (with the rejected result and H) and follows
    its plan if it returns one (counted as "escape"), else the controlled stop as before."""
    import dataclasses

    import planners.sogudiff.projection.escape as escape_mod

    sim = start_episode(planner, "escape")
    obs = sim.observation()
    real_solve = planner.projection.solve
    calls = []

    def solve(ref, *args, **kwargs):  # every projection rejected
        return dataclasses.replace(real_solve(ref, *args, **kwargs), accepted=False, reason="test")

    def fake_choose(projection, rejected, v0, w0, peds, cells, num_headings):
        calls.append((rejected.reason, num_headings))
        return dataclasses.replace(rejected, accepted=True, reason="escape") if escape_found else None

    monkeypatch.setattr(planner.projection, "solve", solve)
    monkeypatch.setattr(escape_mod, "choose_escape", fake_choose)
    monkeypatch.setattr(planner, "escape_headings", 6)
    v, w = planner.act(obs)
    info = planner.step_info()
    assert calls == [("test", 6)]
    assert info["projection_rejected"] == 1.0
    assert info["escape"] == float(escape_found) and info["stopped"] == float(not escape_found)
    if not escape_found:
        assert v == pytest.approx(max(0.0, obs.robot[3] - 0.375))
    monkeypatch.setattr(planner, "escape_headings", 0)  # off: choose_escape is not asked
    planner.act(obs)
    assert len(calls) == 1


def test_escape_headings_is_validated():
    for bad in (-1, 2.5, True):
        with pytest.raises(ValueError, match="escape_headings"):
            SoGuDiffPlanner(escape_headings=bad)


def test_deploy_config_is_the_paper_planner_with_both_safety_options():
    """``planner=sogudiff_deploy`` = ``planner=sogudiff`` + escape fallback + the 0.05 m acceptance, so its
    config hash equals the override form's (``+planner.escape_headings=8
    +planner.projection.max_penetration=0.05``), and rows computed either way are the same rows."""
    from hydra import compose, initialize
    from hydra.utils import instantiate
    from omegaconf import OmegaConf

    with initialize(version_base="1.3", config_path="../conf"):
        deploy = compose(config_name="evaluate", overrides=["planner=sogudiff_deploy"]).planner
        paper = compose(config_name="evaluate", overrides=["planner=sogudiff", "+planner.escape_headings=8",
                                                           "+planner.projection.max_penetration=0.05"]).planner
    assert OmegaConf.to_yaml(deploy) == OmegaConf.to_yaml(paper)
    built = instantiate(deploy, _convert_="all", num_samples=3, ddim_steps=5)
    assert built.escape_headings == 8
    assert built.projection.config.max_penetration == 0.05
    assert built.projection.config.clearance == 0.65  # everything else is the paper's


def test_braking_reference_known_values():
    from planners.sogudiff.projection.ocp import ProjectionConfig, braking_reference

    cfg = ProjectionConfig()
    ref = braking_reference(0.9, cfg)  # a = 1.5 m/s^2: stops after 0.6 s (node 12) at 0.27 m
    assert ref.shape == (cfg.num_nodes, 2) and np.all(ref[:, 1] == 0.0)
    assert ref[0, 0] == 0.0 and ref[1, 0] == pytest.approx(0.9 * 0.05 - 0.75 * 0.05 ** 2)
    assert ref[12, 0] == pytest.approx(0.27) and ref[-1, 0] == pytest.approx(0.27)
    assert np.all(np.diff(ref[:, 0]) >= 0)
    np.testing.assert_array_equal(braking_reference(0.0, cfg), 0.0)
    with pytest.raises(ValueError, match="v0"):
        braking_reference(float("nan"), cfg)


def test_goal_neutral_radius_samples_neutral_near_the_goal_only():
    """Within ``goal_neutral_radius`` of the goal a styled planner acts as the neutral one (same seed, same
    observation); farther away, or with the radius 0 (the paper), the style applies."""
    from planners.base import SceneInfo
    from envs.simulator import CrowdSim, SimConfig

    scene = get_scene("geometric_100", 50)
    obs = CrowdSim(scene, SimConfig()).observation()
    d = float(np.hypot(*(obs.goal - obs.position)))

    def first_action(**kw):
        p = SoGuDiffPlanner(num_samples=3, ddim_steps=5, **kw)
        p.reset(SceneInfo.from_scene(scene, SimConfig(), 0, 0))
        p.act(obs)
        return p.last_candidates()

    neutral = first_action()
    styled = dict(style=(0.0, -1.0, 0.0, 0.0))
    np.testing.assert_array_equal(first_action(goal_neutral_radius=d + 0.1, **styled), neutral)
    assert not np.array_equal(first_action(goal_neutral_radius=d - 0.1, **styled), neutral)
    assert not np.array_equal(first_action(**styled), neutral)
    for bad in (-1.0, float("nan"), True):
        with pytest.raises(ValueError, match="goal_neutral_radius"):
            SoGuDiffPlanner(goal_neutral_radius=bad)

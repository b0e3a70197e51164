import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from envs.crowd_env import ENV_ID, CrowdNavEnv, DiscreteUnicycleActions, RewardConfig, crowdnav_unicycle_actions
from tests.helpers import make_scene


def test_check_env_passes():
    env = CrowdNavEnv(suite="random_crowd")
    check_env(env, skip_render_check=True)


def test_registered_and_steps():
    env = gym.make(ENV_ID, suite="random_crowd")
    obs, info = env.reset(seed=3)
    assert set(obs) == {"robot", "goal", "pedestrians", "pedestrian_mask", "local_map"}
    assert obs["pedestrians"].shape == (10, 4) and obs["local_map"].shape == (50, 50)
    obs, r, term, trunc, info = env.step(np.array([0.5, 0.0], dtype=np.float32))
    assert "outcome" in info and isinstance(r, float)


def test_episode_ends_with_outcome_and_reward():
    env = CrowdNavEnv(suite="random_crowd")
    env.reset(seed=0, options={"scene": make_scene(goal=(2.0, 0.0))})
    total, done = 0.0, False
    while not done:
        _, r, term, trunc, info = env.step(np.array([1.0, 0.0]))
        total += r
        done = term or trunc
    assert info["outcome"] == "success" and total == pytest.approx(1.0)


def test_discrete_actions():
    acts = crowdnav_unicycle_actions()
    assert acts.shape == (81, 2) and tuple(acts[0]) == (0.0, 0.0)
    assert acts[1:, 0].max() == pytest.approx(1.0)
    assert np.abs(acts[1:, 1]).max() == pytest.approx(np.pi)  # pi/4 per 0.25 s step
    env = DiscreteUnicycleActions(CrowdNavEnv(suite="random_crowd"))
    env.reset(seed=1)
    env.step(40)
    with pytest.raises(ValueError):
        env.action(81)


def test_reward_discomfort_and_progress():
    from envs.simulator import StepResult
    from envs.types import Outcome
    rc = RewardConfig(progress_weight=0.5)
    r = rc(StepResult(Outcome.RUNNING, 0.1, False), 0.25, progress=0.2)
    assert r == pytest.approx((0.1 - 0.2) * 0.5 * 0.25 + 0.1)


def test_bad_suite_and_range():
    with pytest.raises(ValueError, match="known suites"):
        CrowdNavEnv(suite="nope")
    with pytest.raises(ValueError, match="index_range"):
        CrowdNavEnv(suite="random_crowd", index_range=(0, 501))

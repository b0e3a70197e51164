"""CADRL / LSTM-RL / SARL / RGL: rotated state, lookahead, networks, training and the planner."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch
from omegaconf import OmegaConf

from baselines.value_rl.networks import MODELS, build_value_network
from baselines.value_rl.state import (discounted_returns, lookahead_rewards, observation_humans, rotate_joint_state,
                                      step_discount)
from envs.crowd_env import RewardConfig, crowdnav_unicycle_actions
from envs.robot import step_commands
from envs.scenarios import get_scene
from envs.simulator import CrowdSim, SimConfig
from envs.types import RobotLimits


def test_rotated_state_known_values():
    # robot at the origin heading +y at 0.5 m/s, goal 4 m up: the goal frame's x-axis is world +y
    robot = np.array([[0.0, 0.0, math.pi / 2, 0.5, 0.0]])
    human = np.array([[[1.0, 2.0, 0.0, -1.0]]])  # 2 m ahead, 1 m to the right, walking towards the robot
    s, p = rotate_joint_state(robot, np.array([0.0, 4.0]), human, np.array([0.3]), 0.25, 1.0)
    np.testing.assert_allclose(s[0], [4.0, 1.0, 0.0, 0.25, 0.5, 0.0], atol=1e-6)
    # in the goal frame: ahead = +x, right = -y; the human walks along -x
    np.testing.assert_allclose(p[0, 0, 6:], [2.0, -1.0, -1.0, 0.0, 0.3, math.sqrt(5), 0.55], atol=1e-6)
    np.testing.assert_allclose(p[0, 0, :6], s[0], atol=1e-6)


def test_discounted_returns_and_discount():
    g = step_discount(0.9, 0.25, 1.0)
    assert g == pytest.approx(0.9 ** 0.25)
    np.testing.assert_allclose(discounted_returns(np.array([0.0, -0.1, 1.0]), g), [-0.1 * g + g * g, -0.1 + g, 1.0])


def test_lookahead_kinematics_match_the_simulator():
    scene = get_scene("random_crowd", 3)
    sim = CrowdSim(scene, SimConfig())
    actions = crowdnav_unicycle_actions()
    rng = np.random.default_rng(0)
    for _ in range(12):
        a = actions[rng.integers(0, actions.shape[0])]
        predicted = step_commands(sim.robot, a[None, :], 0.25, RobotLimits())[0]
        sim.step(float(a[0]), float(a[1]))
        np.testing.assert_allclose(predicted, sim.robot, atol=1e-9)
        if sim.done:
            break


def test_lookahead_rewards_collision_goal_discomfort():
    robot = np.array([0.0, 0.0, 0.0, 1.0, 0.0])
    nxt = np.array([[0.25, 0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.1, 0.0, 0.0, 0.0]])
    humans = np.array([[0.9, 0.0, -1.0, 0.0], [0.0, 0.0, 0.0, 0.0]])  # walks into the robot's path
    mask = np.array([True, False])
    r, term = lookahead_rewards(robot, nxt, humans, np.array([0.25, 0.25]), mask, np.array([5.0, 0.0]), 0.25, 0.25,
                                0.25, RewardConfig())
    # action 0 meets the pedestrian (0.25 + 0.25 > 0.9 - 0.25 - 0.25 ... swept clearance < 0): collision
    assert r[0] == -0.25 and term[0]
    # standing still: clearance 0.9 - 0.25 - 0.5 = 0.15 < 0.2 -> discomfort (0.15 - 0.2) * 0.5 * 0.25
    assert r[1] == pytest.approx((0.15 - 0.2) * 0.5 * 0.25) and not term[1]
    r2, term2 = lookahead_rewards(robot, np.array([[4.9, 0.0, 0.0, 1.0, 0.0]]), humans, np.array([0.25, 0.25]),
                                  np.array([False, False]), np.array([5.0, 0.0]), 0.25, 0.25, 0.25, RewardConfig())
    assert r2[0] == 1.0 and term2[0]


def test_empty_view_gets_one_far_virtual_pedestrian():
    scene = get_scene("random_crowd", 0).replace(ped_positions=np.zeros((0, 2)), ped_velocities=np.zeros((0, 2)),
                                                 ped_goals=np.zeros((0, 2)), ped_pref_speeds=np.zeros(0),
                                                 ped_radii=np.zeros(0), ped_group_ids=np.zeros(0, int))
    obs = CrowdSim(scene, SimConfig()).observation()
    humans, radii, mask = observation_humans(obs, 10)
    assert mask.sum() == 1 and np.hypot(*(humans[0, :2] - obs.robot[:2])) == pytest.approx(15.0)


@pytest.mark.parametrize("model", MODELS)
def test_networks_ignore_padding_and_order(model):
    torch.manual_seed(0)
    net = build_value_network(model)
    s = torch.randn(4, 6)
    p = torch.randn(4, 5, 13)
    p[..., 11] = torch.rand(4, 5) * 5 + 0.1  # distances (LSTM-RL sorts by them)
    mask = torch.tensor([[1, 1, 1, 0, 0], [1, 0, 0, 0, 0], [1, 1, 1, 1, 1], [1, 1, 0, 0, 0]], dtype=torch.bool)
    v = net(s, p, mask)
    assert v.shape == (4,) and torch.isfinite(v).all()
    q = p.clone()
    q[~mask] = 123.0  # what the padded rows hold does not matter
    torch.testing.assert_close(net(s, q, mask), v)
    perm = torch.tensor([2, 0, 1, 3, 4])  # nor the order of the real pedestrians (row 0: three real ones)
    torch.testing.assert_close(net(s[:1], p[:1, perm], mask[:1, perm]), v[:1], rtol=1e-5, atol=1e-6)


def test_unknown_model_is_rejected():
    with pytest.raises(ValueError, match="allowed"):
        build_value_network("sarl2")


def _tiny_cfg(tmp_path, model="sarl"):
    cfg = OmegaConf.load("conf/train_value.yaml")
    cfg.model = model
    cfg.out_dir = str(tmp_path / model)
    cfg.il.episodes, cfg.il.epochs = 6, 1
    cfg.rl.episodes, cfg.rl.train_batches, cfg.rl.batch_size = 4, 2, 16
    cfg.val_episodes, cfg.val_every, cfg.save_every = 2, 2, 2
    return cfg


def test_training_writes_a_checkpoint_that_the_planner_loads_and_resumes(tmp_path, capsys):
    from baselines.value_rl.planner import ValueNetworkPlanner
    from baselines.value_rl.train import train
    from bench.runner import run_episodes

    cfg = _tiny_cfg(tmp_path)
    best = train(cfg)
    assert set(best) >= {"val_sr", "val_cr", "val_return"}
    ckpt = tmp_path / "sarl" / "best.pt"
    assert ckpt.exists() and (tmp_path / "sarl" / "state.pt").exists()
    import pandas as pd

    log = pd.read_csv(tmp_path / "sarl" / "log.csv")
    assert set(log["stage"]) == {"il", "val"} and log.loc[log["stage"] == "val", "val_sr"].notna().all()
    assert "resuming" not in capsys.readouterr().err
    # resume: more episodes continue from the saved state, after the 4 already run
    cfg.rl.episodes = 6
    train(cfg)
    err = capsys.readouterr().err
    assert "resuming" in err and "at episode 4" in err
    assert torch.load(tmp_path / "sarl" / "state.pt", weights_only=False)["episode"] == 6
    # a changed config in the same out_dir is refused
    cfg.policy.gamma = 0.8
    with pytest.raises(ValueError, match="another config"):
        train(cfg)
    planner = ValueNetworkPlanner(model="sarl", checkpoint=str(ckpt))
    logs = [log for log, _ in run_episodes(planner, [get_scene("random_crowd", i) for i in range(3)], batch_size=3)]
    assert len(logs) == 3 and all(log.outcome.value in ("success", "timeout", "collision") for log in logs)


def test_training_rejects_bad_keys(tmp_path):
    from baselines.value_rl.train import train

    cfg = _tiny_cfg(tmp_path)
    cfg.rl.epsilon_start = 1.5
    with pytest.raises(ValueError, match="rl.epsilon_start"):
        train(cfg)
    cfg = _tiny_cfg(tmp_path)
    cfg.model = "dqn"
    with pytest.raises(ValueError, match="allowed"):
        train(cfg)


def test_planner_rejects_a_checkpoint_of_another_model(tmp_path):
    from baselines.value_rl.planner import ValueNetworkPlanner

    net = build_value_network("cadrl")
    path = tmp_path / "x.pt"
    torch.save({"model": "cadrl", "state_dict": net.state_dict(), "config": {}}, path)
    with pytest.raises(ValueError, match="cadrl"):
        ValueNetworkPlanner(model="sarl", checkpoint=str(path))
    with pytest.raises(FileNotFoundError, match="train"):
        ValueNetworkPlanner(model="sarl", checkpoint=str(tmp_path / "missing.pt"))


@pytest.mark.parametrize("model", MODELS)
def test_shipped_checkpoint_drives_random_crowd_episodes(model):
    """Every shipped value network loads by name and reaches the goal in most of four test scenes."""
    from baselines.value_rl.planner import ValueNetworkPlanner
    from bench.runner import run_episodes

    planner = ValueNetworkPlanner(model=model)
    scenes = [get_scene("random_crowd", i) for i in range(4)]
    outcomes = [log.outcome.value for log, _ in run_episodes(planner, scenes, batch_size=4)]
    assert outcomes.count("success") >= 3, outcomes

"""The style gate (planners/sogudiff/style_gate.py): known answers of the window test and of the gated
axes, and the planner sampling a gated axis at 0 where no pedestrian is near enough for it to matter."""

import dataclasses

import numpy as np
import pytest

from envs.types import Observation
from planners.sogudiff.expert.constants import D_SOC, T_LOOK
from planners.sogudiff.style_gate import (GATE_RADIUS, R_GROUP, gate_style, social_window_times,
                                          window_distance)


def obs_with(peds, mask=None, heading=0.3):
    """Robot at (1, 2) (its heading and speed do not enter the test); ``peds`` rows (x, y, vx, vy)."""
    rows = np.zeros((10, 4))
    peds = np.asarray(peds, dtype=float).reshape(-1, 4)
    rows[:len(peds)] = peds
    m = np.zeros(10, dtype=bool)
    m[:len(peds)] = True if mask is None else mask
    return Observation(robot=np.array([1.0, 2.0, heading, 0.8, 0.0]), goal=np.array([9.0, 2.0]), pedestrians=rows,
                       pedestrian_mask=m, local_map=np.zeros((50, 50), np.float32), time=0.0)


def test_the_window_is_the_expert_look_ahead_on_its_plan_grid():
    t = social_window_times()
    assert t[0] == 0.0 and t[-1] == pytest.approx(2.70) and len(t) == 55
    assert t[-1] <= T_LOOK < t[-1] + 0.05 and D_SOC == pytest.approx(3.66)


def test_oncoming_pedestrian_enters_the_window_by_reach_plus_walk():
    """Head-on at 1.3 m/s, v_max = 1: the gap left at t = 2.70 s is d - 2.3 * 2.70 = d - 6.21 m."""
    at = lambda d: obs_with([[1.0 + d, 2.0, -1.3, 0.0]])  # noqa: E731
    assert (window_distance([at(9.8), at(9.9)], v_max=1.0) < D_SOC).tolist() == [True, False]
    # with the robot standing (v_max = 0) only the pedestrian's walk counts: 9.8 - 3.51 = 6.29 m
    assert not (window_distance([at(9.8)], v_max=0.0) < D_SOC)[0]


def test_a_pedestrian_walking_away_faster_than_the_robot_leaves_the_window():
    """Walking away at 1.3 m/s from a robot that can drive 1 m/s: the gap grows, so its minimum is now."""
    away = lambda d: obs_with([[1.0 + d, 2.0, 1.3, 0.0]])  # noqa: E731
    assert (window_distance([away(3.6), away(3.7)], v_max=1.0) < D_SOC).tolist() == [True, False]
    # a pedestrian walking past sideways at 5 m is reachable: sqrt(25 + (1.3 t)^2) - t < 3.66 at t = 2.70
    side = obs_with([[1.0, 7.0, 1.3, 0.0]])
    assert np.sqrt(25 + (1.3 * 2.7) ** 2) - 2.7 < D_SOC and (window_distance([side], v_max=1.0) < D_SOC)[0]


def test_each_gated_axis_has_its_radius_and_yield_is_never_gated():
    """prox and pass at D_soc; group at sqrt(3.66^2 + ((3.66 + 0.67 * 2.73) / 2)^2) = 4.58 m; yield kept."""
    assert GATE_RADIUS == {"prox": D_SOC, "pass": D_SOC, "group": R_GROUP}
    assert R_GROUP == pytest.approx(np.hypot(3.66, (3.66 + 0.67 * 3.66 / 1.34) / 2), abs=0.01)
    assert R_GROUP == pytest.approx(4.58, abs=0.01)
    standing = lambda d: obs_with([[1.0 + d, 2.0, 0.0, 0.0]])  # noqa: E731  window distance d - 2.70 (v_max 1)
    obs = [standing(2.70 + 3.0), standing(2.70 + 4.0), standing(2.70 + 5.0)]
    np.testing.assert_allclose(window_distance(obs, 1.0), [3.0, 4.0, 5.0])
    style = np.tile([0.5, -1.0, 1.0, 1.0], (3, 1))
    np.testing.assert_array_equal(gate_style(style, obs, 1.0), [[0.5, -1.0, 1.0, 1.0],   # within every radius
                                                                [0.0, 0.0, 1.0, 1.0],    # beyond D_soc
                                                                [0.0, 0.0, 1.0, 0.0]])   # beyond R_group too
    assert window_distance([obs_with([])], 1.0)[0] == np.inf


def test_padded_and_masked_rows_and_empty_scenes_are_outside():
    empty = obs_with([])
    masked = obs_with([[1.5, 2.0, 0.0, 0.0]], mask=[False])
    near = obs_with([[1.5, 2.0, 0.0, 0.0]])
    assert (window_distance([empty, masked, near], v_max=1.0) < D_SOC).tolist() == [False, False, True]
    for bad in (-1.0, float("nan")):
        with pytest.raises(ValueError, match="v_max"):
            window_distance([near], v_max=bad)


@pytest.mark.parametrize("gate", [False, True])
def test_the_planner_samples_neutral_only_where_the_window_is_empty(gate):
    """Same seed and observation: with the gate, a pass-styled planner acts as the neutral one when every
    pedestrian is out of reach, and keeps its style when one is near; a yield style always applies; without
    the gate every style always applies."""
    from envs.scenarios import get_scene
    from envs.simulator import CrowdSim, SimConfig
    from planners.base import SceneInfo
    from planners.sogudiff.planner import DEFAULT_CHECKPOINT, SoGuDiffPlanner

    if not DEFAULT_CHECKPOINT.exists():
        pytest.skip("no shipped checkpoint")
    scene = get_scene("geometric_100", 50)
    obs = CrowdSim(scene, SimConfig()).observation()
    far = dataclasses.replace(obs, pedestrians=obs.pedestrians.copy())
    far.pedestrians[:, :2] += 100.0
    assert (window_distance([obs], 1.0) < D_SOC)[0] and not (window_distance([far], 1.0) < D_SOC)[0]

    def candidates(o, **kw):
        p = SoGuDiffPlanner(num_samples=3, ddim_steps=5, **kw)
        p.reset(SceneInfo.from_scene(scene, SimConfig(), 0, 0))
        p.act(o)
        return p.last_candidates()

    styled = dict(style=(0.0, -1.0, 0.0, 0.0), style_gate=gate)
    assert np.array_equal(candidates(far, **styled), candidates(far)) == gate
    assert not np.array_equal(candidates(obs, **styled), candidates(obs))
    assert not np.array_equal(candidates(far, style=(0.0, 0.0, 1.0, 0.0), style_gate=gate), candidates(far))
    with pytest.raises(ValueError, match="style_gate"):
        SoGuDiffPlanner(style_gate="yes")


def test_gated_config_is_the_paper_planner_with_the_goal_radius_and_the_gate():
    """``planner=sogudiff_gated`` = ``planner=sogudiff`` + ``goal_neutral_radius=1.0`` + ``style_gate=true``: the
    same config as the override form, so rows computed either way are the same rows."""
    from hydra import compose, initialize
    from omegaconf import OmegaConf

    with initialize(version_base="1.3", config_path="../conf"):
        gated = compose(config_name="evaluate", overrides=["planner=sogudiff_gated"]).planner
        paper = compose(config_name="evaluate", overrides=["planner=sogudiff", "+planner.goal_neutral_radius=1.0",
                                                           "+planner.style_gate=true"]).planner
    assert OmegaConf.to_yaml(gated) == OmegaConf.to_yaml(paper)
    assert gated.style_gate is True and gated.goal_neutral_radius == 1.0

"""Known-answer tests of the SoGuDiff candidate selector."""

import numpy as np
import pytest

from planners.sogudiff.selector import SelectorConfig, candidate_terms, select, select_batch

T = 32
DT = 0.05


def straight(speed=0.8, heading=0.0, lateral=0.0):
    """Constant-speed line; ``lateral`` adds a sideways offset rising smoothly to ``lateral`` at the end."""
    t = np.arange(T) * DT
    side = lateral * np.sin(0.5 * np.pi * t / t[-1])
    return np.stack([speed * t * np.cos(heading), speed * t * np.sin(heading) + side], axis=1)


def test_known_reward_of_a_straight_candidate():
    cand = np.stack([np.arange(T) * 0.04, np.zeros(T)], axis=1)[None]  # 0.04 m per step along +x
    idx, rew, safe = select(cand, np.array([10.0, 0.0]))
    progress = 31 * 0.04
    goal = progress + 0.5 * progress / 31
    effort = 0.04 ** 2
    assert idx == 0 and safe[0]
    assert rew[0] == pytest.approx(5 * goal - 0.5 * effort, abs=1e-12)


def test_known_collision_and_smoothness_terms():
    still = np.zeros((1, 1, T, 2))
    peds = np.array([[[0.5, 0.0, 0.0, 0.0]]])
    terms = candidate_terms(still, np.array([[1.0, 0.0]]), peds, np.ones((1, 1), bool), np.zeros((1, 0, 2)),
                            np.zeros((1, 0), bool))
    assert terms["c_dyn"][0, 0] == pytest.approx(T * 0.15 ** 2)
    # a zig-zag: every second difference has norm 2 * 0.1 -> (0.04) ** 1.5
    zig = np.zeros((1, 1, T, 2))
    zig[0, 0, :, 1] = 0.05 * (-1.0) ** np.arange(T)
    terms = candidate_terms(zig, np.array([[1.0, 0.0]]), np.zeros((1, 0, 4)), np.zeros((1, 0), bool),
                            np.zeros((1, 0, 2)), np.zeros((1, 0), bool))
    assert terms["smooth"][0, 0] == pytest.approx((0.2 ** 2) ** 1.5)
    assert terms["effort"][0, 0] == pytest.approx(3 * 0.1 ** 2)


def test_moving_pedestrian_is_predicted_at_constant_velocity():
    cand = np.zeros((1, T, 2))
    # passes through the origin at t = 1.0 s (index 20), otherwise far
    peds = np.array([[-1.0, 0.0, 1.0, 0.0]])
    _, _, safe = select(cand, np.array([1.0, 0.0]), peds)
    assert not safe[0]
    terms = candidate_terms(cand[None], np.array([[1.0, 0.0]]), peds[None], np.ones((1, 1), bool),
                            np.zeros((1, 0, 2)), np.zeros((1, 0), bool))
    d = np.abs(-1.0 + np.arange(T) * DT)
    assert terms["c_dyn"][0, 0] == pytest.approx(np.sum(np.maximum(0.65 - d, 0) ** 2))


def test_safe_beats_unsafe():
    goal = np.array([3.0, 0.0])
    direct = straight(0.9)
    detour = straight(0.8, lateral=0.9)
    peds = np.array([[1.0, 0.0, 0.0, 0.0]])  # on the direct path
    idx, rew, safe = select(np.stack([direct, detour]), goal, peds)
    assert list(safe) == [False, True]
    assert idx == 1
    # without the pedestrian the direct one wins
    idx2, rew2, _ = select(np.stack([direct, detour]), goal)
    assert idx2 == 0 and rew2[0] > rew2[1]


def test_goal_ward_beats_away():
    goal = np.array([0.0, 4.0])
    toward = straight(0.8, heading=np.pi / 2)
    away = straight(0.8, heading=-np.pi / 2)
    idx, rew, safe = select(np.stack([away, toward]), goal)
    assert safe.all() and idx == 1 and rew[1] > rew[0]


def test_no_safe_candidate_gives_the_best_overall():
    goal = np.array([3.0, 0.0])
    cands = np.stack([straight(0.8), straight(0.8, lateral=0.3), straight(0.8, lateral=-0.1)])
    peds = np.array([[0.6, 0.2, 0.0, 0.0], [0.6, -0.2, 0.0, 0.0], [0.9, 0.5, 0.0, 0.0]])
    idx, rew, safe = select(cands, goal, peds)
    assert not safe.any()
    assert idx == int(np.argmax(rew))


def test_static_cells_use_the_20_nearest_within_5m():
    cand = np.zeros((1, T, 2))
    near = np.array([[0.3, 0.0]])
    far = np.array([[6.0, 0.0]])
    _, _, safe = select(cand, np.array([1.0, 0.0]), static_cells=far)
    assert safe[0]  # beyond 5 m: ignored (and out of reach anyway)
    cfg = SelectorConfig(safety_radius=7.0)  # make every cell count if it is used
    _, r_far, _ = select(cand, np.array([1.0, 0.0]), static_cells=far, config=cfg)
    _, r_none, _ = select(cand, np.array([1.0, 0.0]), config=cfg)
    assert r_far[0] == r_none[0]
    # 25 cells at 1 m, 2 m, ...: only the 20 nearest count
    cells = np.stack([np.linspace(0.1, 2.5, 25), np.zeros(25)], axis=1)
    t_all = candidate_terms(cand[None], np.array([[1.0, 0.0]]), np.zeros((1, 0, 4)), np.zeros((1, 0), bool),
                            cells[None], np.ones((1, 25), bool))
    expect = T * np.sum(np.maximum(0.65 - cells[:20, 0], 0) ** 2)
    assert t_all["c_static"][0, 0] == pytest.approx(expect)
    _, _, safe = select(cand, np.array([1.0, 0.0]), static_cells=near)
    assert not safe[0]


def test_batch_matches_single_episode_calls():
    rng = np.random.default_rng(3)
    B, N, M = 3, 5, 4
    cands = rng.normal(0, 0.5, size=(B, N, T, 2)).cumsum(axis=2) * 0.1
    goals = rng.uniform(-3, 3, size=(B, 2))
    peds = rng.uniform(-1, 1, size=(B, M, 4))
    pmask = rng.random((B, M)) < 0.7
    cells = rng.uniform(-1, 1, size=(B, 6, 2))
    cmask = rng.random((B, 6)) < 0.5
    idx, rew, safe = select_batch(cands, goals, peds, pmask, cells, cmask)
    for b in range(B):
        i1, r1, s1 = select(cands[b], goals[b], peds[b][pmask[b]], cells[b][cmask[b]])
        assert i1 == idx[b]
        np.testing.assert_allclose(r1, rew[b])
        np.testing.assert_array_equal(s1, safe[b])


def test_bad_input_is_rejected():
    with pytest.raises(ValueError, match="candidates"):
        select(np.zeros((5, 32)), np.zeros(2))
    with pytest.raises(ValueError, match="goal_ego"):
        select(np.zeros((5, 32, 2)), np.zeros(3))
    with pytest.raises(ValueError, match="pedestrians_ego"):
        select(np.zeros((5, 32, 2)), np.zeros(2), np.zeros((2, 3)))
    with pytest.raises(ValueError, match="non-finite"):
        select(np.full((1, 32, 2), np.nan), np.zeros(2))
    with pytest.raises(ValueError, match="safety_radius"):
        SelectorConfig(safety_radius=0.0)

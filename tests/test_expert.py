"""Tests of the SoGuDiff sampling expert (planners/sogudiff/expert/sampling.py)."""

import dataclasses

import numpy as np
import pytest

from planners.sogudiff.expert import cost as C
from planners.sogudiff.expert.sampling import (BUDGETS, ExpertBudget, SamplingExpert, brake_controls, control_pool,
                                               get_budget)

# a small budget keeps the tests fast; the algorithm is the same
SMALL = dataclasses.replace(BUDGETS["default"], n_uniform=128, n_ar=256, n_soft=63, n_presort=256, n_seeds=3,
                            n_iters=3, n_samples=96)
HEAD_ON = np.array([[3.5, 0.0, -0.8, 0.0]])
CROWD = np.array([[1.5, 0.4, -0.6, 0.0], [2.2, -0.8, -0.4, 0.3], [1.0, 1.2, 0.2, -0.5], [2.8, 0.1, -1.0, 0.0],
                  [0.9, -1.0, 0.3, 0.4]])


def corridor_map():
    occ = np.zeros((50, 50))
    occ[15, :] = 1  # wall at y = -2.0
    occ[35, :] = 1  # wall at y = +2.0
    occ[15:35, 40] = 1  # end wall at x = 3.0, with a gap
    occ[22:28, 40] = 0
    return occ


def check_modes_feasible(res, x0, peds, occ):
    for m in res.modes:
        assert m.traj_full.shape == (32, 5) and m.controls.shape == (32, 2)
        np.testing.assert_allclose(m.traj_full[0], x0)
        s = C.rollout(x0, m.controls[None])
        np.testing.assert_allclose(s[0, :-1], m.traj_full[1:], atol=1e-12)
        np.testing.assert_allclose(s[0, -1], m.final_state, atol=1e-12)
        assert np.abs(m.controls[:, 0]).max() <= C.A_MAX + 1e-12
        assert np.abs(m.controls[:, 1]).max() <= C.ALPHA_MAX + 1e-12
        assert C.hard_feasible(s, peds, occ)[0]
        assert C.min_ped_distance(s, peds)[0] >= 0.5
        assert np.isfinite(m.cost)


def test_budgets():
    p = get_budget("paper")
    assert p.n_pool == 18433 and (p.n_uniform, p.n_ar, p.n_soft) == (4096, 12288, 2048)
    assert (p.n_presort, p.n_seeds, p.n_iters, p.n_samples) == (4096, 8, 12, 2048)
    assert p.noise == (0.8, 2.0) and p.decay == 0.92 and p.elite_frac == 0.10 and p.mode_sep == 0.5
    assert p.n_rollouts == 18433 + 8 * 12 * 2048
    assert get_budget("default").n_pool < p.n_pool


def test_bad_budget_key_raises():
    with pytest.raises(ValueError, match="allowed"):
        get_budget("huge")
    with pytest.raises(ValueError, match="allowed"):
        SamplingExpert("huge")
    with pytest.raises(ValueError, match="n_seeds"):
        ExpertBudget(n_seeds=0)


@pytest.mark.parametrize("kw", [dict(style=[0, 1.5, 0, 0]), dict(style=[0, 0]), dict(v0=2.0), dict(w0=np.nan),
                                dict(goal_ego=[1.0]), dict(peds_ego=np.zeros((2, 3))),
                                dict(occupancy_ego=np.zeros((10, 10))), dict(rng_seed=-1)])
def test_bad_inputs_raise(kw):
    args = dict(v0=0.5, w0=0.0, goal_ego=[3.0, 0.0], peds_ego=HEAD_ON, occupancy_ego=None, style=[0, 0, 0, 0])
    args.update(kw)
    with pytest.raises(ValueError):
        SamplingExpert(SMALL).plan(**args)


def test_control_pool_shapes_and_brake():
    b = SMALL
    pool = control_pool(b, np.random.default_rng(0), 0.8, 1.0)
    assert pool.shape == (b.n_pool, 32, 2)
    assert np.abs(pool[..., 0]).max() <= C.A_MAX and np.abs(pool[..., 1]).max() <= C.ALPHA_MAX
    soft = pool[b.n_uniform + b.n_ar:b.n_uniform + b.n_ar + b.n_soft]
    assert np.abs(soft[:, :4]).max() <= 0.2 * C.ALPHA_MAX + 1e-12
    np.testing.assert_array_equal(pool[-1], brake_controls(0.8, 1.0))
    s = C.rollout([0, 0, 0, 0.8, 1.0], pool[-1:])
    assert s[0, -1, 3] == 0.0 and abs(s[0, -1, 4]) < 1e-12  # stopped and not turning


def test_expert_respects_hard_constraints_open_and_map():
    ex = SamplingExpert(SMALL, seed=1)
    for style in ([0, 0, 0, 0], [1, 1, 1, 1], [-1, -1, -1, -1]):
        r = ex.plan(0.6, 0.3, [4.0, 0.5], CROWD, None, style, rng_seed=2)
        assert not r.stopping_optimal
        check_modes_feasible(r, np.array([0, 0, 0, 0.6, 0.3]), CROWD, None)
    occ = corridor_map()
    r = ex.plan(0.6, 0.0, [4.5, 0.0], HEAD_ON + [[0, 0.6, 0, 0]], occ, [0, 1, 0, 0], rng_seed=3)
    check_modes_feasible(r, np.array([0, 0, 0, 0.6, 0.0]), HEAD_ON + [[0, 0.6, 0, 0]], occ)
    assert len(r.modes) >= 1 and r.best == 0
    assert all(r.modes[0].cost <= m.cost <= r.modes[0].cost + SMALL.mode_tol for m in r.modes)


def test_infeasible_scene_returns_brake_with_stopping_flag():
    ang = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    ring = np.c_[0.8 * np.cos(ang), 0.8 * np.sin(ang), -1.0 * np.cos(ang), -1.0 * np.sin(ang)]  # closing in
    r = SamplingExpert(SMALL).plan(0.5, 0.5, [3.0, 0.0], ring, None, [0, 0, 0, 0], rng_seed=0)
    assert r.stopping_optimal and len(r.modes) == 1
    m = r.modes[0]
    assert m.is_brake and np.isinf(m.cost)
    np.testing.assert_array_equal(m.controls, brake_controls(0.5, 0.5))


def test_stopping_optimal_when_brake_wins():
    # at the goal and at rest: any motion increases the distance, so standing still is optimal
    r = SamplingExpert(SMALL).plan(0.0, 0.0, [0.0, 0.0], None, None, [0, 0, 0, 0], rng_seed=0)
    assert r.stopping_optimal and r.modes[0].is_brake and np.isfinite(r.modes[0].cost)
    assert r.modes[0].cost == pytest.approx(1.0)


def test_determinism_and_plan_styles_consistency():
    ex = SamplingExpert(SMALL, seed=7)
    styles = [[0, 0, 0, 0], [0.5, -1, 0.2, 0]]
    a = ex.plan(0.6, 0.0, [5.0, 0.0], CROWD, None, styles[1], rng_seed=11)
    b = SamplingExpert(SMALL, seed=7).plan(0.6, 0.0, [5.0, 0.0], CROWD, None, styles[1], rng_seed=11)
    c = ex.plan_styles(0.6, 0.0, [5.0, 0.0], CROWD, None, styles, rng_seed=11)[1]
    for other in (b, c):
        assert len(a.modes) == len(other.modes)
        for ma, mb in zip(a.modes, other.modes):
            np.testing.assert_array_equal(ma.controls, mb.controls)
            assert ma.cost == mb.cost
    d = ex.plan(0.6, 0.0, [5.0, 0.0], CROWD, None, styles[1], rng_seed=12)
    assert not np.array_equal(a.modes[0].controls, d.modes[0].controls)


def test_pass_axis_selects_the_side():
    ex = SamplingExpert("default")
    ped = np.array([[3.0, 0.0, -0.8, 0.0]])
    right = ex.plan(0.6, 0.0, [6.0, 0.0], ped, None, [0, 1, 0, 0], rng_seed=0).best_mode
    left = ex.plan(0.6, 0.0, [6.0, 0.0], ped, None, [0, -1, 0, 0], rng_seed=0).best_mode
    # right-hand convention: the robot veers to its right (-y), left-hand to +y
    assert right.final_state[1] < -0.2 and left.final_state[1] > 0.2
    both = np.stack([right.traj_full[1:], left.traj_full[1:]])
    side = C.social_terms(both, ped, [0, 1, 0, 0])["side"]
    assert side[0] < side[1]


def test_ped_mask_drops_padded_rows():
    padded = np.zeros((4, 4))
    padded[0] = HEAD_ON[0]
    ex = SamplingExpert(SMALL)
    a = ex.plan(0.6, 0.0, [5.0, 0.0], padded, None, [0, 0, 0, 0], rng_seed=0,
                ped_mask=[True, False, False, False])
    b = ex.plan(0.6, 0.0, [5.0, 0.0], HEAD_ON, None, [0, 0, 0, 0], rng_seed=0)
    np.testing.assert_array_equal(a.modes[0].controls, b.modes[0].controls)
    with pytest.raises(ValueError, match="ped_mask"):
        ex.plan(0.6, 0.0, [5.0, 0.0], padded, None, [0, 0, 0, 0], ped_mask=[True])


def test_expert_side_check_flips_on_clean_head_on_scenes():
    from bench.diagnostics.expert_side import side_flips

    r = side_flips("geometric_100", 58, 64)  # six passing scenes of the subset
    assert r["scenes"] >= 2 and r["flips"] >= r["scenes"] - 1
    assert r["mean_side_plus"] > 0 > r["mean_side_minus"]
    with pytest.raises(ValueError, match="unbounded"):
        side_flips("training")


def test_expert_axes_check_measures_the_group_label():
    from bench.diagnostics.expert_axes import axis_response, summary

    r = axis_response("group", "group_encounters", 0, 8)  # every scene of this stream is a group scene
    assert len(r["indices"]) >= 6 and r["values"].shape == (len(r["indices"]), 3)
    assert r["values"][:, 2].mean() > r["values"][:, 0].mean()  # group +1 keeps a wider gap than -1
    assert "group_gap" in summary(r)
    with pytest.raises(ValueError, match="allowed"):
        axis_response("pass", "geometric_100")
    with pytest.raises(ValueError, match="no categories"):
        axis_response("yield", "random_crowd")


def test_passing_side_known_answers_for_head_on_and_overtaking():
    """Straight candidates at y = +-0.8 m past a walker: +1 when the robot is on the walker's left."""
    from bench.diagnostics.openloop import passing_side

    x = np.linspace(0.0, 3.1, 32)
    left_of_line, right_of_line = (np.stack([x, np.full(32, y)], axis=1) for y in (0.8, -0.8))
    obst = np.zeros((10, 4))
    mask = np.zeros(10, dtype=bool)
    obst[0], mask[0] = [1.0, 0.0, 0.5, 0.0], True  # ahead, walking the robot's way: its left is +y
    assert passing_side(left_of_line[None], obst, mask, "ahead") == 1.0
    assert passing_side(right_of_line[None], obst, mask, "ahead") == -1.0
    assert passing_side(np.stack([left_of_line, right_of_line]), obst, mask, "ahead") == 0.0
    assert passing_side(left_of_line[None], obst, mask, "oncoming") is None
    obst[1], mask[1] = [4.0, 0.0, -1.0, 0.0], True  # oncoming: its left is -y
    assert passing_side(right_of_line[None], obst, mask, "oncoming") == 1.0
    with pytest.raises(ValueError, match="encounter"):
        passing_side(left_of_line[None], obst, mask, "behind")

"""Known-answer tests of the SoGuDiff expert objective (planners/sogudiff/expert/cost.py)."""

import math

import numpy as np
import pytest

from planners.sogudiff.expert import cost as C
from planners.sogudiff.expert import fields

X0 = np.array([0.0, 0.0, 0.0, 0.6, 0.0])


def straight(v=0.6, B=1, H=C.HORIZON):
    """Constant-speed straight-line states from the origin (zero controls)."""
    return C.rollout([0, 0, 0, v, 0], np.zeros((B, H, 2)))


def shifted(states, dy):
    s = states.copy()
    s[:, :, 1] += dy
    return s


# ---------------------------------------------------------------------------- constants / ladder
def test_constants():
    assert C.K_TAIL == 23 and C.HORIZON + C.K_TAIL == 55
    assert C.PROG_MAX == pytest.approx(26.4)
    assert C.JERK_MAX == pytest.approx(60.0) and C.AJERK_MAX == pytest.approx(125.66, abs=0.01)
    assert C.W_ZONE == pytest.approx(0.72) and C.T_LOOK == pytest.approx(2.731, abs=1e-3)


@pytest.mark.parametrize("s, d", [(-1, 0.50), (-0.5, 0.78), (0, 1.22), (0.5, 2.11), (1, 3.66)])
def test_hall_ladder(s, d):
    assert C.hall_distance(s) == pytest.approx(d, abs=0.005)
    assert C.anticipation_time(s) == pytest.approx(C.hall_distance(s) / 1.34)


def test_hall_ladder_clips_and_vectorises():
    np.testing.assert_allclose(C.hall_distance(np.array([-3.0, 3.0])), [0.5, 3.66], atol=1e-9)


@pytest.mark.parametrize("bad", [[2, 0, 0, 0], [0, 0, 0], [0, np.nan, 0, 0], {"speed": 1}])
def test_bad_style_raises(bad):
    with pytest.raises(ValueError):
        C.social_terms(straight(), np.zeros((0, 4)), bad)


# ---------------------------------------------------------------------------- rollout
def test_rollout_known_answers():
    s = straight(v=1.0)
    np.testing.assert_allclose(s[0, :, 0], np.arange(1, 33) * 0.05, atol=1e-12)
    np.testing.assert_allclose(s[0, :, 1:3], 0.0, atol=1e-12)
    # turning in place from rest with full alpha: position stays, omega ramps by pi*dt per step
    u = np.zeros((1, 10, 2))
    u[..., 1] = 10.0  # clipped to pi
    s = C.rollout([0, 0, 0, 0, 0], u)
    np.testing.assert_allclose(s[0, :, :2], 0.0, atol=1e-12)
    np.testing.assert_allclose(s[0, :, 4], np.pi * 0.05 * np.arange(1, 11), atol=1e-12)


def test_rollout_respects_bounds():
    rng = np.random.default_rng(3)
    u = rng.uniform(-10, 10, (500, 32, 2))
    x0 = np.array([0, 0, 0, 0.9, 3.0])
    s = C.rollout(x0, u)
    v = np.concatenate([np.full((500, 1), x0[3]), s[:, :, 3]], 1)
    w = np.concatenate([np.full((500, 1), x0[4]), s[:, :, 4]], 1)
    assert v.min() >= 0.0 and v.max() <= 1.0
    assert np.abs(w).max() <= np.pi + 1e-12
    assert np.abs(np.diff(v, axis=1)).max() <= 1.5 * 0.05 + 1e-12
    assert np.abs(np.diff(w, axis=1)).max() <= np.pi * 0.05 + 1e-12
    assert s[:, :, 2].min() >= -np.pi and s[:, :, 2].max() < np.pi
    step = np.linalg.norm(np.diff(np.concatenate([np.zeros((500, 1, 2)), s[:, :, :2]], 1), axis=1), axis=2)
    assert step.max() <= 1.0 * 0.05 + 1e-12


def test_rollout_rejects_bad_shape():
    with pytest.raises(ValueError):
        C.rollout(X0, np.zeros((3, 32)))


# ---------------------------------------------------------------------------- social terms
def test_numba_matches_numpy_reference():
    rng = np.random.default_rng(0)
    u = np.stack([rng.uniform(-1.5, 1.5, (300, 32)), rng.uniform(-np.pi, np.pi, (300, 32))], -1)
    s = C.rollout([0, 0, 0, 0.6, 0.3], u)
    peds = np.c_[rng.uniform(-2, 4, (8, 2)), rng.normal(0, 0.8, (8, 2))]
    peds[2] = [2.0, 0.4, -1.0, 0.0]
    peds[3] = [2.0, 1.2, -1.0, 0.05]  # co-moving pair with 2
    peds[4, 2:] = 0.0  # standing
    for style in ([0, 0, 0, 0], [1, 1, 1, 1], [-1, -0.5, 0.3, 0.7], [0.2, -1, -1, 1]):
        a = C.social_terms(s, peds, style)
        b = C.social_terms(s, peds, style, backend="numpy")
        for k in C.SOCIAL_TERMS:
            np.testing.assert_allclose(a[k], b[k], atol=1e-9, err_msg=k)
        assert all(((a[k] >= 0) & (a[k] <= 1)).all() for k in a)


def test_no_pedestrians_gives_zero():
    t = C.social_terms(straight(B=3), np.zeros((0, 4)), [1, 1, 1, 1])
    assert all(np.all(v == 0) for v in t.values())


def test_g_prox_zero_at_minus_one_when_clear():
    rng = np.random.default_rng(1)
    u = np.stack([rng.uniform(-1.5, 1.5, (2000, 32)), rng.uniform(-np.pi, np.pi, (2000, 32))], -1)
    s = C.rollout(X0, u)
    peds = np.array([[1.5, 0.5, -0.5, 0.0], [1.0, -1.5, 0.0, 0.3], [3.0, 1.5, -0.8, -0.3]])
    feas = C.hard_feasible(s, peds)
    # the 55-step window clearance (plan + coasting tail)
    px, py, _, _, times = C.social_window(s, C.K_TAIL, C.DT)
    pj = peds[None, :, :2] + peds[None, :, 2:] * times[:, None, None]
    dmin = np.hypot(px[:, :, None] - pj[None, ..., 0], py[:, :, None] - pj[None, ..., 1]).min(axis=(1, 2))
    g = C.social_terms(s, peds, [-1, 0, 0, 0])["prox"]
    clear = feas & (dmin >= C.R_C)
    assert clear.sum() > 50 and (~feas).sum() > 50
    assert np.all(g[clear] == 0.0)
    assert np.all(g[dmin < C.R_C - 0.05] > 0.0)  # the zone starts exactly at R_c
    # and it grows with s_prox for a trajectory that passes at ~1 m
    gs = [C.social_terms(s[clear][:50], peds, [sp, 0, 0, 0])["prox"].mean() for sp in (-1, 0, 1)]
    assert gs[0] == 0.0 < gs[1] < gs[2]


def test_g_side_zero_on_requested_side_positive_on_other():
    s = straight()
    ped = np.array([[4.0, 0.6, -1.0, 0.0]])  # oncoming, robot on the pedestrian's left (sigma = +0.6)
    right_hand = C.social_terms(s, ped, [0, 1, 0, 0])["side"]
    left_hand = C.social_terms(s, ped, [0, -1, 0, 0])["side"]
    none = C.social_terms(s, ped, [0, 0, 0, 0])["side"]
    assert right_hand[0] == 0.0 and none[0] == 0.0
    assert left_hand[0] > 0.5  # hinge saturates at 1 while the pedestrian is within 3.66 m
    half = C.social_terms(s, ped, [0, -0.5, 0, 0])["side"]
    assert half[0] == pytest.approx(0.5 * left_hand[0])
    # mirrored scene: the robot on the pedestrian's right -> the other sign is penalised
    ped_m = np.array([[4.0, -0.6, -1.0, 0.0]])
    assert C.social_terms(s, ped_m, [0, -1, 0, 0])["side"][0] == 0.0
    assert C.social_terms(s, ped_m, [0, 1, 0, 0])["side"][0] > 0.5
    # crossing pedestrians are outside the 45 deg encounter cone
    cross = np.array([[2.0, -2.0, 0.0, 1.0]])
    assert C.social_terms(s, cross, [0, 1, 0, 0])["side"][0] == 0.0


def test_g_ttc_larger_for_nearer_collision():
    s = straight()
    near = np.array([[2.0, 0.0, -0.6, 0.0]])
    far = np.array([[4.0, 0.0, -0.6, 0.0]])
    for sy in (-1, 0, 1):
        g_near = C.social_terms(s, near, [0, 0, sy, 0])["ttc"][0]
        g_far = C.social_terms(s, far, [0, 0, sy, 0])["ttc"][0]
        assert g_near > g_far > 0
    # a longer anticipation horizon makes the same encounter more severe
    assert C.social_terms(s, far, [0, 0, 1, 0])["ttc"][0] > C.social_terms(s, far, [0, 0, -1, 0])["ttc"][0]
    # diverging pedestrian: no contact ahead
    assert C.social_terms(s, np.array([[-1.0, 0.0, -0.6, 0.0]]), [0, 0, 1, 0])["ttc"][0] == 0.0


def test_time_to_contact_known_answer():
    tau = C.time_to_contact(np.array([3.0]), np.array([0.0]), np.array([-1.0]), np.array([0.0]))
    assert tau[0] == pytest.approx(2.5)
    assert C.time_to_contact(np.array([0.3]), np.array([0.0]), np.array([0.0]), np.array([0.0]))[0] == 0.0
    assert np.isinf(C.time_to_contact(np.array([3.0]), np.array([0.0]), np.array([1.0]), np.array([0.0]))[0])


def test_g_cut_positive_when_cutting_in_front():
    walker = np.array([[1.5, -1.5, 0.0, 0.5]])  # crossing from the right, heading +y
    go = straight(v=1.0)  # reaches x = 1.5 at 1.5 s, when the walker is still 0.75 m short of y = 0
    stop = C.rollout([0, 0, 0, 0, 0], np.zeros((1, 32, 2)))  # waits at the origin
    g_go = C.social_terms(go, walker, [0, 0, 1, 0])["cut"][0]
    g_stop = C.social_terms(stop, walker, [0, 0, 1, 0])["cut"][0]
    assert g_go > 0.3 and g_stop == 0.0
    # a shorter capsule (s_yield = -1) sees less of the cut
    assert C.social_terms(go, walker, [0, 0, -1, 0])["cut"][0] <= g_go
    # a standing person has no forward capsule
    assert C.social_terms(go, np.array([[1.5, -0.5, 0.0, 0.0]]), [0, 0, 1, 0])["cut"][0] == 0.0


def test_g_group_only_between_members():
    s = straight()
    pair = np.array([[2.0, -0.7, 0.0, 0.0], [2.0, 0.7, 0.0, 0.0]])  # sep0 = 1.4, standing
    between = C.social_terms(s, pair, [0, 0, 0, 1])["group"][0]
    assert between > 0.1
    outside = C.social_terms(s, pair + [0, 2.5, 0, 0], [0, 0, 0, 1])["group"][0]  # robot beyond one end
    assert outside == 0.0
    # a single person, a non-member pair (sep0 = 1.4 > D(0) = 1.22) and a non-co-moving pair give nothing
    assert C.social_terms(s, pair[:1], [0, 0, 0, 1])["group"][0] == 0.0
    assert C.social_terms(s, pair, [0, 0, 0, 0])["group"][0] == 0.0
    split = pair.copy()
    split[1, 2:] = [0.0, 1.0]
    assert C.social_terms(s, split, [0, 0, 0, 1])["group"][0] == 0.0
    assert C.group_pairs(pair).tolist() == [[0, 1]]


def test_g_rear_behind_walker_only():
    behind = np.array([[1.0, 0.0, 0.3, 0.0]])  # walker moving away from the waiting robot: robot is behind it
    ahead = np.array([[2.5, 0.0, -0.3, 0.0]])  # walker coming toward the waiting robot: robot is in front
    s = straight(v=0.0)
    assert C.social_terms(s, behind, [1, 0, 0, 0])["rear"][0] > 0.2
    assert C.social_terms(s, ahead, [1, 0, 0, 0])["rear"][0] == 0.0


# ---------------------------------------------------------------------------- smoothness / goal / total
def test_smoothness_known_answers():
    assert C.smoothness(straight(), X0)[0] == 0.0
    u = np.zeros((1, 32, 2))
    u[0, 10, 0] = 1.5  # one acceleration pulse: two jerks of 1.5/dt = 30 m/s^3 each -> 0.5 normalised
    s = C.rollout([0, 0, 0, 0.5, 0], u)
    assert C.smoothness(s, [0, 0, 0, 0.5, 0])[0] == pytest.approx(0.5 * (0.5 + 0.5) / 31)


def test_goal_cost_known_answers():
    field = fields.GoalField([100.0, 0.0])
    assert C.goal_cost(straight(v=1.0), field, [0, 0, 0, 1.0, 0])[0] == pytest.approx(0.0, abs=1e-9)
    stall = C.rollout([0, 0, 0, 0, 0], np.zeros((1, 32, 2)))
    assert C.goal_cost(stall, field)[0] == pytest.approx(1.0)


def test_goal_field_geodesic_around_a_wall():
    occ = np.zeros((50, 50))
    occ[10:40, 35] = 1  # a wall at x = 2.0 from y = -3 to y = 3
    f = fields.GoalField([3.0, 0.0], occ)
    d0 = f.distance(np.zeros((1, 2)))[0]
    assert d0 > 3.0 + 1.5  # must go around the wall end
    assert np.isfinite(d0)
    assert f.distance(np.array([[3.0, 0.0]]))[0] == pytest.approx(0.0, abs=0.15)
    # inside the blocked band the field is infinite
    assert np.isinf(f.distance(np.array([[2.1, 0.0]]))[0])
    # free map: geodesic ~ Euclidean
    g = fields.GoalField([3.0, 1.0], np.zeros((50, 50)))
    assert g.distance(np.zeros((1, 2)))[0] == pytest.approx(math.hypot(3, 1), rel=0.05)


def test_goal_field_out_of_crop_goal_uses_border_subgoal():
    occ = np.zeros((50, 50))
    f = fields.GoalField([12.0, 0.0], occ)
    assert f.subgoal[0] == pytest.approx(4.9) and abs(f.subgoal[1]) < 0.2
    np.testing.assert_array_equal(f.goal, [12.0, 0.0])


def test_goal_field_pedestrian_footprint_and_fallback():
    occ = np.zeros((50, 50))
    occ[:, 30] = 1  # wall at x = 1.1 with a door around y in [-0.4, 0.4)
    occ[23:27, 30] = 0
    ped_in_door = np.array([[1.1, 0.0, 0.0, 0.0]])
    f_free = fields.GoalField([3.0, 0.0], occ)
    f_ped = fields.GoalField([3.0, 0.0], occ, ped_in_door)
    # the only door is blocked by the standing person -> disconnected -> human-free field
    assert not f_ped.used_ped_blockers
    np.testing.assert_allclose(f_ped.field, f_free.field)
    # an open map: the person's footprint is a detour, the field is used
    f_open = fields.GoalField([3.0, 0.0], np.zeros((50, 50)), np.array([[1.5, 0.0, 0.0, 0.0]]))
    assert f_open.used_ped_blockers
    assert f_open.distance(np.zeros((1, 2)))[0] > fields.GoalField([3.0, 0.0], np.zeros((50, 50))).distance(
        np.zeros((1, 2)))[0] + 0.05


def test_hard_feasible_and_total_cost_inf():
    s = straight(B=2)
    s[1] = shifted(s[1:2], 0.0)[0]
    ped = np.array([[0.9, 0.0, 0.0, 0.0]])  # on the straight path
    s_far = shifted(s[:1], 2.0)
    states = np.concatenate([s[:1], s_far], 0)
    feas = C.hard_feasible(states, ped)
    assert feas.tolist() == [False, True]
    J = C.total_cost(states, ped, [0, 0, 0, 0], fields.GoalField([5.0, 0.0]), X0)
    assert np.isinf(J[0]) and np.isfinite(J[1])
    # map clearance: a wall 0.2 m from the straight path
    occ = np.zeros((50, 50))
    occ[25, :] = 1  # row 25 covers y in [0, 0.2): cell centres 0.1 m from the path
    assert not C.hard_feasible(s[:1], None, occ)[0]
    occ2 = np.zeros((50, 50))
    occ2[26, :] = 1  # y in [0.2, 0.4): centres 0.3 m from the path (clearance is to cell centres)
    assert C.hard_feasible(s[:1], None, occ2)[0]


def test_total_cost_composition():
    rng = np.random.default_rng(5)
    u = rng.uniform(-1, 1, (64, 32, 2))
    s = C.rollout(X0, u)
    peds = np.array([[3.0, 1.0, -0.8, 0.0], [2.0, -2.0, 0.0, 0.7]])
    field = fields.GoalField([6.0, 0.0])
    ev = C.evaluate(s, peds, [0.3, -0.2, 0.5, 0.0], field, X0)
    social = sum(ev.terms[k] for k in C.SOCIAL_TERMS)
    expect = ev.terms["goal"] + 4.0 * social + 0.05 * ev.terms["smooth"]
    np.testing.assert_allclose(ev.total[ev.feasible], expect[ev.feasible])
    assert np.all(np.isinf(ev.total[~ev.feasible]))


def test_geodesic_from_a_walled_in_source_does_not_raise():
    """A source whose neighbour cells are all blocked: only its own circle is reachable (was a skfmm error)."""
    from planners.sogudiff.expert.fields import _fmm, cell_centres

    X, Y = cell_centres(50, 0.2)
    blocked = np.ones((50, 50), dtype=bool)
    field = _fmm(blocked, X, Y, np.array([0.1, 0.1]), 0.2)
    assert np.isfinite(field).sum() >= 1 and np.isinf(field).sum() > 2000

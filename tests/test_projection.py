"""Tests of the SoGuDiff feasibility projection (paper eq. 3)."""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from planners.sogudiff.projection.ocp import (FeasibilityProjection, ProjectionConfig, ProjectionResult,
                                              controlled_stop, extract_action, nearest_static_cells, obstacle_tracks,
                                              projected_command, warm_start_from_reference)
from planners.sogudiff.projection.qp import rk4_interval_jacobian, rk4_rollout

N = 31
DT = 0.05
T = np.arange(N + 1) * DT


@pytest.fixture(scope="module")
def proj():
    """The default (gn_sqp) projection, built once for the module."""
    return FeasibilityProjection()


def line(speed, heading=0.0):
    return np.stack([speed * T * math.cos(heading), speed * T * math.sin(heading)], axis=1)


def check_bounds(res, cfg=ProjectionConfig(), tol=1e-6):
    X, U = res.states, res.controls
    assert np.all(X[1:, 3] >= cfg.v_min - tol) and np.all(X[1:, 3] <= cfg.v_max + tol)
    assert np.all(np.abs(X[1:, 4]) <= cfg.omega_max + tol)
    assert np.all(np.abs(U[:, 0]) <= cfg.accel_max + tol)
    assert np.all(np.abs(U[:, 1]) <= cfg.alpha_max + tol)


# ---------------------------------------------------------------------------------------------
# dynamics against CasADi
# ---------------------------------------------------------------------------------------------
def test_rk4_jacobians_match_casadi():
    import casadi as ca

    x = ca.SX.sym("x", 5)
    u = ca.SX.sym("u", 2)
    f = ca.Function("f", [x, u], [ca.vertcat(x[3] * ca.cos(x[2]), x[3] * ca.sin(x[2]), x[4], u[0], u[1])])
    h = DT / 2
    y = x
    for _ in range(2):
        k1 = f(y, u)
        k2 = f(y + h / 2 * k1, u)
        k3 = f(y + h / 2 * k2, u)
        k4 = f(y + h * k3, u)
        y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    F = ca.Function("F", [x, u], [y, ca.jacobian(y, x), ca.jacobian(y, u)])
    rng = np.random.default_rng(0)
    for _ in range(20):
        xv = rng.uniform([-2, -2, -4, 0, -3], [2, 2, 4, 1, 3])
        uv = rng.uniform([-1.5, -3], [1.5, 3])
        xn, A, B = rk4_interval_jacobian(xv, uv)
        yn, An, Bn = (np.asarray(v) for v in F(xv, uv))
        np.testing.assert_allclose(xn, yn.ravel(), atol=1e-12)
        np.testing.assert_allclose(A, An, atol=1e-12)
        np.testing.assert_allclose(B, Bn, atol=1e-12)


def test_rollout_of_constant_speed_is_a_line():
    X = rk4_rollout(np.array([0, 0, 0.3, 0.7, 0.0]), np.zeros((N, 2)))
    np.testing.assert_allclose(X[:, 0], 0.7 * T * math.cos(0.3), atol=1e-12)
    np.testing.assert_allclose(X[:, 1], 0.7 * T * math.sin(0.3), atol=1e-12)


# ---------------------------------------------------------------------------------------------
# the projection
# ---------------------------------------------------------------------------------------------
def test_straight_reference_without_obstacles_is_tracked(proj):
    ref = line(0.8)
    res = proj.solve(ref, 0.8, 0.0)
    assert res.accepted and res.reason == "ok"
    assert res.max_deviation < 0.01
    np.testing.assert_allclose(res.states[:, :2], ref, atol=0.01)
    check_bounds(res)
    assert res.states.shape == (32, 5) and res.controls.shape == (31, 2)


def test_reference_index_zero_is_replaced_by_the_origin(proj):
    ref = line(0.8)
    ref[0] = (3.0, -2.0)
    res = proj.solve(ref, 0.8, 0.0)
    assert res.accepted and res.max_deviation < 0.01
    np.testing.assert_array_equal(res.states[0], [0, 0, 0, 0.8, 0.0])


def test_reference_through_a_pedestrian_is_pushed_out(proj):
    cfg = proj.config
    ref = line(0.8)
    ped = np.array([[0.9, 0.05, 0.0, 0.0]])
    res = proj.solve(ref, 0.8, 0.0, ped)
    assert res.accepted, res.reason
    d = np.hypot(res.states[:, 0] - 0.9, res.states[:, 1] - 0.05)
    assert d.min() >= cfg.clearance - cfg.max_penetration
    assert res.max_penetration <= cfg.max_penetration
    assert res.max_deviation > 0.2  # it really had to move
    check_bounds(res)


def test_moving_pedestrian_and_static_cells_are_avoided(proj):
    ref = line(0.9)
    ped = np.array([[2.0, 0.0, -0.6, 0.0]])  # oncoming, meets the reference at ~1.3 s
    cells = np.array([[0.8, -0.75], [1.0, -0.75], [1.2, -0.75]])
    res = proj.solve(ref, 0.9, 0.0, ped, cells)
    assert res.accepted, res.reason
    obs, rad = obstacle_tracks(ped, cells)
    d = np.hypot(res.states[:, None, 0] - obs[:, :, 0], res.states[:, None, 1] - obs[:, :, 1])
    assert d[1:, rad > 0].min() >= 0.65 - 0.1


def test_boxed_in_robot_is_rejected_and_stops(proj):
    ang = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    peds = np.stack([0.3 * np.cos(ang), 0.3 * np.sin(ang), np.zeros(8), np.zeros(8)], axis=1)
    res = proj.solve(line(0.8), 0.6, 0.5, peds)
    assert not res.accepted
    assert res.reason == "penetration"
    assert res.max_penetration > 0.1
    v, w, stopped = projected_command(res, 0.6, 0.5)
    assert stopped
    assert v == pytest.approx(0.6 - 0.375)
    assert w == pytest.approx(0.0)  # 0.5 moves toward 0 by pi/4 > 0.5
    with pytest.raises(ValueError, match="rejected"):
        extract_action(res, 0.6, 0.5)


def test_stricter_penetration_limit_only_changes_the_acceptance(proj):
    """``max_penetration`` is the acceptance threshold, not part of the OCP: a fast oncoming
    pedestrian leaves a plan 0.05-0.1 m inside the clearance, passed at the paper's 0.1 m and rejected at
    0.05 m, with the same solution."""
    ref = line(0.8)
    ped = np.array([[2.2, 0.2, -1.5, 0.0]])
    paper = proj.solve(ref, 0.8, 0.0, ped)
    strict = FeasibilityProjection(ProjectionConfig(max_penetration=0.05)).solve(ref, 0.8, 0.0, ped)
    assert 0.05 < paper.max_penetration < 0.1  # the premise of the case
    assert paper.accepted and paper.reason == "ok"
    assert not strict.accepted and strict.reason == "penetration"
    np.testing.assert_allclose(strict.states, paper.states, atol=1e-9)
    with pytest.raises(ValueError, match="max_penetration"):
        ProjectionConfig(max_penetration=-0.05)


def test_unreachable_reference_is_rejected_by_deviation(proj):
    res = proj.solve(line(5.0), 0.5, 0.0)  # 7.75 m in 1.55 s, the robot covers at most 1.55 m
    assert not res.accepted and res.reason == "deviation"
    assert res.max_deviation > 5.0
    check_bounds(res)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(speed=st.floats(0.3, 1.2), curv=st.floats(-1.0, 1.0), v0=st.floats(0.0, 1.0), w0=st.floats(-1.0, 1.0),
       seed=st.integers(0, 2 ** 31 - 1), n_ped=st.integers(1, 6))
def test_accepted_projection_never_overlaps_a_pedestrian(proj, speed, curv, v0, w0, seed, n_ped):
    rng = np.random.default_rng(seed)
    th = curv * T
    ref = np.zeros((N + 1, 2))
    ref[1:, 0] = np.cumsum(speed * np.cos(th[:-1]) * DT)
    ref[1:, 1] = np.cumsum(speed * np.sin(th[:-1]) * DT)
    r0 = rng.uniform(0.55, 2.5, n_ped)
    a0 = rng.uniform(-np.pi, np.pi, n_ped)
    peds = np.stack([r0 * np.cos(a0), r0 * np.sin(a0), rng.uniform(-1, 1, n_ped), rng.uniform(-1, 1, n_ped)], axis=1)
    res = proj.solve(ref, v0, w0, peds)
    if res.accepted:
        obs, rad = obstacle_tracks(peds, None)
        d = np.hypot(res.states[1:, None, 0] - obs[1:, :n_ped, 0], res.states[1:, None, 1] - obs[1:, :n_ped, 1])
        assert d.min() >= 0.5  # physical radii 0.25 + 0.25
        check_bounds(res)
    else:
        assert res.reason in ("penetration", "deviation") or res.reason.startswith("solver_status")


@pytest.mark.parametrize("ped", [[1.0, 0.4, 0.0, 0.0], [1.6, 0.3, -0.5, 0.0]])
def test_sqp_converges_to_the_ipopt_optimum(ped):
    """Away from the degenerate stop-and-turn cases the Gauss-Newton SQP reaches IPOPT's KKT point."""
    ref = line(0.8)
    ped = np.array([ped])
    gn = FeasibilityProjection(ProjectionConfig(max_sqp_iters=30)).solve(ref, 0.8, 0.0, ped)
    ip = FeasibilityProjection(ProjectionConfig(solver="ipopt")).solve(ref, 0.8, 0.0, ped)
    assert ip.accepted and gn.accepted and gn.status == "converged"
    assert abs(gn.objective - ip.objective) <= 1e-6 * abs(ip.objective)
    np.testing.assert_allclose(gn.states[:, :2], ip.states[:, :2], atol=1e-3)
    five = FeasibilityProjection().solve(ref, 0.8, 0.0, ped)  # the paper's budget: close already
    assert five.objective <= 1.05 * ip.objective


def test_no_projection_ablation_returns_the_raw_candidate():
    p = FeasibilityProjection(ProjectionConfig(use_projection=False))
    ref = line(1.4)  # faster than v_max
    res = p.solve(ref, 0.2, 0.0)
    assert res.accepted and res.reason == "no_projection" and res.iterations == 0
    np.testing.assert_allclose(res.states[:, :2], ref)
    assert res.states[5, 3] == pytest.approx(1.0)  # 1.4 m/s clamped to v_max
    v, w = extract_action(res, 0.2, 0.0)
    assert v == pytest.approx(0.2 + 0.375) and w == pytest.approx(0.0)


def test_warm_start_finite_differences():
    ref = line(0.6, heading=0.4)
    X, U = warm_start_from_reference(ref, 0.3, 0.1)
    np.testing.assert_allclose(X[1:, 2], 0.4, atol=1e-12)
    np.testing.assert_allclose(X[1:, 3], 0.6, atol=1e-12)
    assert X[0, 3] == 0.3 and X[0, 4] == 0.1
    assert U[0, 0] == pytest.approx(min((0.6 - 0.3) / DT, 1.5))


# ---------------------------------------------------------------------------------------------
# action extraction, controlled stop, map cells, validation
# ---------------------------------------------------------------------------------------------
def test_extract_action_known_case():
    X = np.zeros((32, 5))
    X[:, 3] = np.linspace(0.5, 0.81, 32)  # v at node 5 = 0.55
    X[:, 4] = 0.1 * np.arange(32)  # omega at node 5 = 0.5
    v, w = extract_action(X, 0.5, 0.3)
    assert v == pytest.approx(0.55) and w == pytest.approx(0.5)
    # interpolation between nodes 5 and 6
    v, w = extract_action(X, 0.5, 0.3, dt_env=0.2750)
    assert v == pytest.approx(0.555) and w == pytest.approx(0.55)
    # rate limits |dv| <= 0.375, |dw| <= 0.785, and |w| <= pi
    X[:, 3] = 1.0
    X[:, 4] = -5.0
    v, w = extract_action(X, 0.2, -3.0)
    assert v == pytest.approx(0.575) and w == pytest.approx(-math.pi)
    v, w = extract_action(X, 0.2, 0.0)
    assert w == pytest.approx(-0.785)


def test_controlled_stop():
    assert controlled_stop(0.8, 1.0) == pytest.approx((0.8 - 0.375, 1.0 - math.pi / 4))
    assert controlled_stop(0.2, -1.0) == pytest.approx((0.0, -1.0 + math.pi / 4))
    assert controlled_stop(0.0, 0.3) == pytest.approx((0.0, 0.0))


def test_nearest_static_cells_convention_and_order():
    grid = np.zeros((50, 50), dtype=np.float32)
    grid[25, 27] = 1  # x = (27 - 25 + 0.5) * 0.2 = 0.5, y = 0.1
    grid[20, 25] = 1  # x = 0.1, y = -0.9
    grid[0, 0] = 1  # (-4.9, -4.9): 6.9 m, beyond 5 m
    cells = nearest_static_cells(grid)
    np.testing.assert_allclose(cells, [[0.5, 0.1], [0.1, -0.9]])
    assert nearest_static_cells(grid, k=1).shape == (1, 2)
    big = np.zeros((50, 50))
    big[30:40, 10:20] = 1
    assert nearest_static_cells(big).shape == (20, 2)
    assert nearest_static_cells(np.zeros((50, 50))).shape == (0, 2)


def test_obstacle_slots_nearest_pedestrians_first():
    peds = np.array([[3.0, 0, 0, 0], [1.0, 0, 1.0, 0]] + [[5.0 + i, 0, 0, 0] for i in range(10)])
    obs, rad = obstacle_tracks(peds, np.array([[0.0, 2.0]]))
    assert obs.shape == (32, 30, 2) and rad.shape == (30,)
    np.testing.assert_allclose(obs[:, 0, 0], 1.0 + T)  # the nearest pedestrian, propagated
    assert obs[0, 1, 0] == 3.0
    assert np.count_nonzero(rad[:10]) == 10 and rad[10] == 0.65 and np.count_nonzero(rad[11:]) == 0


def test_bad_input_raises(proj):
    with pytest.raises(ValueError, match="reference_xy"):
        proj.solve(np.zeros((31, 2)), 0.0, 0.0)
    with pytest.raises(ValueError, match="v0"):
        proj.solve(line(0.5), float("nan"), 0.0)
    with pytest.raises(ValueError, match="pedestrians_ego"):
        proj.solve(line(0.5), 0.5, 0.0, np.zeros((2, 3)))
    with pytest.raises(ValueError, match="solver"):
        ProjectionConfig(solver="acados")
    with pytest.raises(ValueError, match="max_sqp_iters"):
        ProjectionConfig(max_sqp_iters=0)
    with pytest.raises(ValueError, match="local_map"):
        nearest_static_cells(np.zeros((50, 40)))
    with pytest.raises(ValueError, match="states"):
        extract_action(np.zeros((32, 4)), 0.0, 0.0)


def test_result_is_frozen(proj):
    res = proj.solve(line(0.5), 0.5, 0.0)
    assert isinstance(res, ProjectionResult)
    with pytest.raises(ValueError):
        res.states[0, 0] = 1.0


def test_pedestrian_mask_drops_padded_rows(proj):
    peds = np.zeros((10, 4))  # zero padding would be a pedestrian on the robot
    peds[0] = (1.0, 0.4, 0.0, 0.0)
    mask = np.zeros(10, bool)
    mask[0] = True
    res = proj.solve(line(0.8), 0.8, 0.0, peds, pedestrian_mask=mask)
    ref = proj.solve(line(0.8), 0.8, 0.0, peds[:1])
    assert res.accepted
    np.testing.assert_array_equal(res.states, ref.states)
    assert not proj.solve(line(0.8), 0.8, 0.0, peds).accepted


@pytest.mark.parametrize("solver", ["ipopt", "sqpmethod"])
def test_casadi_variants_track_a_free_reference(solver):
    p = FeasibilityProjection(ProjectionConfig(solver=solver))
    res = p.solve(line(0.7), 0.7, 0.0)
    assert res.accepted, res.reason
    assert res.max_deviation < 0.01
    turn = p.solve(line(0.7, heading=0.2), 0.7, 0.0)  # must turn first: about 3.4 cm off at the optimum
    gn = FeasibilityProjection(ProjectionConfig(max_sqp_iters=30)).solve(line(0.7, heading=0.2), 0.7, 0.0)
    slack = 1e-3 if solver == "ipopt" else 0.5  # OSQP at eps 1e-3 inside sqpmethod is only roughly converged
    assert turn.accepted and turn.objective <= (1 + slack) * gn.objective
    check_bounds(res)

"""Known-answer tests for bench.metrics on hand-built episode logs."""

from __future__ import annotations

import math
import re

import numpy as np
import pandas as pd
import pytest

from bench import metrics as M
from envs.types import EpisodeLog, Outcome

DT = 0.25


def linear(start, velocity, T, dt=DT):
    """Positions (T+1, 2) of a point moving at constant velocity from ``start``."""
    t = np.arange(T + 1)[:, None] * dt
    return np.asarray(start, float)[None, :] + t * np.asarray(velocity, float)[None, :]


def make_log(robot_pos, robot_heading=0.0, robot_speed=0.0, peds=(), outcome=Outcome.SUCCESS,
             latency=None, dt=DT) -> EpisodeLog:
    """An EpisodeLog from a robot path (T+1, 2) and pedestrians given as
    (positions (T+1, 2), velocity (2,) or (T+1, 2)).

    The robot's heading and speed (scalars or (T+1,) arrays) fill robot_states.
    """
    robot_pos = np.asarray(robot_pos, float)
    T = robot_pos.shape[0] - 1
    heading = np.broadcast_to(np.asarray(robot_heading, float), (T + 1,))
    speed = np.broadcast_to(np.asarray(robot_speed, float), (T + 1,))
    states = np.column_stack([robot_pos, heading, speed, np.zeros(T + 1)])
    n = len(peds)
    ped_pos = np.zeros((T + 1, n, 2))
    ped_vel = np.zeros((T + 1, n, 2))
    for j, (pos, vel) in enumerate(peds):
        ped_pos[:, j] = pos
        ped_vel[:, j] = np.broadcast_to(np.asarray(vel, float), (T + 1, 2))
    actions = np.column_stack([speed[:T], np.zeros(T)])
    return EpisodeLog(
        dt=dt, robot_states=states, ped_positions=ped_pos, ped_velocities=ped_vel,
        ped_radii=np.full(n, 0.25), ped_group_ids=np.full(n, -1), goal=robot_pos[-1].copy(), robot_radius=0.25,
        actions=actions, applied_actions=actions.copy(), outcome=outcome,
        planner_latency=np.full(T, 0.01) if latency is None else np.asarray(latency, float))


def straight_robot(T=40, speed=1.0, start=(0.0, 0.0)):
    """Robot moving along +x at ``speed``: (positions, heading, speed)."""
    return linear(start, (speed, 0.0), T), 0.0, speed


def ped(start, velocity, T=40):
    return linear(start, velocity, T), velocity


# --- PSB ------------------------------------------------------------------------------------
def test_psb_head_on_passed_on_the_right_is_plus_one():
    pos, th, v = straight_robot()
    # human walks -x at y = +0.6: the robot keeps it on its own left, i.e. the robot is on the human's left
    log = make_log(pos, th, v, peds=[ped((8.0, 0.6), (-1.0, 0.0))])
    assert M.passing_side_bias(log) == 1.0


def test_psb_head_on_passed_on_the_left_is_minus_one():
    pos, th, v = straight_robot()
    log = make_log(pos, th, v, peds=[ped((8.0, -0.6), (-1.0, 0.0))])
    assert M.passing_side_bias(log) == -1.0


def test_psb_overtaking_counts_with_the_right_hand_convention():
    pos, th, v = straight_robot()
    # slower human ahead at y = -0.6 walking +x: the robot overtakes on the human's left -> +1
    log_left = make_log(pos, th, v, peds=[ped((3.0, -0.6), (0.3, 0.0))])
    assert M.passing_side_bias(log_left) == 1.0
    log_right = make_log(pos, th, v, peds=[ped((3.0, 0.6), (0.3, 0.0))])
    assert M.passing_side_bias(log_right) == -1.0


def test_psb_crossing_and_static_humans_are_excluded():
    pos, th, v = straight_robot()
    crossing = ped((4.0, -4.0), (0.0, 1.0))
    standing = ped((5.0, 0.8), (0.0, 0.0))
    far = ped((8.0, 5.0), (-1.0, 0.0))  # anti-parallel but never within D_soc (closest 5 m)
    assert math.isnan(M.passing_side_bias(make_log(pos, th, v, peds=[crossing])))
    assert math.isnan(M.passing_side_bias(make_log(pos, th, v, peds=[standing])))
    assert math.isnan(M.passing_side_bias(make_log(pos, th, v, peds=[far])))
    # a qualifying head-on pass among the excluded ones: only it counts
    mixed = make_log(pos, th, v, peds=[crossing, standing, ped((8.0, 0.6), (-1.0, 0.0))])
    assert M.passing_side_bias(mixed) == 1.0
    # two qualifying humans on opposite sides average to 0
    both = make_log(pos, th, v, peds=[ped((8.0, 0.6), (-1.0, 0.0)), ped((8.0, -1.0), (-1.0, 0.0))])
    assert M.passing_side_bias(both) == 0.0


def test_psb_needs_a_moving_robot():
    pos = linear((0.0, 0.0), (0.0, 0.0), 40)
    log = make_log(pos, 0.0, 0.0, peds=[ped((8.0, 0.6), (-1.0, 0.0))])
    assert math.isnan(M.passing_side_bias(log))


# --- TCR ------------------------------------------------------------------------------------
def test_time_to_contact_known_values():
    ttc = M.time_to_contact(np.array([[3.0, 0.0], [0.3, 0.0], [3.0, 0.0], [3.0, 1.0], [0.3, 0.0]]),
                            np.array([[-1.0, 0.0], [-1.0, 0.0], [1.0, 0.0], [-1.0, 0.0], [1.0, 0.0]]))
    assert ttc[0] == pytest.approx(3.0 - M.HALL_INTIMATE)  # closing head-on
    assert ttc[1] == 0.0  # already within D_int and closing
    assert np.isinf(ttc[2])  # receding
    assert np.isinf(ttc[3])  # closing but misses by 1 m > D_int
    assert np.isinf(ttc[4])  # within D_int but receding
    # oblique: |(3, 0.3) + tau (-1, 0)| = D_int -> tau = 3 - sqrt(D^2 - 0.09)
    oblique = M.time_to_contact(np.array([3.0, 0.3]), np.array([-1.0, 0.0]))
    assert oblique == pytest.approx(3.0 - math.sqrt(M.HALL_INTIMATE ** 2 - 0.09))


def test_tcr_closing_vs_receding():
    T = 8
    pos = linear((0.0, 0.0), (0.0, 0.0), T)  # the robot stands still
    # closing at 1 m/s from x = 3: pre-action distances 3, 2.75, ..., 1.25; TTC < 1.5 s iff d < 1.9572
    closing = make_log(pos, peds=[ped((3.0, 0.0), (-1.0, 0.0), T)])
    assert M.ttc_infraction_rate(closing) == pytest.approx(3 / 8)
    receding = make_log(pos, peds=[ped((1.0, 0.0), (1.0, 0.0), T)])
    assert M.ttc_infraction_rate(receding) == 0.0
    # the minimum over all closing humans counts, not the nearest human: a receding near one does not hide it
    both = make_log(pos, peds=[ped((1.0, 0.0), (1.0, 0.0), T), ped((0.0, 2.0), (0.0, -1.0), T)])
    assert M.ttc_infraction_rate(both) == pytest.approx(M.ttc_infraction_rate(
        make_log(pos, peds=[ped((0.0, 2.0), (0.0, -1.0), T)])))
    assert M.ttc_infraction_rate(both) > 0


def test_tcr_uses_the_robot_velocity():
    T = 8
    # human stands at x = 3, robot drives at it at 1 m/s: the same relative motion as a closing human
    pos, th, v = straight_robot(T)
    log = make_log(pos, th, v, peds=[ped((3.0, 0.0), (0.0, 0.0), T)])
    assert M.ttc_infraction_rate(log) == pytest.approx(3 / 8)


# --- PCR ------------------------------------------------------------------------------------
def test_pcr_inside_vs_beside_the_corridor():
    T = 8
    walker = ped((0.0, 0.0), (1.0, 0.0), T)  # 1 m/s along +x: corridor 1.5 m long, half-width 0.4572 m
    inside = make_log(linear((1.0, 0.3), (0.0, 0.0), T), peds=[walker])
    # s_par = 1 - 0.25 t lies in [0, 1.5] for t = 0..4 (of the 8 pre-action states)
    assert M.path_cutoff_rate(inside) == pytest.approx(5 / 8)
    beside = make_log(linear((1.0, 0.6), (0.0, 0.0), T), peds=[walker])
    assert M.path_cutoff_rate(beside) == 0.0
    behind = make_log(linear((-0.5, 0.0), (0.0, 0.0), T), peds=[walker])
    assert M.path_cutoff_rate(behind) == 0.0
    standing = make_log(linear((0.5, 0.0), (0.0, 0.0), T), peds=[ped((0.0, 0.0), (0.0, 0.0), T)])
    assert M.path_cutoff_rate(standing) == 0.0


# --- GSR ------------------------------------------------------------------------------------
def test_gsr_robot_between_the_pair_vs_beside_it():
    T = 20
    pos, th, v = straight_robot(T)
    between = make_log(pos, th, v, peds=[ped((4.0, 1.0), (-0.5, 0.0), T), ped((4.0, -1.0), (-0.5, 0.0), T)])
    # u = 0.5 at every step; distance |4 - 0.375 t| < 1.2192 for t = 8..13 -> 6 of 20 steps
    assert M.group_split_rate(between) == pytest.approx(6 / 20)
    beside = make_log(pos, th, v, peds=[ped((4.0, 2.0), (-0.5, 0.0), T), ped((4.0, 4.0), (-0.5, 0.0), T)])
    assert M.group_split_rate(beside) == 0.0


def test_gsr_is_nan_without_a_group():
    T = 20
    pos, th, v = straight_robot(T)
    diverging = make_log(pos, th, v, peds=[ped((4.0, 1.0), (-0.5, 0.0), T), ped((4.0, -1.0), (0.5, 0.0), T)])
    assert math.isnan(M.group_split_rate(diverging))  # ||v_i - v_j|| = 1 > 0.67
    far = make_log(pos, th, v, peds=[ped((4.0, 3.0), (-0.5, 0.0), T), ped((4.0, -3.0), (-0.5, 0.0), T)])
    assert math.isnan(M.group_split_rate(far))  # 6 m apart > D_soc
    assert math.isnan(M.group_split_rate(make_log(pos, th, v, peds=[ped((4.0, 1.0), (-0.5, 0.0), T)])))
    assert math.isnan(M.group_split_rate(make_log(pos, th, v)))


def test_group_pairs_requires_more_than_half_the_steps():
    T = 4  # 4 pre-action states; together on exactly 2 of them is not > 50 %
    a = np.zeros((T, 2, 2))
    a[:, 1, 0] = [1.0, 1.0, 5.0, 5.0]
    v = np.zeros((T, 2, 2))
    assert len(M.group_pairs(a, v)) == 0
    a[2, 1, 0] = 1.0
    assert M.group_pairs(a, v).tolist() == [[0, 1]]


# --- MeanD / PSI / TTG / PL ----------------------------------------------------------------
def test_mean_d_and_psi_on_a_straight_line():
    T = 16
    pos, th, v = straight_robot(T)
    log = make_log(pos, th, v, peds=[ped((2.0, 1.0), (0.0, 0.0), T), ped((2.0, 3.0), (0.0, 0.0), T)])
    expected = sum(math.hypot(2.0 - 0.25 * t, 1.0) for t in range(T)) / T  # t = 0..T-1, the final state excluded
    assert M.mean_min_distance(log) == pytest.approx(expected, rel=1e-12)
    # d < 1.2192 iff |2 - 0.25 t| < sqrt(1.2192^2 - 1) = 0.6975 -> t = 6..10
    assert M.personal_space_intrusion(log) == pytest.approx(5 / 16)


def test_final_state_is_not_a_social_sample():
    T = 16
    pos, th, v = straight_robot(T)
    human = linear((2.0, 1.0), (0.0, 0.0), T)
    base = make_log(pos, th, v, peds=[(human, (0.0, 0.0))])
    moved = human.copy()
    moved[-1] = pos[-1] + [0.1, 0.0]  # the final state only: right on top of the robot
    log = make_log(pos, th, v, peds=[(moved, (0.0, 0.0))])
    for f in (M.mean_min_distance, M.personal_space_intrusion, M.ttc_infraction_rate, M.path_cutoff_rate):
        assert f(log) == f(base)


def test_ttg_and_pl_only_over_successes():
    T = 20
    pos, th, v = straight_robot(T)
    ok = make_log(pos, th, v)
    assert M.time_to_goal(ok) == pytest.approx(5.0)
    assert M.path_length(ok) == pytest.approx(5.0)
    zigzag = pos.copy()
    zigzag[1::2, 1] = 0.1
    assert M.path_length(make_log(zigzag, th, v)) == pytest.approx(20 * math.hypot(0.25, 0.1))
    for outcome in (Outcome.TIMEOUT, Outcome.COLLISION, Outcome.COLLISION_MAP, Outcome.ERROR):
        log = make_log(pos, th, v, outcome=outcome)
        assert math.isnan(M.time_to_goal(log)) and math.isnan(M.path_length(log))


def test_no_pedestrians():
    pos, th, v = straight_robot(10)
    m = M.episode_metrics(make_log(pos, th, v))
    assert math.isnan(m["mean_d"]) and math.isnan(m["psb"]) and math.isnan(m["gsr"])
    assert m["psi"] == 0.0 and m["tcr"] == 0.0 and m["pcr"] == 0.0


def test_outcome_flags_and_episode_metrics_keys():
    pos, th, v = straight_robot(10)
    flags = M.outcome_flags(make_log(pos, th, v, outcome=Outcome.COLLISION_MAP))
    assert flags == dict(success=False, timeout=False, collision=True, collision_agent=False,
                         collision_map=True, error=False)
    flags = M.outcome_flags(make_log(pos, th, v, outcome=Outcome.COLLISION))
    assert flags["collision"] and flags["collision_agent"] and not flags["collision_map"]
    m = M.episode_metrics(make_log(pos, th, v, outcome=Outcome.TIMEOUT, peds=[ped((3.0, 1.0), (0, 0), 10)]))
    assert list(m) == M.METRIC_COLUMNS + M.DIAGNOSTIC_COLUMNS
    assert m["timeout"] == 1.0 and m["success"] == 0.0 and m["num_steps"] == 10.0
    assert all(isinstance(x, float) for x in m.values())


def test_planner_latency_ms():
    pos, th, v = straight_robot(5)
    log = make_log(pos, th, v, latency=[0.001, 0.002, 0.003, 0.004, np.nan])
    med, p95 = M.planner_latency(log)
    assert med == pytest.approx(2.5)
    assert p95 == pytest.approx(np.percentile([1.0, 2.0, 3.0, 4.0], 95))


def test_bad_logs_raise_naming_the_field():
    pos, th, v = straight_robot(10)
    with pytest.raises(ValueError, match="running"):
        M.episode_metrics(make_log(pos, th, v, outcome=Outcome.RUNNING))
    log = make_log(pos, th, v)
    log.robot_states = log.robot_states[:-1]
    with pytest.raises(ValueError, match="robot_states"):
        M.mean_min_distance(log)
    log = make_log(pos, th, v, peds=[ped((3.0, 1.0), (0, 0), 10)])
    log.ped_velocities = log.ped_velocities[:, :, :1]
    with pytest.raises(ValueError, match="ped_velocities"):
        M.path_cutoff_rate(log)


def test_zero_step_log_has_nan_social_metrics():
    log = make_log(np.zeros((1, 2)), peds=[(np.array([[2.0, 0.0]]), (0.0, 0.0))], outcome=Outcome.ERROR,
                   latency=[])
    m = M.episode_metrics(log)
    assert m["error"] == 1.0 and m["num_steps"] == 0.0
    for k in ("mean_d", "psi", "psb", "tcr", "pcr", "gsr", "latency_median_ms"):
        assert math.isnan(m[k]), k


# --- aggregate -------------------------------------------------------------------------------
def rows(n, **over):
    """n episode rows with every METRIC_COLUMN (a plain success), overridden by ``over`` (scalars or lists)."""
    base = {c: 0.0 for c in M.METRIC_COLUMNS}
    base.update(success=1.0, ttg=10.0, pl=10.0, mean_d=2.0, psb=np.nan, gsr=np.nan, num_steps=40.0,
                latency_median_ms=5.0, latency_p95_ms=8.0)
    df = pd.DataFrame({c: [base[c]] * n for c in base})
    df.insert(0, "index", np.arange(n))
    df.insert(0, "suite", "s")
    for k, val in over.items():
        df[k] = val
    return df


def test_aggregate_sr_of_three_in_four_and_errors():
    df = rows(5, planner_label="a", success=[1, 1, 1, 0, 0], timeout=[0, 0, 0, 1, 0], error=[0, 0, 0, 0, 1],
              ttg=[10.0, 12.0, 14.0, 99.0, np.nan])
    df.loc[4, "mean_d"] = 50.0  # the truncated log of the error stays out of the other metrics
    out = M.aggregate(df, ["planner_label"], n_boot=500)
    r = out.iloc[0]
    # an error is a failed episode: SR + TR + CR + ER = 100 over all five
    assert r["sr"] == 60.0 and r["tr"] == 20.0 and r["cr"] == 0.0 and r["er"] == 20.0
    assert r["ttg"] == pytest.approx(12.0)  # the timeout's 99 s is not a time to goal
    assert r["mean_d"] == pytest.approx(2.0)
    assert r["n_episodes"] == 5 and r["n_errors"] == 1 and r["n_scenes"] == 5 and r["n_faults"] == 0
    assert r["sr_lo"] <= r["sr"] <= r["sr_hi"] and r["er_lo"] <= r["er"] <= r["er_hi"]


def test_aggregate_ci_contains_the_mean_and_is_deterministic():
    rng = np.random.default_rng(3)
    n = 300
    df = rows(n, planner_label=rng.choice(["a", "b"], n), success=(rng.random(n) < 0.8).astype(float),
              ttg=rng.uniform(8.0, 20.0, n), mean_d=rng.uniform(0.5, 3.0, n), psi=rng.uniform(0, 0.3, n),
              psb=np.where(rng.random(n) < 0.5, rng.choice([-1.0, 1.0], n), np.nan),
              gsr=np.where(rng.random(n) < 0.2, rng.uniform(0, 1, n), np.nan))
    df["collision"] = 1.0 - df["success"]
    out = M.aggregate(df, ["planner_label"], n_boot=2000, seed=7)
    for m in ("sr", "cr", "ttg", "mean_d", "psi", "psb", "gsr"):
        assert (out[f"{m}_lo"] <= out[m]).all() and (out[m] <= out[f"{m}_hi"]).all(), m
        assert (out[f"{m}_lo"] < out[f"{m}_hi"]).all(), m
    sub = df[df.planner_label == "a"]
    assert out.iloc[0]["psb"] == pytest.approx(np.nanmean(sub["psb"]))
    assert out.iloc[0]["n_nonzero_psb"] == int((sub["psb"].abs() > 0).sum())
    again = M.aggregate(df, ["planner_label"], n_boot=2000, seed=7)
    pd.testing.assert_frame_equal(out, again)
    other = M.aggregate(df, ["planner_label"], n_boot=2000, seed=8)
    assert not np.allclose(other["sr_lo"], out["sr_lo"]) or not np.allclose(other["mean_d_hi"], out["mean_d_hi"])
    # a group's CI does not depend on the other groups present
    only_a = M.aggregate(df[df.planner_label == "a"], ["planner_label"], n_boot=2000, seed=7)
    pd.testing.assert_frame_equal(only_a, out.iloc[[0]].reset_index(drop=True))


def test_aggregate_ci_width_matches_the_binomial():
    n = 400
    df = rows(n, planner_label="a", success=np.tile([1.0, 0.0], n // 2))
    r = M.aggregate(df, ["planner_label"], n_boot=10000, seed=0).iloc[0]
    half = 1.96 * math.sqrt(0.25 / n) * 100  # 4.9 points
    assert r["sr"] == 50.0
    assert r["sr_hi"] - r["sr"] == pytest.approx(half, abs=0.8)
    assert r["sr"] - r["sr_lo"] == pytest.approx(half, abs=0.8)


def test_aggregate_resamples_scenes_not_rows():
    # two seeds per scene, both with identical outcomes: the CI must be that of 50 scenes, not of 100 rows
    n = 50
    one = rows(n, planner_label="a", success=np.tile([1.0, 0.0], n // 2))
    two = pd.concat([one, one.assign(seed=1)], ignore_index=True)
    r1 = M.aggregate(one, ["planner_label"], n_boot=10000).iloc[0]
    r2 = M.aggregate(two, ["planner_label"], n_boot=10000).iloc[0]
    assert r2["n_scenes"] == 50 and r2["n_episodes"] == 100
    assert r2["sr_hi"] - r2["sr_lo"] == pytest.approx(r1["sr_hi"] - r1["sr_lo"], abs=1.5)


def test_aggregate_keeps_nan_keys_and_validates():
    df = rows(4, planner_label=["a", "a", "b", "b"], style_prox=[np.nan, np.nan, 1.0, 1.0])
    out = M.aggregate(df, ["planner_label", "style_prox"], n_boot=100)
    assert len(out) == 2 and out["style_prox"].isna().sum() == 1
    with pytest.raises(ValueError, match="nope"):
        M.aggregate(df, ["nope"])
    with pytest.raises(ValueError, match="psb"):
        M.aggregate(df.drop(columns=["psb"]), ["planner_label"])
    all_errors = M.aggregate(rows(2, planner_label="a", success=0.0, error=1.0), ["planner_label"],
                             n_boot=50).iloc[0]
    assert all_errors["n_errors"] == 2 and all_errors["sr"] == 0.0 and all_errors["er"] == 100.0
    assert math.isnan(all_errors["mean_d"])


# --- the compiled pass of episode_metrics against the NumPy definitions -----------------------
def _reference_social(log):
    return {"mean_d": M.mean_min_distance(log), "psi": M.personal_space_intrusion(log),
            "psb": M.passing_side_bias(log), "tcr": M.ttc_infraction_rate(log), "pcr": M.path_cutoff_rate(log),
            "gsr": M.group_split_rate(log)}


def _hand_built_logs():
    pos, h, v = straight_robot()
    yield make_log(pos, h, v, peds=[ped((8.0, -0.6), (-1.0, 0.0)), ped((8.0, 0.7), (-1.0, 0.0))])  # head-on, both sides
    yield make_log(pos, h, v, peds=[ped((3.0, -1.0), (0.0, 0.5))])  # crossing
    yield make_log(pos, h, v, peds=[ped((4.0, 0.8), (0.0, 0.0)), ped((4.0, -0.8), (0.0, 0.0))])  # standing pair
    yield make_log(pos, h, v, peds=[ped((2.0, 0.5), (1.0, 0.0)), ped((2.0, -0.5), (1.0, 0.0))])  # walking pair
    yield make_log(pos, h, v, peds=[ped((1.0, 0.0), (1.0, 0.0))])  # one pedestrian, no group possible
    yield make_log(pos, h, v, peds=[])  # nobody
    yield make_log(pos[:1], h, v, peds=[ped((1.0, 0.0), (1.0, 0.0), T=0)])  # T = 0
    yield make_log(linear((0, 0), (0, 0), 10), 0.0, 0.0, peds=[ped((1.0, 0.0), (0.0, 0.0), T=10)])  # all still


def test_episode_metrics_kernel_equals_the_numpy_definitions():
    from baselines.orca_planner import OrcaPlanner
    from bench.runner import run_episodes
    from envs.scenarios import get_scene
    from planners.simple import StraightToGoal

    logs = list(_hand_built_logs())
    scenes = [get_scene("random_crowd", i) for i in range(6)] + \
        [get_scene("geometric_100", i) for i in range(0, 100, 9)]
    for planner in (OrcaPlanner(), StraightToGoal()):
        logs += [log for log, _ in run_episodes(planner, scenes)]
    defined = {k: 0 for k in ("mean_d", "psi", "psb", "tcr", "pcr", "gsr")}
    for log in logs:
        got, want = M.episode_metrics(log), _reference_social(log)
        for k, w in want.items():
            if np.isnan(w):
                assert np.isnan(got[k]), k
            else:
                assert got[k] == pytest.approx(w, rel=1e-12, abs=1e-12), k
                defined[k] += w != 0
    assert all(n > 0 for n in defined.values()), defined  # every metric was nonzero somewhere


# --- non-finite logs -------------------------------------------------------------------------
METRIC_FUNCTIONS = [M.mean_min_distance, M.personal_space_intrusion, M.passing_side_bias, M.ttc_infraction_rate,
                    M.path_cutoff_rate, M.group_split_rate, M.outcome_flags, M.planner_latency, M.episode_metrics]


@pytest.mark.parametrize("field,index", [("robot_states", (3, 0)), ("robot_states", (2, 3)),
                                         ("ped_positions", (3, 1, 0)), ("ped_velocities", (0, 0, 1)),
                                         ("actions", (4, 1))])
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_log_is_rejected_by_every_metric(field, index, bad):
    T = 10
    pos, th, v = straight_robot(T)
    log = make_log(pos, th, v, peds=[ped((3.0, 1.0), (-0.5, 0.0), T), ped((5.0, -1.0), (-0.5, 0.0), T)])
    arr = getattr(log, field).copy()
    arr[index] = bad
    setattr(log, field, arr)
    for f in METRIC_FUNCTIONS:
        with pytest.raises(ValueError, match=re.escape(f"EpisodeLog.{field}") + ".*" + re.escape(str(index))):
            f(log)


def test_only_the_first_bad_index_is_named_and_latency_may_be_nan():
    T = 6
    pos, th, v = straight_robot(T)
    log = make_log(pos, th, v, peds=[ped((3.0, 1.0), (0.0, 0.0), T)], latency=[np.nan] * T)
    m = M.episode_metrics(log)  # non-finite latencies are ignored by design
    assert math.isnan(m["latency_median_ms"]) and m["mean_d"] > 0
    log.ped_positions = log.ped_positions.copy()
    log.ped_positions[4, 0, 1] = np.nan
    log.ped_positions[2, 0, 0] = np.inf
    with pytest.raises(ValueError, match=r"ped_positions has the non-finite value inf at index \(2, 0, 0\)"):
        M.episode_metrics(log)
    log.ped_positions = log.ped_positions.astype(object)
    log.ped_positions[2, 0, 0] = "far"
    with pytest.raises(ValueError, match="EpisodeLog.ped_positions: expected a numeric array, got dtype object"):
        M.mean_min_distance(log)


def test_kernel_refuses_non_finite_input_of_direct_callers():
    from bench.metrics_kernel import social_metrics

    T = 4
    pos, th, v = straight_robot(T)
    log = make_log(pos, th, v, peds=[ped((2.0, 1.0), (0.0, 0.0), T)])
    rp, rv, pp, pv = (np.ascontiguousarray(a) for a in M._pre_action(log))
    args = (M.HALL_INTIMATE, M.HALL_PERSONAL, M.HALL_SOCIAL, M.PSB_MIN_SPEED, math.cos(M.PSB_MAX_ANGLE),
            M.TTC_THRESHOLD, M.CUTOFF_HORIZON, M.CUTOFF_MIN_SPEED, M.GROUP_MAX_SPEED_DIFF, M.GROUP_MIN_TOGETHER)
    assert np.isfinite(social_metrics(rp, rv, pp, pv, *args)[0])
    pp[1, 0, 0] = np.nan  # before the fix: MeanD from the other samples, PSI as if the NaN step were far
    with pytest.raises(ValueError, match="non-finite pedestrian"):
        social_metrics(rp, rv, pp, pv, *args)
    rv[0, 1] = np.inf
    with pytest.raises(ValueError, match="non-finite robot"):
        social_metrics(rp, rv, pp.copy() * 0, pv, *args)


class _ErrorPlanner:
    """Drives straight, then fails at step ``fail_at``: raises (``mode`` "raise"), returns NaN ("nan"),
    or raises in reset ("reset")."""

    def __init__(self, mode, fail_at=3):
        self.mode, self.fail_at = mode, fail_at

    def reset(self, scene_info):
        if self.mode == "reset":
            raise RuntimeError("reset failed")
        self.steps = 0

    def act(self, obs):
        self.steps += 1
        if self.steps > self.fail_at:
            if self.mode == "raise":
                raise RuntimeError("planner exploded")
            return float("nan"), 0.0
        return 1.0, 0.0


@pytest.mark.parametrize("mode", ["raise", "nan", "reset"])
def test_errored_episodes_still_get_metrics(mode):
    """A planner error ends the episode early (mark_error) with a finite log, so the finite check never fires."""
    from bench.runner import run_episodes
    from tests.helpers import make_scene

    scene = make_scene(peds=[(3.0, 0.5, -0.5, 0.0), (4.0, -2.0, 0.0, 0.5)], suite="test", index=0, seed=0)
    (log, m), = list(run_episodes(_ErrorPlanner(mode), [scene]))
    assert log.outcome is Outcome.ERROR and m["error"] == 1.0
    assert m["num_steps"] == (0.0 if mode == "reset" else 3.0)
    again = M.episode_metrics(log)
    assert all((math.isnan(a) and math.isnan(b)) or a == b for a, b in zip(m.values(), again.values()))


# --- edge cases: known answers, the same from both paths ---------------------------------------
def _edge_cases():
    """(name, log, expected (MeanD, PSI, PSB, TCR, PCR, GSR)) for the edge cases of the social metrics."""
    nan = float("nan")
    cases = []
    pos, th, v = straight_robot(8)
    cases.append(("empty crowd", make_log(pos, th, v), (nan, 0.0, nan, 0.0, 0.0, nan)))
    cases.append(("no action, one pedestrian",
                  make_log(pos[:1], th, v, peds=[ped((1.0, 0.0), (-1.0, 0.0), T=0)], latency=[]), (nan,) * 6))
    cases.append(("no action, empty crowd", make_log(pos[:1], th, v, latency=[]), (nan,) * 6))
    # one step: robot at the origin driving +x at 1 m/s, a pedestrian at (1.2, 0.3) walking -x at 1 m/s.
    # d = sqrt(1.53) > D_per; on its left (+1); TTC (2.4 - sqrt(2.4^2 - 4 c)) / 4 = 0.43 s; inside its corridor
    pos1, th1, v1 = straight_robot(1)
    cases.append(("one step", make_log(pos1, th1, v1, peds=[ped((1.2, 0.3), (-1.0, 0.0), T=1)]),
                  (math.sqrt(1.53), 0.0, 1.0, 1.0, 1.0, nan)))
    # a single pedestrian head-on at y = 0.6: closest at t = 15 (d = sqrt(0.61)), d < D_per at t = 14, 15;
    # it misses by 0.6 > D_int (no TTC infraction) and the robot stays 0.6 m beside its corridor
    T = 16
    pos16, th16, v16 = straight_robot(T)
    mean_d = sum(math.hypot(8.0 - 0.5 * t, 0.6) for t in range(T)) / T
    cases.append(("single pedestrian", make_log(pos16, th16, v16, peds=[ped((8.0, 0.6), (-1.0, 0.0), T)]),
                  (mean_d, 2 / 16, 1.0, 0.0, 0.0, nan)))
    # a single pedestrian standing at (2, 1): d < D_per at t = 6, 7; nobody to pass, no corridor, misses by 1 m
    mean_d = sum(math.hypot(2.0 - 0.25 * t, 1.0) for t in range(8)) / 8
    cases.append(("single pedestrian at rest", make_log(pos, th, v, peds=[ped((2.0, 1.0), (0.0, 0.0), 8)]),
                  (mean_d, 2 / 8, nan, 0.0, 0.0, nan)))
    still = linear((0.0, 0.0), (0.0, 0.0), 4)
    cases.append(("robot and pedestrian at rest", make_log(still, peds=[ped((1.0, 0.0), (0.0, 0.0), 4)]),
                  (1.0, 1.0, nan, 0.0, 0.0, nan)))
    # two pedestrians walking together at y = +-1 towards the robot: a group split on 6 of 20 steps
    # (test_gsr_robot_between_the_pair_vs_beside_it), passed on either side (PSB 0), d < D_per at t = 9..12
    T = 20
    pos20, th20, v20 = straight_robot(T)
    mean_d = sum(math.hypot(4.0 - 0.375 * t, 1.0) for t in range(T)) / T
    pair = [ped((4.0, 1.0), (-0.5, 0.0), T), ped((4.0, -1.0), (-0.5, 0.0), T)]
    cases.append(("two pedestrians moving together", make_log(pos20, th20, v20, peds=pair),
                  (mean_d, 4 / 20, 0.0, 0.0, 0.0, 6 / 20)))
    return cases


SOCIAL_KEYS = ("mean_d", "psi", "psb", "tcr", "pcr", "gsr")


def _assert_same(got: dict, want: dict):
    for k in SOCIAL_KEYS:
        if math.isnan(want[k]):
            assert math.isnan(got[k]), (k, got[k])
        else:
            assert got[k] == pytest.approx(want[k], rel=1e-12, abs=1e-12), (k, got[k], want[k])


@pytest.mark.parametrize("name,log,expected", _edge_cases(), ids=[c[0] for c in _edge_cases()])
def test_edge_cases_known_answers_from_both_paths(name, log, expected):
    want = dict(zip(SOCIAL_KEYS, expected))
    _assert_same(_reference_social(log), want)  # the NumPy definitions
    _assert_same(M.episode_metrics(log), want)  # the compiled pass


@pytest.mark.parametrize("peds,groups", [
    ((), None),  # empty crowd
    ([(3.0, 0.4, -0.8, 0.0)], None),  # a single pedestrian, head-on
    ([(2.5, 0.3, 0.0, 0.0)], None),  # a single pedestrian at rest
    ([(4.0, 0.8, -0.6, 0.0), (4.0, -0.8, -0.6, 0.0)], [0, 0]),  # two walking together
], ids=["empty crowd", "single pedestrian", "single pedestrian at rest", "group"])
def test_simulated_edge_cases_agree(peds, groups):
    from bench.runner import run_episodes
    from planners.simple import StraightToGoal
    from tests.helpers import make_scene

    scene = make_scene(goal=(6.0, 0.0), peds=peds, groups=groups, suite="test", index=0, seed=0)
    (log, m), = list(run_episodes(StraightToGoal(), [scene]))
    assert log.num_steps > 1
    _assert_same(m, _reference_social(log))
    if len(peds) == 0:
        assert math.isnan(m["mean_d"]) and m["psi"] == 0.0
    else:
        assert np.isfinite(m["mean_d"])


def _circling_log(path, outcome):
    """A robot log along ``path`` (T+1, 2) whose goal is (10, 0)."""
    log = make_log(path, 0.0, 1.0, outcome=outcome)
    log.goal = np.array([10.0, 0.0])
    return log


@pytest.mark.parametrize("steps_after, outcome, expected", [
    (16, Outcome.SUCCESS, 0.0),   # 16 x 0.25 = 4.0 s after first coming within 1 m: not more than 4 s
    (17, Outcome.SUCCESS, 1.0),   # 4.25 s: a late arrival counts
    (30, Outcome.TIMEOUT, 1.0),   # lingering until the time limit
    (5, Outcome.COLLISION, 0.0),  # the episode ended 1.25 s later
])
def test_goal_circling_counts_episodes_that_linger_near_the_goal(steps_after, outcome, expected):
    approach = linear((0.0, 0.0), (4.0, 0.0), 9)[:, :]  # x = 0, 1, ..., 9 at dt = 0.25: (9, 0) is 1 m from the goal
    approach[:, 0] = np.arange(10.0)
    angles = np.linspace(0.0, 2 * np.pi, steps_after + 1)[1:]
    circle = np.column_stack([10.0 - 0.9 * np.cos(angles), 0.9 * np.sin(angles)])  # 0.9 m around the goal
    log = _circling_log(np.vstack([approach, circle]), outcome)
    assert log.num_steps - 9 == steps_after
    assert M.goal_circling(log) == expected
    assert M.episode_metrics(log)["goal_circling"] == expected


def test_goal_circling_is_zero_far_from_the_goal_and_aggregates_in_percent():
    far = _circling_log(linear((0.0, 0.0), (0.5, 0.0), 40), Outcome.TIMEOUT)  # ends at x = 5, 5 m short
    assert M.goal_circling(far) == 0.0
    df = pd.DataFrame([{**M.episode_metrics(far), "planner": "p"}, {**M.episode_metrics(far), "planner": "p"}])
    df.loc[1, "goal_circling"] = 1.0
    assert M.aggregate(df, ["planner"], n_boot=50)["circ"].iloc[0] == 50.0
    # rows stored before the diagnostic existed: the column is absent and the rate is NaN, not 0
    assert np.isnan(M.aggregate(df.drop(columns="goal_circling"), ["planner"], n_boot=50)["circ"].iloc[0])

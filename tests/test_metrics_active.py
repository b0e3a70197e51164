"""Known-answer tests of every social metric with a pedestrian that enters mid-episode (``EpisodeLog.ped_active``).

Each log has T = 4 pre-action steps; pedestrian 1 (and 2 for GSR) is in the scene only from step 2.  Its rows
before that hold a decoy state that would change the metric if it were counted, so each test also checks the
value the same log gives with the mask dropped.  Both the NumPy definitions and the compiled pass of
``episode_metrics`` are checked.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from bench import metrics as M
from envs.types import EpisodeLog, Outcome

DT = 0.25
T = 4


def make_log(robot_xy, robot_speed, peds, active, heading=0.0) -> EpisodeLog:
    """Log over states 0..T: robot at ``robot_xy`` (T+1, 2) with ``robot_speed`` along ``heading``; ``peds``:
    (positions (T+1, 2), velocities (T+1, 2)) per pedestrian; ``active`` (T+1, N) or None."""
    robot_xy = np.asarray(robot_xy, float)
    states = np.column_stack([robot_xy, np.full(T + 1, heading), np.full(T + 1, robot_speed), np.zeros(T + 1)])
    n = len(peds)
    pos = np.stack([np.asarray(p, float) for p, _ in peds], axis=1) if n else np.zeros((T + 1, 0, 2))
    vel = np.stack([np.asarray(v, float) for _, v in peds], axis=1) if n else np.zeros((T + 1, 0, 2))
    actions = np.column_stack([np.full(T, robot_speed), np.zeros(T)])
    return EpisodeLog(dt=DT, robot_states=states, ped_positions=pos, ped_velocities=vel, ped_radii=np.full(n, 0.25),
                      ped_group_ids=np.full(n, -1), goal=robot_xy[-1] + 10.0, robot_radius=0.25, actions=actions,
                      applied_actions=actions.copy(), outcome=Outcome.TIMEOUT, planner_latency=np.full(T, 0.01),
                      ped_active=None if active is None else np.asarray(active, bool))


def rows(*values):
    """(T+1, 2) array from T+1 (x, y) pairs."""
    return np.asarray(values, float).reshape(T + 1, 2)


def still(x, y):
    return np.tile([x, y], (T + 1, 1)).astype(float)


#: pedestrian 0 always present, pedestrian 1 from step 2 on
ENTERS_AT_2 = np.array([[True, False], [True, False], [True, True], [True, True], [True, True]])
ORIGIN = still(0.0, 0.0)


def both_paths(log: EpisodeLog, name: str) -> tuple[float, float]:
    """(NumPy definition, compiled pass) of metric ``name`` on ``log``."""
    fn = {"mean_d": M.mean_min_distance, "psi": M.personal_space_intrusion, "psb": M.passing_side_bias,
          "tcr": M.ttc_infraction_rate, "pcr": M.path_cutoff_rate, "gsr": M.group_split_rate}[name]
    return fn(log), M.episode_metrics(log)[name]


def without_mask(log: EpisodeLog) -> EpisodeLog:
    log2 = make_log(log.robot_states[:, :2], float(log.robot_states[0, 3]),
                    [(log.ped_positions[:, j], log.ped_velocities[:, j]) for j in range(log.ped_positions.shape[1])],
                    None, heading=float(log.robot_states[0, 2]))
    return log2


def check(log, name, expected, expected_unmasked):
    for value in both_paths(log, name):
        if math.isnan(expected):
            assert math.isnan(value)
        else:
            assert value == pytest.approx(expected, abs=1e-12)
    for value in both_paths(without_mask(log), name):
        if math.isnan(expected_unmasked):
            assert math.isnan(value)
        else:
            assert value == pytest.approx(expected_unmasked, abs=1e-12)


def test_mean_d_ignores_an_absent_pedestrian_and_steps_without_anyone():
    # ped 1 (1 m away once present) has a decoy 0.3 m away before it enters
    decoy = rows((0.3, 0), (0.3, 0), (1, 0), (1, 0), (1, 0))
    log = make_log(ORIGIN, 0.0, [(still(3, 0), np.zeros((T + 1, 2))), (decoy, np.zeros((T + 1, 2)))], ENTERS_AT_2)
    check(log, "mean_d", (3 + 3 + 1 + 1) / 4, (0.3 + 0.3 + 1 + 1) / 4)
    # only the entering pedestrian: the steps before it enters have no nearest pedestrian
    alone = make_log(ORIGIN, 0.0, [(decoy, np.zeros((T + 1, 2)))], ENTERS_AT_2[:, 1:])
    check(alone, "mean_d", 1.0, (0.3 + 0.3 + 1 + 1) / 4)
    # nobody ever present: NaN, as without pedestrians
    never = make_log(ORIGIN, 0.0, [(decoy, np.zeros((T + 1, 2)))], np.zeros((T + 1, 1), bool))
    check(never, "mean_d", float("nan"), (0.3 + 0.3 + 1 + 1) / 4)


def test_psi_counts_intrusions_only_while_the_pedestrian_is_there():
    decoy = rows((0.3, 0), (0.3, 0), (1, 0), (1, 0), (1, 0))
    log = make_log(ORIGIN, 0.0, [(still(3, 0), np.zeros((T + 1, 2))), (decoy, np.zeros((T + 1, 2)))], ENTERS_AT_2)
    check(log, "psi", 2 / 4, 4 / 4)


def test_tcr_ignores_the_absent_pedestrian():
    # closing at 1 m/s from 1.5 m: TTC to D_int = 1.04 s < 1.5 s at every step, but it is there only at 2 and 3
    approach = (still(1.5, 0), np.tile([-1.0, 0.0], (T + 1, 1)))
    log = make_log(ORIGIN, 0.0, [(still(5, 0), np.zeros((T + 1, 2))), approach], ENTERS_AT_2)
    check(log, "tcr", 2 / 4, 4 / 4)


def test_pcr_ignores_the_corridor_of_an_absent_pedestrian():
    # walking at the robot from 0.5 m behind: the robot is in its 1.5 s corridor at every step
    behind = (still(-0.5, 0), np.tile([1.0, 0.0], (T + 1, 1)))
    log = make_log(ORIGIN, 0.0, [(still(5, 5), np.zeros((T + 1, 2))), behind], ENTERS_AT_2)
    check(log, "pcr", 2 / 4, 4 / 4)


def test_psb_takes_the_closest_approach_among_present_steps():
    # robot moving +x at 1 m/s; ped 1 head-on (-x), passing with the robot on its left (+1) once present;
    # its decoy rows before are closer and on the other side (-1)
    pos = rows((0.1, -0.5), (0.1, -0.4), (2.0, 0.5), (1.5, 0.5), (1.0, 0.5))
    vel = np.tile([-1.0, 0.0], (T + 1, 1))
    log = make_log(ORIGIN, 1.0, [(still(9, 9), np.zeros((T + 1, 2))), (pos, vel)], ENTERS_AT_2)
    check(log, "psb", 1.0, -1.0)


def test_gsr_groups_over_the_steps_both_are_present():
    # peds 1 and 2 walk side by side around the robot from step 2; before, their decoys are far apart
    enter = np.array([[True, False, False], [True, False, False], [True, True, True], [True, True, True],
                      [True, True, True]])
    v = np.tile([0.5, 0.0], (T + 1, 1))
    a = rows((10, 10), (10, 10), (0, 1), (0, 1), (0, 1))
    b = rows((-10, -10), (-10, -10), (0, -1), (0, -1), (0, -1))
    log = make_log(ORIGIN, 0.0, [(still(20, 0), np.zeros((T + 1, 2))), (a, v), (b, v)], enter)
    # co-present on steps 2 and 3, together on both -> a group, split on both: 2 of the 4 steps
    check(log, "gsr", 2 / 4, float("nan"))  # unmasked: together on 2 of 4 steps, not > 50 %: no group


def test_an_all_true_mask_gives_the_same_metrics_as_no_mask():
    rng = np.random.default_rng(3)
    peds = [(rng.uniform(-3, 3, (T + 1, 2)), rng.uniform(-1, 1, (T + 1, 2))) for _ in range(4)]
    robot = rng.uniform(-1, 1, (T + 1, 2))
    a = M.episode_metrics(make_log(robot, 0.7, peds, np.ones((T + 1, 4), bool)))
    b = M.episode_metrics(make_log(robot, 0.7, peds, None))
    assert a.keys() == b.keys()
    for k in a:
        assert (math.isnan(a[k]) and math.isnan(b[k])) or a[k] == b[k], k


def test_a_mask_of_the_wrong_shape_is_refused():
    log = make_log(ORIGIN, 0.0, [(still(3, 0), np.zeros((T + 1, 2)))], np.ones((T, 1), bool))
    with pytest.raises(ValueError, match="ped_active"):
        M.personal_space_intrusion(log)


def test_a_pedestrian_that_leaves_counts_only_until_it_leaves():
    # ped 1 is 1 m away at steps 0-1 and gone from step 2 (its rows then hold a 0.3 m decoy, closing fast)
    leaves = np.array([[True, True], [True, True], [True, False], [True, False], [True, False]])
    pos = rows((1, 0), (1, 0), (0.3, 0), (0.3, 0), (0.3, 0))
    vel = np.tile([-1.0, 0.0], (T + 1, 1))
    vel[:2] = 0.0
    log = make_log(ORIGIN, 0.0, [(still(3, 0), np.zeros((T + 1, 2))), (pos, vel)], leaves)
    check(log, "mean_d", (1 + 1 + 3 + 3) / 4, (1 + 1 + 0.3 + 0.3) / 4)
    check(log, "psi", 2 / 4, 4 / 4)
    check(log, "tcr", 0.0, 2 / 4)

"""Tests of the SFM and ORCA robot baselines and the shared holonomic tracking controller."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from baselines.holonomic_tracking import brake_turn_rate, track_holonomic_velocity
from baselines.orca_planner import OrcaPlanner
from baselines.sfm import SocialForcePlanner, social_force_velocity
from envs.robot import enforce_limits, unicycle_step
from envs.types import Observation, Outcome, RobotLimits
from planners.base import SceneInfo
from tests.helpers import make_scene, wall_map

DT = 0.25
LIMITS = RobotLimits()
R = 0.25
CONF = Path(__file__).resolve().parents[1] / "conf" / "planner"
PLANNERS = [OrcaPlanner, SocialForcePlanner]


def _obs(state, goal, peds=(), p=10):
    peds = np.asarray(peds, dtype=float).reshape(-1, 4)
    rows = np.zeros((p, 4))
    mask = np.zeros(p, dtype=bool)
    rows[:peds.shape[0]] = peds
    mask[:peds.shape[0]] = True
    return Observation(robot=np.asarray(state, float).copy(), goal=np.asarray(goal, float), pedestrians=rows,
                       pedestrian_mask=mask, local_map=np.zeros((50, 50), np.float32), time=0.0, robot_radius=R,
                       pedestrian_radii=np.full(p, R))


def _assert_within_limits(state, v, w):
    assert math.isfinite(v) and math.isfinite(w)
    assert LIMITS.v_min - 1e-12 <= v <= LIMITS.v_max + 1e-12
    assert abs(w) <= LIMITS.omega_max + 1e-12
    assert abs(v - state[3]) <= LIMITS.accel_max * DT + 1e-9
    assert abs(w - state[4]) <= LIMITS.alpha_max * DT + 1e-9


def _hand_rolled(planner, start, goal, peds=(), steps=100):
    """A minimal loop: constant-velocity pedestrians, the robot integrated as a unicycle with RobotLimits."""
    peds = np.asarray(peds, dtype=float).reshape(-1, 4).copy()
    planner.reset(SceneInfo(goal=np.asarray(goal, float), robot_radius=R, dt=DT, limits=LIMITS))
    state = np.array([start[0], start[1], start[2], 0.0, 0.0])
    min_dist, states = np.inf, [state.copy()]
    for _ in range(steps):
        v, w = planner.act(_obs(state, goal, peds))
        _assert_within_limits(state, v, w)
        new = state.copy()
        new[2] = state[2] + w * DT
        new[0] += v * DT * math.cos(new[2])
        new[1] += v * DT * math.sin(new[2])
        new[3], new[4] = v, w
        new_peds = peds.copy()
        new_peds[:, :2] += peds[:, 2:] * DT
        for s in np.linspace(0.0, 1.0, 6):  # swept distance over the step
            rp = state[:2] + s * (new[:2] - state[:2])
            pp = peds[:, :2] + s * (new_peds[:, :2] - peds[:, :2])
            if pp.shape[0]:
                min_dist = min(min_dist, float(np.min(np.linalg.norm(pp - rp, axis=1))))
        state, peds = new, new_peds
        states.append(state.copy())
        if np.linalg.norm(state[:2] - goal) < R:
            break
    return np.asarray(states), min_dist


# ---------------------------------------------------------------------------------------------
# tracking controller
# ---------------------------------------------------------------------------------------------


def test_tracking_straight_ahead_accelerates_within_limits():
    v, w = track_holonomic_velocity([1.0, 0.0], [0, 0, 0, 0.0, 0.0], DT, LIMITS)
    assert v == pytest.approx(LIMITS.accel_max * DT) and w == 0.0
    v, w = track_holonomic_velocity([0.6, 0.0], [0, 0, 0, 0.5, 0.0], DT, LIMITS)
    assert v == pytest.approx(0.6) and w == 0.0


def test_tracking_turns_without_overshoot():
    # desired direction 135 deg to the left, from rest: turn, then drive; never overshoot by more than 2 deg
    target = math.radians(135.0)
    v_des = np.array([math.cos(target), math.sin(target)])
    state = np.zeros(5)
    errs = []
    for _ in range(16):
        v, w = track_holonomic_velocity(v_des, state, DT, LIMITS)
        va, wa = enforce_limits(v, w, state[3], state[4], DT, LIMITS)
        assert (va, wa) == (v, w)  # the environment applies the command unchanged
        state = unicycle_step(state, v, w, DT)
        errs.append((target - state[2] + math.pi) % (2 * math.pi) - math.pi)
    assert min(errs) > -math.radians(2.0)
    assert abs(errs[-1]) < 1e-3 and state[3] == pytest.approx(1.0)


def test_brake_turn_rate_known_values():
    assert brake_turn_rate(0.0, DT, math.pi, math.pi) == 0.0
    w = brake_turn_rate(0.1, DT, math.pi, math.pi)
    assert w * DT + w * w / (2 * math.pi) == pytest.approx(0.1)
    assert brake_turn_rate(-3.0, DT, math.pi, math.pi) == -math.pi


def test_tracking_commands_always_feasible():
    rng = np.random.default_rng(0)
    for _ in range(500):
        state = np.array([0.0, 0.0, rng.uniform(-np.pi, np.pi), rng.uniform(0, 1), rng.uniform(-np.pi, np.pi)])
        v_des = rng.normal(size=2) * rng.choice([0.0, 0.3, 1.0, 3.0])
        v, w = track_holonomic_velocity(v_des, state, DT, LIMITS)
        _assert_within_limits(state, v, w)
        assert enforce_limits(v, w, state[3], state[4], DT, LIMITS) == (v, w)


def test_tracking_stop_and_bad_input():
    v, w = track_holonomic_velocity([0.0, 0.0], [0, 0, 0, 0.8, 1.0], DT, LIMITS)
    assert v == pytest.approx(0.8 - LIMITS.accel_max * DT) and w == pytest.approx(1.0 - LIMITS.alpha_max * DT)
    with pytest.raises(ValueError, match="v_des"):
        track_holonomic_velocity([np.nan, 0.0], np.zeros(5), DT, LIMITS)
    with pytest.raises(ValueError, match="robot_state"):
        track_holonomic_velocity([1.0, 0.0], np.zeros(3), DT, LIMITS)


# ---------------------------------------------------------------------------------------------
# planners in a hand-rolled loop
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("planner_cls", PLANNERS)
def test_reaches_goal_without_pedestrians(planner_cls):
    goal = np.array([6.0, 0.0])
    states, _ = _hand_rolled(planner_cls(), (0.0, 0.0, 0.0), goal)
    assert np.linalg.norm(states[-1, :2] - goal) < R
    assert len(states) - 1 <= 30  # 6 m at <= 1 m/s plus acceleration: about 6.5 s = 26 steps


@pytest.mark.parametrize("planner_cls", PLANNERS)
def test_reaches_goal_behind_the_robot(planner_cls):
    goal = np.array([-4.0, 1.0])
    states, _ = _hand_rolled(planner_cls(), (0.0, 0.0, 0.0), goal)
    assert np.linalg.norm(states[-1, :2] - goal) < R


@pytest.mark.parametrize("planner_cls", PLANNERS)
def test_avoids_oncoming_pedestrian_on_collision_course(planner_cls):
    # the pedestrian walks at 1 m/s straight at the robot's path, 0.4 m off its centre line:
    # without avoidance the centres would pass 0.4 m apart (< 0.5 m = the sum of radii)
    goal = np.array([8.0, 0.0])
    states, dmin = _hand_rolled(planner_cls(), (0.0, 0.0, 0.0), goal, peds=[(8.0, 0.4, -1.0, 0.0)])
    assert dmin > 2 * R
    assert np.linalg.norm(states[-1, :2] - goal) < R


def test_orca_avoids_exact_head_on_pedestrian():
    goal = np.array([8.0, 0.0])
    states, dmin = _hand_rolled(OrcaPlanner(), (0.0, 0.0, 0.0), goal, peds=[(8.0, 0.0, -1.0, 0.0)])
    assert dmin > 2 * R + 0.1  # the 0.15 m inflation keeps a margin
    assert np.linalg.norm(states[-1, :2] - goal) < R


def test_sfm_exact_head_on_only_brakes():
    """Documented limitation of the isotropic force: no lateral component on the line of travel.

    The robot brakes to a near stop but never sidesteps, so a pedestrian that ignores it walks into it.
    """
    goal = np.array([8.0, 0.0])
    states, dmin = _hand_rolled(SocialForcePlanner(), (0.0, 0.0, 0.0), goal, peds=[(8.0, 0.0, -1.0, 0.0)], steps=18)
    assert np.max(np.abs(states[:, 1])) < 1e-9
    assert np.max(states[:, 3]) > 0.9 and states[-1, 3] < 0.1
    assert dmin < 2 * R


def test_sfm_force_known_answer():
    # at rest, goal along +x, one pedestrian 1 m ahead: dv = dt * [KI (1, 0) + A exp((r - d) / B) (-1, 0)]
    new = social_force_velocity([0, 0], [0, 0], [5, 0], 0.4, [[1.0, 0.0, 0.0, 0.0]], [0.25], DT, 1.0)
    expected = DT * (1.0 - 2.0 * math.exp((0.65 - 1.0) / 1.0))
    np.testing.assert_allclose(new, [expected, 0.0], atol=1e-12)
    # the speed is capped at v_pref
    fast = social_force_velocity([0, 0], [3.0, 0.0], [5, 0], 0.4, np.zeros((0, 4)), [], DT, 1.0)
    np.testing.assert_allclose(fast, [1.0, 0.0])


def test_orca_planner_uses_pedestrian_velocities():
    # a pedestrian crossing from the left makes the robot deviate; a standing one 3 m to the side does not
    planner = OrcaPlanner()
    planner.reset(SceneInfo(goal=np.array([6.0, 0.0]), robot_radius=R, dt=DT, limits=LIMITS))
    state = np.array([0.0, 0.0, 0.0, 1.0, 0.0])
    v_free, w_free = planner.act(_obs(state, [6.0, 0.0], [(0.0, 3.0, 0.0, 0.0)]))
    assert (v_free, w_free) == pytest.approx((1.0, 0.0))
    v, w = planner.act(_obs(state, [6.0, 0.0], [(1.5, 1.5, 0.0, -1.0)]))
    assert (v, w) != pytest.approx((1.0, 0.0))


# ---------------------------------------------------------------------------------------------
# API, config, batching, the shared simulator
# ---------------------------------------------------------------------------------------------


def test_metadata_and_bad_arguments():
    assert OrcaPlanner.metadata.name == "orca" and SocialForcePlanner.metadata.name == "sfm"
    for cls in PLANNERS:
        assert cls.metadata.kinematics == "holonomic (tracked)"
        assert cls.supports_batch
        with pytest.raises(ValueError, match="safety_inflation"):
            cls(safety_inflation=-0.1)
        with pytest.raises(RuntimeError, match="before reset"):
            cls().act(_obs(np.zeros(5), [1.0, 0.0]))
    with pytest.raises(ValueError, match="time_horizon"):
        OrcaPlanner(time_horizon=0.0)
    with pytest.raises(ValueError, match="B"):
        SocialForcePlanner(B=0.0)


@pytest.mark.parametrize("name, cls", [("orca", OrcaPlanner), ("sfm", SocialForcePlanner)])
def test_yaml_instantiates(name, cls):
    from hydra.utils import instantiate
    from omegaconf import OmegaConf

    cfg = OmegaConf.load(CONF / f"{name}.yaml")
    planner = instantiate(cfg)
    assert isinstance(planner, cls)
    assert planner.safety_inflation == 0.15
    assert set(cfg.keys()) - {"_target_"} <= set(cls.__init__.__code__.co_varnames)


@pytest.mark.parametrize("planner_cls", PLANNERS)
def test_simulator_episodes_feasible_and_batch_equals_single(planner_cls):
    from bench.runner import run_episodes
    from envs.scenarios import iter_scenes

    scenes = list(iter_scenes("random_crowd", 0, 6))
    single = [log for log, _ in run_episodes(planner_cls(), scenes, batch_size=1, metrics_fn=lambda log: {})]
    batch = sorted((log for log, _ in run_episodes(planner_cls(), scenes, batch_size=4, metrics_fn=lambda log: {})),
                   key=lambda log: log.index)  # lockstep episodes are handed out as they end
    for a, b in zip(single, batch):
        assert a.outcome is not Outcome.ERROR, a.error
        assert a.clipped_steps == 0  # commands are always within the limits
        assert np.all(np.isfinite(a.actions))
        np.testing.assert_array_equal(a.robot_states, b.robot_states)
    assert sum(log.outcome is Outcome.SUCCESS for log in single) >= 4


@pytest.mark.parametrize("planner_cls", PLANNERS)
def test_simulator_head_on_and_static_wall(planner_cls):
    from envs.simulator import CrowdSim

    from planners.base import SceneInfo

    def run(scene, planner):
        sim = CrowdSim(scene)
        planner.reset(SceneInfo.from_scene(scene, sim.config, 0, 0))
        obs = sim.observation()
        while not sim.done:
            sim.step(*planner.act(obs))
            obs = sim.observation()
        return sim.log()

    log = run(make_scene(peds=[(6.0, 0.4, -1.0, 0.0)], goal=(6.0, 0.0)), planner_cls())
    assert log.outcome is Outcome.SUCCESS
    # a wall across the way, goal diagonally behind it: slide around it, never touch it
    log = run(make_scene(goal=(5.0, 4.0), occupancy=wall_map()), planner_cls())
    assert log.outcome is Outcome.SUCCESS

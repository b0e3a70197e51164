import math

import numpy as np
import pytest

from envs.geometry import swept_min_distance
from envs.robot import enforce_limits
from envs.simulator import CrowdSim, SimConfig
from envs.types import Outcome, RobotLimits
from tests.helpers import make_scene, wall_map


def drive(sim, v, w, steps):
    for _ in range(steps):
        if sim.done:
            break
        sim.step(v, w)
    return sim


def test_limits_enforced_and_logged():
    lim = RobotLimits()
    v, w = enforce_limits(5.0, 10.0, 0.0, 0.0, 0.25, lim)
    assert v == pytest.approx(0.375) and w == pytest.approx(math.pi * 0.25)
    v, w = enforce_limits(-1.0, -10.0, 1.0, -3.0, 0.25, lim)
    assert v == pytest.approx(0.625) and w == pytest.approx(-math.pi)
    sim = CrowdSim(make_scene(), SimConfig())
    res = sim.step(2.0, 0.0)
    assert res.clipped
    log = sim.log()
    assert log.actions[0, 0] == 2.0 and log.applied_actions[0, 0] == pytest.approx(0.375)
    assert log.clipped_steps == 1


def test_nan_action_raises():
    sim = CrowdSim(make_scene(), SimConfig())
    with pytest.raises(ValueError, match="finite"):
        sim.step(float("nan"), 0.0)


def test_unicycle_heading_first_then_move():
    sim = CrowdSim(make_scene(v0=1.0), SimConfig())
    sim.robot[4] = 0.0
    sim.step(1.0, math.pi / 4)  # heading change pi/16 first
    th = math.pi / 16
    assert sim.robot[2] == pytest.approx(th)
    assert sim.robot[0] == pytest.approx(0.25 * math.cos(th)) and sim.robot[1] == pytest.approx(0.25 * math.sin(th))


def test_goal_reached_and_ttg():
    sim = CrowdSim(make_scene(goal=(3.0, 0.0)), SimConfig())
    drive(sim, 1.0, 0.0, 100)
    assert sim.outcome is Outcome.SUCCESS
    log = sim.log()
    assert np.linalg.norm(log.robot_states[-1, :2] - [3.0, 0.0]) < 0.25
    assert log.robot_states.shape == (log.num_steps + 1, 5)


def test_timeout_at_24_seconds():
    sim = CrowdSim(make_scene(goal=(6.0, 0.0)), SimConfig())
    drive(sim, 0.0, 0.0, 1000)
    assert sim.outcome is Outcome.TIMEOUT
    assert sim.log().num_steps == 97  # steps starting at 0 .. 24 s; the one starting at 24 s is truncated
    assert SimConfig().max_steps == 97


def test_swept_collision_catches_fast_crossing():
    # relative motion passes straight through the pedestrian inside one step:
    # at both step ends the centres are 1.0 m apart (> 0.5), but mid-step they coincide.
    r0, r1 = np.array([0.0, 0.0]), np.array([0.25, 0.0])
    p0, p1 = np.array([[0.125, 0.5]]), np.array([[0.125, -0.5]])
    assert np.linalg.norm(r0 - p0[0]) > 0.5 and np.linalg.norm(r1 - p1[0]) > 0.5
    assert swept_min_distance(r0, r1, p0, p1)[0] == pytest.approx(0.0, abs=1e-12)


def test_fast_passing_pedestrian_collides_in_sim():
    # head-on at 1 m/s each with a 0.46 m lateral offset: the centres are 0.52 m apart (> 0.5) at both
    # ends of the step, but 0.46 m apart mid-step, so a per-step end check would miss the collision.
    sc = make_scene(v0=1.0, peds=[(0.25, -0.46, -1.0, 0.0)], ped_goals=[(-30.0, -0.46)], speeds=[1.0])
    sim = CrowdSim(sc, SimConfig())
    res = sim.step(1.0, 0.0)
    end_d = np.linalg.norm(sim.robot[:2] - sim.ped_pos[0])
    assert end_d > 0.5 and np.linalg.norm(sc.ped_positions[0]) > 0.5
    assert res.outcome is Outcome.COLLISION


def test_map_collision_terminates():
    sc = make_scene(goal=(6.0, 0.0), occupancy=wall_map(x0=1.0, x1=1.3))
    sim = CrowdSim(sc, SimConfig())
    drive(sim, 1.0, 0.0, 50)
    assert sim.outcome is Outcome.COLLISION_MAP
    assert sim.robot[0] < 1.0


def test_pedestrians_ignore_invisible_robot_and_avoid_visible_one():
    # pedestrian walking straight at the robot that stands still
    sc = make_scene(goal=(0.0, 6.0), peds=[(4.0, 0.0, -1.0, 0.0)], ped_goals=[(-6.0, 0.0)], speeds=[1.0])
    blind = CrowdSim(sc, SimConfig(robot_visible=False))
    drive(blind, 0.0, 0.0, 30)
    assert blind.outcome is Outcome.COLLISION
    seen = CrowdSim(sc, SimConfig(robot_visible=True))
    drive(seen, 0.0, 0.0, 30)
    assert seen.outcome is not Outcome.COLLISION


def test_observation_nearest_first_and_map_crop():
    peds = [(5.0, 0.0, 0, 0), (2.0, 0.0, 0, 0), (3.0, 1.0, 0, 0)]
    sim = CrowdSim(make_scene(peds=peds, occupancy=wall_map(x0=2.0, x1=2.3, y0=3.0, y1=4.0)), SimConfig())
    obs = sim.observation()
    assert obs.pedestrian_mask.sum() == 3 and not obs.pedestrian_mask[3:].any()
    assert np.allclose(obs.pedestrians[:3, 0], [2.0, 3.0, 5.0])
    assert obs.local_map.shape == (50, 50) and obs.has_map
    # wall at x in [2, 2.3], y in [3, 4] -> ego col = x/0.2 + 25, row = y/0.2 + 25
    assert obs.local_map[int(3.5 / 0.2 + 25), int(2.15 / 0.2 + 25)] == 1.0
    assert obs.local_map[25, 25] == 0.0
    # rotate the robot by +90 deg: the wall (world +x, +y) is now at ego (+y -> x, -x -> y)
    sim.robot[2] = math.pi / 2
    crop = sim.local_map()
    assert crop[int(-2.15 / 0.2 + 25), int(3.5 / 0.2 + 25)] == 1.0


def test_standing_group_stays_put_and_walkers_reach_goals():
    sc = make_scene(goal=(0.0, -6.0), peds=[(3.0, 3.0, 0, 0), (3.8, 3.0, 0, 0), (-4.0, 2.0, 1.0, 0.0)],
                    ped_goals=[(3.0, 3.0), (3.8, 3.0), (4.0, 2.0)], speeds=[0.2, 0.2, 1.0], groups=[0, 0, -1])
    sim = CrowdSim(sc, SimConfig())
    drive(sim, 0.0, 0.0, 40)
    assert np.allclose(sim.ped_pos[:2], [[3.0, 3.0], [3.8, 3.0]], atol=1e-6)
    assert np.linalg.norm(sim.ped_pos[2] - [4.0, 2.0]) < 0.3

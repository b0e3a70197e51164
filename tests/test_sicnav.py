"""SICNav baseline: the symbolic ORCA line, the KKT lower level, avoidance, fallback, determinism, config."""

from __future__ import annotations

import math

import numpy as np
import pytest

from baselines.sicnav import GoalMatcher, SicnavConfig, SicnavPlanner, unicycle_rollout
from baselines.sicnav_ocp import NumericOrcaLines, OcpSettings, SicnavOCP, make_orca_line_function
from planners.base import SceneInfo
from envs.orca import OrcaParams, agent_orca_line, orca_velocities, preferred_velocities
from envs.simulator import CrowdSim, SimConfig
from tests.helpers import make_scene

DT = 0.25
K = 4


# ---------------------------------------------------------------------------------------------
# The symbolic half-plane equals envs.orca.agent_orca_line
# ---------------------------------------------------------------------------------------------


def _branch(p, v, R, tau):
    """Which branch of agent_orca_line a case takes (to check that the random cases cover all)."""
    if p @ p <= R * R:
        return "overlap"
    w = v - p / tau
    dot1 = w @ p
    if dot1 < 0 and dot1 * dot1 > R * R * (w @ w):
        return "cutoff"
    return "left" if p[0] * w[1] - p[1] * w[0] > 0 else "right"


def test_symbolic_orca_line_matches_numpy_on_every_branch():
    f = make_orca_line_function()
    rng = np.random.default_rng(7)
    seen = set()
    worst = 0.0
    for i in range(1500):
        R = rng.uniform(0.3, 1.0)
        p = rng.uniform(-3, 3, 2)
        if i % 4 == 0:  # overlapping discs
            p = p / np.linalg.norm(p) * R * rng.uniform(0.05, 0.99)
        v, va = rng.uniform(-2, 2, 2), rng.uniform(-1, 1, 2)
        tau, dt = rng.choice([2.0, 5.0]), 0.25
        q_ref, d_ref = agent_orca_line(p, v, va, R, tau, dt)
        q, d = (np.asarray(o).ravel() for o in f(p, v, va, R, tau, dt))
        worst = max(worst, np.max(np.abs(q - q_ref)), np.max(np.abs(d - d_ref)))
        seen.add(_branch(p, v, R, tau))
    assert seen == {"overlap", "cutoff", "left", "right"}
    assert worst < 1e-12


def test_numeric_lines_are_the_pairwise_orca_lines():
    lines = NumericOrcaLines(2.0, DT, 10.0, 0.01)
    rng = np.random.default_rng(3)
    pos = rng.uniform(-4, 4, (4, 2))
    pos[3] = pos[0] + [11.0, 0.0]  # out of neighbour range of pedestrian 0
    vel = rng.uniform(-1, 1, (4, 2))
    radii = np.array([0.25, 0.3, 0.25, 0.2])
    out = lines(pos, vel, radii)
    assert out.shape == (4, 3, 5)
    for i in range(4):
        for c, j in enumerate(j for j in range(4) if j != i):
            q, d = agent_orca_line(pos[j] - pos[i], vel[i] - vel[j], vel[i], radii[i] + radii[j] + 0.02, 2.0, DT)
            np.testing.assert_allclose(out[i, c, :2], q, atol=1e-12)
            np.testing.assert_allclose(out[i, c, 2:4], d, atol=1e-12)
            assert out[i, c, 4] == float(np.linalg.norm(pos[j] - pos[i]) < 10.0)
    assert out[0, 2, 4] == 0.0


# ---------------------------------------------------------------------------------------------
# The KKT lower level reproduces envs.orca for a fixed robot plan
# ---------------------------------------------------------------------------------------------

H_KKT = 3


@pytest.fixture(scope="module", params=["frozen", "symbolic"])
def kkt_ocp(request):
    return SicnavOCP(OcpSettings(), H_KKT, ped_lines=request.param)


def _orca_with_robot(pos, vel, goals, radii, robot, controls):
    """Direct ORCA rollout (envs.orca) of pedestrians that see the robot following ``controls``."""
    rxy, rvel = unicycle_rollout(robot, controls, DT)
    r_all = np.vstack([robot[:2], rxy])
    v_all = np.vstack([robot[3] * np.array([math.cos(robot[2]), math.sin(robot[2])]), rvel])
    n = pos.shape[0]
    p, v = pos.copy(), vel.copy()
    vels, poss = [], []
    for k in range(K):
        P = np.vstack([p, r_all[k]])
        V = np.vstack([v, v_all[k]])
        pref = np.vstack([preferred_velocities(p, goals), v_all[k]])
        nv = orca_velocities(P, V, pref, np.append(radii, 0.25), np.ones(n + 1), DT, OrcaParams(), None,
                             np.append(np.ones(n, dtype=bool), False))[:n]
        p, v = p + DT * nv, nv
        vels.append(nv)
        poss.append(p)
    return np.stack(vels, axis=1), np.stack(poss, axis=1)


def test_kkt_lower_level_reproduces_orca_for_a_fixed_plan(kkt_ocp):
    """Pinned robot plan, cold-started KKT variables: the pedestrians' velocities at steps 1..K-1
    equal envs.orca's.  Tolerance 2e-3 m/s: the QP's slack absorbs violation / (1 + w_xi) = 1e-4 of a
    1 m/s violation, and IPOPT stops at constraint violation 1e-5 with rho = 1e-8."""
    ocp = kkt_ocp
    lines = NumericOrcaLines(2.0, DT, 10.0, 0.01)
    rng = np.random.default_rng(11)
    errors, robot_lines_active = [], 0
    cases = 0
    while cases < 6:
        robot = np.array([0.0, 0.0, rng.uniform(-np.pi, np.pi), rng.uniform(0.3, 1.0), 0.0])
        pos = rng.uniform(-2.0, 2.0, (H_KKT, 2))
        if np.min(np.linalg.norm(pos, axis=1)) < 0.7 or np.min(
                [np.linalg.norm(pos[a] - pos[b]) for a in range(H_KKT) for b in range(a)]) < 0.6:
            continue
        cases += 1
        vel = rng.uniform(-1, 1, (H_KKT, 2))
        goals = rng.uniform(-6, 6, (H_KKT, 2))
        radii = np.full(H_KKT, 0.25)
        v_seq = np.clip(robot[3] + np.cumsum(rng.uniform(-0.3, 0.3, K)), 0.0, 1.0)
        w_seq = np.cumsum(rng.uniform(-0.7, 0.7, K))
        controls = np.column_stack([v_seq, w_seq])
        pv, pp = _orca_with_robot(pos, vel, goals, radii, robot, controls)
        # the robot changes the pedestrians' choice in these cases (otherwise the test would not test it)
        pv_blind, _ = _orca_with_robot(pos, vel, goals, radii, robot + [50.0, 50.0, 0, 0, 0], controls)
        robot_lines_active += int(np.max(np.abs(pv_blind[:, 1:] - pv[:, 1:])) > 1e-2)
        vals = dict(x0=robot, goal=[5.0, 5.0], r_robot=[0.25], ped_r=radii, ped_p0=pos, ped_vel0=pv[:, 0],
                    ped_goal=goals, ped_vmax=np.ones(H_KKT))
        if ocp.frozen:
            vals["ped_plines"] = np.stack([lines(pp[:, k - 1], pv[:, k - 1], radii) for k in range(1, K)], axis=1)
        params = ocp.P.pack(vals)
        x_init = ocp.X.pack({"u": controls})  # pedestrian velocities and multipliers start at 0
        res = ocp.solve(params, x_init, fixed_controls=controls)
        assert res.success, res.status
        errors.append(np.max(np.abs(ocp.X.unpack(res.x, "hv") - pv[:, 1:])))
    assert robot_lines_active >= 2
    assert max(errors) < 2e-3, errors


# ---------------------------------------------------------------------------------------------
# Closed loop
# ---------------------------------------------------------------------------------------------


def _crossing_scene():
    # a pedestrian crossing the robot's straight path so that driving straight collides (checked below)
    return make_scene(robot=(0.0, 0.0, 0.0), goal=(6.0, 0.0), peds=[(3.0, -3.0, 0.0, 1.0)], ped_goals=[(3.0, 8.0)],
                      speeds=[1.0])


def _run(planner, scene, config=SimConfig(), max_steps=200):
    sim = CrowdSim(scene, config)
    planner.reset(SceneInfo.from_scene(scene, config, 0, 0))
    obs = sim.observation()
    actions, infos, min_sep = [], [], math.inf
    while not sim.done and len(actions) < max_steps:
        v, w = planner.act(obs)
        actions.append((v, w))
        infos.append(planner.step_info())
        min_sep = min(min_sep, sim.step(v, w).min_separation)
        obs = sim.observation()
    return sim, np.asarray(actions), infos, min_sep


@pytest.fixture(scope="module")
def planners():
    return {"nonreactive": SicnavPlanner(robot_in_lower_level=False),
            "cvmm": SicnavPlanner(name="mpc_cvmm", privileged=False, human_model="cv", robot_in_lower_level=False),
            "sicnav": SicnavPlanner()}


def test_straight_line_collides_in_the_crossing_case():
    sim = CrowdSim(_crossing_scene(), SimConfig())
    while not sim.done:
        sim.step(1.0, 0.0)
    assert sim.outcome.value == "collision"


@pytest.mark.parametrize("variant", ["nonreactive", "cvmm"])
def test_mpc_avoids_a_crossing_pedestrian(planners, variant):
    sim, actions, infos, min_sep = _run(planners[variant], _crossing_scene())
    assert sim.outcome.value == "success"
    assert min_sep > 0.0
    assert sum(i["solve_failed"] for i in infos) == 0
    lim = SimConfig().limits
    assert np.all(actions[:, 0] >= lim.v_min - 1e-9) and np.all(actions[:, 0] <= lim.v_max + 1e-9)
    assert np.all(np.abs(actions[:, 1]) <= lim.omega_max + 1e-9)
    assert np.all(np.abs(np.diff(actions[:, 0])) <= lim.accel_max * DT + 1e-6)
    assert np.all(np.abs(np.diff(actions[:, 1])) <= lim.alpha_max * DT + 1e-6)


def test_reactive_sicnav_succeeds_when_pedestrians_do_react(planners):
    """The original algorithm's assumption (the pedestrian yields per ORCA) holds with a visible robot."""
    sim, _, infos, min_sep = _run(planners["sicnav"], _crossing_scene(), SimConfig(robot_visible=True))
    assert sim.outcome.value == "success" and min_sep > 0.0
    info = infos[0]
    assert set(info) >= {"solve_ms", "solve_failed", "fallback", "iterations"}


def test_failed_solve_falls_back_without_raising():
    pl = SicnavPlanner(max_iter=0, accept_violation=1e-12)
    scene = make_scene(robot=(0.0, 0.0, 0.0), goal=(6.0, 0.0),
                       peds=[(2.0, 0.3, -1.0, 0.0), (2.0, -0.6, -1.0, 0.0), (3.0, 1.0, -1.0, -0.2)],
                       ped_goals=[(-5.0, 0.3), (-5.0, -0.6), (-5.0, -1.0)], speeds=[1.0, 1.0, 1.0])
    sim, actions, infos, _ = _run(pl, scene, max_steps=6)
    assert all(i["solve_failed"] == 1 and i["fallback"] == 1 for i in infos)
    assert np.all(np.isfinite(actions))
    lim = SimConfig().limits
    assert np.all(actions[:, 0] >= lim.v_min) and np.all(actions[:, 0] <= lim.v_max)


def test_deterministic_for_a_fixed_scene(planners):
    scene = make_scene(robot=(0.0, 0.0, 0.5), goal=(5.0, 3.0),
                       peds=[(2.0, 1.0, -0.5, 0.0), (3.0, 3.5, 0.0, -0.8)], ped_goals=[(-4.0, 1.0), (3.0, -4.0)],
                       speeds=[1.0, 1.0])
    pl = planners["sicnav"]
    _, a1, _, _ = _run(pl, scene, max_steps=12)
    _, a2, _, _ = _run(pl, scene, max_steps=12)  # same instance, reset
    _, a3, _, _ = _run(SicnavPlanner(), scene, max_steps=12)  # fresh instance
    np.testing.assert_array_equal(a1, a2)
    np.testing.assert_array_equal(a1, a3)


# ---------------------------------------------------------------------------------------------
# Privileged goals and configuration
# ---------------------------------------------------------------------------------------------


def test_goal_matcher_recovers_goals_of_shuffled_pedestrians():
    goals = np.array([[5.0, 0.0], [0.0, 5.0], [-5.0, 0.0]])
    pos = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, -1.0]])
    m = GoalMatcher(goals, DT)
    rng = np.random.default_rng(0)
    first = m.update(np.hstack([pos, np.zeros((3, 2))]))
    assert np.all(np.isnan(first))  # at rest: no information yet
    for _ in range(3):
        vel = preferred_velocities(pos, goals)
        pos = pos + DT * vel
        order = rng.permutation(3)
        got = m.update(np.hstack([pos, vel])[order])
        np.testing.assert_array_equal(got, goals[order])


@pytest.mark.parametrize("key,value", [("goal_weight", -1.0), ("terminal_goal_weight", -0.1), ("omega_weight", -2.0),
                                       ("horizon", 0), ("max_iter", -1), ("human_model", "sfm"),
                                       ("complementarity", "exact"), ("kkt_ped_lines", "none")])
def test_bad_config_names_the_key(key, value):
    with pytest.raises(ValueError, match=key):
        SicnavPlanner(**{key: value})


def test_unknown_key_is_rejected():
    with pytest.raises(ValueError, match="horizn"):
        SicnavPlanner(horizn=4)


def test_planner_yaml_variants():
    from hydra import compose, initialize
    from hydra.utils import instantiate

    want = {"sicnav": ("sicnav", True, "orca", True), "sicnav_np": ("sicnav_np", False, "orca", True),
            "mpc_cvmm": ("mpc_cvmm", False, "cv", False)}
    with initialize(version_base="1.3", config_path="../conf"):
        for name, (meta_name, privileged, model, in_lower) in want.items():
            cfg = compose(config_name="evaluate", overrides=[f"planner={name}"])
            assert cfg.planner._target_ == "baselines.sicnav.SicnavPlanner"
            pl = instantiate(cfg.planner, _convert_="all")
            assert (pl.metadata.name, pl.metadata.privileged) == (meta_name, privileged)
            assert (pl.config.human_model, pl.config.robot_in_lower_level) == (model, in_lower)
    assert SicnavConfig().uses_kkt and not SicnavConfig(robot_in_lower_level=False).uses_kkt

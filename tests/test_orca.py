"""Tests of envs/orca.py (RVO2's ORCA for all agents at once)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from envs.orca import (Obstacles, OrcaParams, agent_orca_line, benchmark_orca, orca_step, orca_velocities,
                       preferred_velocities)
from envs.types import OccupancyMap

DT = 0.25
R = 0.25


def _simulate(pos, goals, steps, radii=None, vmax=None, obstacles=None, params=OrcaParams()):
    pos = np.array(pos, dtype=float)
    goals = np.array(goals, dtype=float)
    n = pos.shape[0]
    radii = np.full(n, R) if radii is None else np.asarray(radii, float)
    vmax = np.ones(n) if vmax is None else np.asarray(vmax, float)
    vel = np.zeros_like(pos)
    traj = [pos.copy()]
    for _ in range(steps):
        pref = preferred_velocities(pos, goals)
        pos, vel = orca_step(pos, vel, pref, radii, vmax, DT, params, obstacles)
        traj.append(pos.copy())
    return np.asarray(traj)


def _min_pair_distance(traj):
    """Smallest centre distance over all pairs, at the steps and at the step midpoints."""
    mids = 0.5 * (traj[1:] + traj[:-1])
    pts = np.concatenate([traj, mids], axis=0)
    d = np.linalg.norm(pts[:, :, None, :] - pts[:, None, :, :], axis=-1)
    n = traj.shape[1]
    d[:, np.arange(n), np.arange(n)] = np.inf
    return float(d.min())


def _point_polygon_distance(p, poly):
    """Signed distance: positive outside the polygon, negative inside."""
    best = np.inf
    inside = False
    K = poly.shape[0]
    for i in range(K):
        a, b = poly[i], poly[(i + 1) % K]
        ab = b - a
        s = np.clip((p - a) @ ab / (ab @ ab), 0.0, 1.0)
        best = min(best, float(np.linalg.norm(p - a - s * ab)))
        if (a[1] > p[1]) != (b[1] > p[1]):
            x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
            if p[0] < x:
                inside = not inside
    return -best if inside else best


def _segments_cross(p, q, a, b):
    def orient(u, v, w):
        return (v[0] - u[0]) * (w[1] - u[1]) - (v[1] - u[1]) * (w[0] - u[0])
    return (orient(p, q, a) * orient(p, q, b) < 0) and (orient(a, b, p) * orient(a, b, q) < 0)


# ---------------------------------------------------------------------------------------------
# agent half-plane
# ---------------------------------------------------------------------------------------------


def test_agent_line_leg_known_answer():
    # A at 0 moving +x at 1, B at (2, 0) moving -x at 1, R = 0.5, tau = 2:
    # w = (1, 0), det(p, w) = 0 -> right leg, direction (-sqrt15/4, 1/4), u = (-1/8, -sqrt15/8).
    point, direction = agent_orca_line([2.0, 0.0], [2.0, 0.0], [1.0, 0.0], 0.5, 2.0, DT)
    s15 = math.sqrt(15.0)
    np.testing.assert_allclose(direction, [-s15 / 4, 0.25], atol=1e-12)
    np.testing.assert_allclose(point, [1.0 - 1.0 / 16, -s15 / 16], atol=1e-12)


def test_agent_line_cutoff_known_answer():
    # both at rest 3 m apart, R = 0.5, tau = 2: w = (-1.5, 0) -> cut-off circle,
    # u = (R/tau - |w|) w_hat = (1.25, 0); A may approach at up to 0.625 m/s.
    point, direction = agent_orca_line([3.0, 0.0], [0.0, 0.0], [0.0, 0.0], 0.5, 2.0, DT)
    np.testing.assert_allclose(direction, [0.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(point, [0.625, 0.0], atol=1e-12)


def test_agent_line_overlap_uses_time_step():
    # overlapping at rest: cut-off circle of horizon dt pushes A away from B at (R - |p|)/dt * 0.5
    point, direction = agent_orca_line([0.4, 0.0], [0.0, 0.0], [0.0, 0.0], 0.5, 2.0, DT)
    np.testing.assert_allclose(direction, [0.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(point, [-0.5 * (0.5 - 0.4) / DT, 0.0], atol=1e-12)


def test_kernel_matches_reference_line_with_one_neighbour():
    """With one neighbour and no obstacles, the new velocity is the projection of v_pref on the half-plane."""
    rng = np.random.default_rng(3)
    params = OrcaParams()
    checked = 0
    for _ in range(200):
        pos = rng.uniform(-3, 3, size=(2, 2))
        vel = rng.uniform(-1, 1, size=(2, 2))
        pref = rng.uniform(-1, 1, size=(2, 2)) * 0.5
        radii = np.array([0.25, 0.3])
        vmax = np.array([5.0, 5.0])  # large disc: the half-plane alone decides
        new = orca_velocities(pos, vel, pref, radii, vmax, DT, params)
        Rc = radii.sum() + 2 * params.radius_margin
        point, d = agent_orca_line(pos[1] - pos[0], vel[0] - vel[1], vel[0], Rc, params.time_horizon, DT)
        x = pref[0]
        viol = d[0] * (point[1] - x[1]) - d[1] * (point[0] - x[0])
        expected = x if viol <= 0 else point + ((x - point) @ d) * d
        if np.linalg.norm(expected) < 5.0 - 1e-6:
            np.testing.assert_allclose(new[0], expected, atol=1e-9)
            checked += 1
    assert checked > 150


# ---------------------------------------------------------------------------------------------
# known answers from the C++ RVO2 library
# ---------------------------------------------------------------------------------------------

#: Obstacle sets of the reference cases (counter-clockwise polygons; a 2-vertex entry is a segment).
_RVO2_OBSTACLE_SETS = [
    [],
    [[[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]],
    [[[0.0, 0.0], [2.0, 0.0], [2.0, 0.6], [0.6, 0.6], [0.6, 2.0], [0.0, 2.0]]],
    [[[-1.0, 1.0], [1.0, 1.2]], [[1.5, -1.5], [2.5, -1.5], [2.5, -0.5], [1.5, -0.5]]],
]

#: (obstacle set, positions, velocities, preferred velocities, physical radii, max speeds, RVO2's new velocities).
#: The expected velocities are one ``doStep`` of the RVO2 C++ library (single precision) through its Python
#: binding ``pyrvo`` 0.4.3 (agents added with radius + 0.01, neighbour distance 10, 10 neighbours, horizons
#: 2 / 0.5 s, time step 0.25 s), generated once outside the project.  Each case has at least two agents whose result depends on
#: the neighbours (set 0) or on the obstacles (sets 1-3).
_RVO2_CASES = [  # noqa: E501
    (0, [[-1.066,0.273],[-0.162,0.55],[2.152,-1.271],[-0.953,-0.545],[1.373,-2.297]], [[0.543,-0.092],[0.263,-0.697],[-0.526,0.191],[0.629,0.359],[-0.472,0.364]],
     [[0.969,-0.248],[0.162,-0.55],[-0.861,0.509],[0.868,0.496],[-0.513,0.858]], [0.285,0.277,0.346,0.292,0.285], [0.824,1.074,0.875,1.222,1.372],
     [[0.548233,0.085909],[0.312286,-0.758687],[-0.537393,0.391268],[0.498841,0.047072],[-0.471994,0.400624]]),
    (0, [[0.467,-0.103],[1.411,0.135],[-0.834,-0.908],[0.302,2.336],[-1.992,-2.395]], [[-0.474,-0.063],[-0.273,-0.07],[0.523,0.836],[0.044,-0.543],[0.713,0.855]],
     [[-0.467,0.103],[-0.995,-0.095],[0.676,0.736],[-0.128,-0.992],[0.639,0.769]], [0.293,0.286,0.238,0.301,0.267], [0.804,0.794,0.646,1.2,0.9],
     [[-0.291146,-0.030206],[-0.465218,-0.080766],[0.256524,0.592884],[0.040904,-0.530836],[0.575191,0.69221]]),
    (0, [[-1.422,-1.087],[0.033,0.753],[2.33,0.46],[2.331,-1.665],[-2.081,-1.999]], [[0.651,0.291],[-0.014,-0.513],[-0.792,-0.148],[-0.296,0.144],[0.366,0.614]],
     [[0.794,0.607],[-0.033,-0.753],[-0.981,-0.194],[-0.814,0.581],[0.721,0.693]], [0.308,0.255,0.286,0.247,0.221], [1.334,0.732,0.724,1.395,0.604],
     [[0.591991,0.232072],[0.034888,-0.448619],[-0.710245,-0.140456],[-0.625106,0.312681],[0.435464,0.418553]]),
    (0, [[-2.304,2.073],[-1.034,-2.114],[0.624,0.708],[-1.455,2.375],[-1.341,-0.389]], [[0.5,-0.392],[0.516,0.876],[-0.197,-0.449],[0.111,-0.355],[0.509,0.161]],
     [[0.743,-0.669],[0.439,0.898],[-0.624,-0.708],[0.522,-0.853],[0.96,0.279]], [0.291,0.246,0.322,0.216,0.214], [1.077,1.181,1.074,0.853,1.396],
     [[0.696285,-0.604428],[0.471139,0.810916],[-0.164455,-0.367303],[0.633663,-0.468903],[0.557835,0.368451]]),
    (1, [[2.242,-0.285],[0.568,1.158],[1.361,2.338],[1.145,-0.8],[-0.651,0.705]], [[-0.808,0.302],[-0.242,-0.85],[-0.28,-0.422],[-0.484,0.572],[0.386,-0.39]],
     [[-0.992,0.126],[-0.44,-0.898],[-0.503,-0.864],[-0.82,0.573],[0.651,-0.705]], [0.253,0.322,0.313,0.248,0.206], [0.947,1.338,1.052,0.991,0.719],
     [[-0.794747,0.21937],[-0.197396,-0.652],[-0.419054,-0.55344],[-0.422283,0.820102],[0.021716,0.001674]]),
    (1, [[2.048,-1.357],[-0.321,-0.804],[-1.393,2.831],[-0.177,0.993],[2.663,0.177]], [[-0.568,0.298],[0.255,0.507],[0.282,-0.281],[0.255,-0.838],[-0.888,-0.209]],
     [[-0.834,0.552],[0.321,0.804],[0.441,-0.897],[0.175,-0.984],[-0.998,-0.066]], [0.207,0.209,0.27,0.252,0.271], [0.622,0.71,1.214,0.862,1.198],
     [[-0.542144,0.3049],[0.126659,0.17],[0.364243,-0.741752],[0.177301,-0.462],[-0.924724,-0.113346]]),
    (1, [[0.166,0.864],[2.848,1.979],[1.496,-0.686],[0.241,2.467],[0.882,0.764]], [[0.098,-0.511],[-0.63,-0.288],[-0.613,0.299],[-0.054,-0.6],[-0.864,-0.692]],
     [[-0.166,-0.864],[-0.821,-0.571],[-0.909,0.417],[-0.097,-0.995],[-0.756,-0.655]], [0.325,0.314,0.32,0.332,0.336], [1.08,1.316,0.705,1.061,0.91],
     [[0.175307,-0.058],[-0.803404,-0.569355],[-0.689482,0.147103],[-0.118748,-0.779903],[-0.072,0.04069]]),
    (2, [[0.284,2.523],[2.511,-0.128],[1.183,-0.72],[-0.244,-0.678],[1.042,1.148]], [[0.102,-1.066],[-0.455,0.229],[-0.24,0.954],[0.581,0.627],[-0.327,-0.621]],
     [[0.287,-0.958],[-0.879,0.477],[-0.244,0.97],[0.577,0.817],[-0.242,-0.348]], [0.222,0.307,0.318,0.338,0.286], [1.225,0.886,1.327,1.181,0.66],
     [[-0.014502,-0.582],[-0.377894,0.453138],[-0.042581,0.784],[0.516457,0.336685],[-0.292,-0.474125]]),
    (2, [[-0.774,2.242],[2.443,0.738],[-0.895,-1.457],[1.753,-0.518],[1.572,2.198]], [[0.377,-0.531],[-0.391,0.084],[0.576,0.6],[-0.49,0.962],[-0.077,-0.51]],
     [[0.737,-0.676],[-0.999,0.038],[0.601,0.8],[-0.586,0.81],[-0.483,-0.875]], [0.215,0.299,0.295,0.32,0.217], [0.984,1.244,1.185,1.391,1.08],
     [[0.507076,-0.741527],[-0.361242,0.053171],[0.601,0.8],[-0.237842,0.376],[-0.090423,-0.464578]]),
    (2, [[2.62,0.36],[1.065,2.464],[-0.312,-0.692],[0.468,2.34],[1.036,-0.454]], [[-0.679,-0.02],[0.088,-0.742],[0.274,0.178],[0.201,-0.792],[-0.237,1.022]],
     [[-0.972,0.235],[-0.157,-0.988],[0.598,0.802],[0.211,-0.978],[-0.185,0.983]], [0.226,0.228,0.28,0.27,0.232], [0.827,1.025,1.21,1.324,0.961],
     [[-0.725996,-0.038616],[0.139856,-0.786957],[0.332317,0.344389],[-0.070062,-0.12],[-0.212762,0.424]]),
    (2, [[0.941,1.206],[2.462,-0.402]], [[-0.121,-0.359],[-0.603,0.47]],
     [[-0.141,-0.406],[-0.81,0.586]], [0.299,0.291], [0.729,1.293],
     [[-0.064,-0.594],[-0.556505,0.322239]]),
    (3, [[-0.906,1.557],[0.025,1.606]], [[0.149,-0.621],[-0.07,-0.582]],
     [[0.503,-0.864],[-0.016,-1.0]], [0.335,0.284], [0.855,0.798],
     [[0.057504,-0.396008],[-0.073657,-0.423433]]),
    (3, [[2.429,0.377],[2.762,-1.325],[0.563,1.524]], [[-0.412,-0.175],[-0.877,0.182],[-0.403,-1.005]],
     [[-0.988,-0.153],[-0.902,0.433],[-0.347,-0.938]], [0.204,0.217,0.296], [1.316,0.864,0.647],
     [[-0.795618,-0.099595],[-0.07,-0.09726],[-0.42452,-0.1628]]),
    (3, [[2.732,0.915],[0.381,0.349],[1.388,1.551],[2.962,-0.971],[-1.222,-0.499]], [[-0.713,-0.257],[-0.655,-0.421],[-0.725,-0.593],[-0.109,0.071],[0.591,0.392]],
     [[-0.948,-0.318],[-0.381,-0.349],[-0.667,-0.745],[-0.95,0.312],[0.926,0.378]], [0.243,0.242,0.35,0.255,0.23], [0.678,1.132,1.109,0.825,0.961],
     [[-0.642799,-0.215623],[-0.447428,-0.414738],[-0.55135,-0.012197],[-0.394,0.26637],[0.117148,0.127635]]),
]


@pytest.mark.parametrize("case", range(len(_RVO2_CASES)))
def test_matches_rvo2_reference(case):
    obst_set, pos, vel, pref, radii, vmax, expected = _RVO2_CASES[case]
    polys = [np.array(p) for p in _RVO2_OBSTACLE_SETS[obst_set]]
    obstacles = Obstacles.from_polygons(polys) if polys else None
    new = orca_velocities(pos, vel, pref, radii, vmax, DT, OrcaParams(), obstacles)
    np.testing.assert_allclose(new, expected, atol=2e-5)


# ---------------------------------------------------------------------------------------------
# behaviour
# ---------------------------------------------------------------------------------------------


def test_single_agent_moves_at_preferred_velocity():
    pos = np.array([[0.0, 0.0]])
    goal = np.array([[3.0, 4.0]])
    pref = preferred_velocities(pos, goal)
    np.testing.assert_allclose(pref, [[0.6, 0.8]])
    new = orca_velocities(pos, np.zeros((1, 2)), pref, [R], [1.0], DT)
    np.testing.assert_allclose(new, [[0.6, 0.8]], atol=1e-12)
    capped = orca_velocities(pos, np.zeros((1, 2)), pref, [R], [0.5], DT)
    np.testing.assert_allclose(capped, [[0.3, 0.4]], atol=1e-12)
    near = preferred_velocities(pos, np.array([[0.3, -0.4]]))  # within 1 m: raw offset
    np.testing.assert_allclose(near, [[0.3, -0.4]])
    np.testing.assert_allclose(preferred_velocities(pos, goal, [0.5]), [[0.3, 0.4]])


def test_far_agents_and_zero_neighbours_are_ignored():
    pos = np.array([[0.0, 0.0], [0.6, 0.0]])
    pref = np.array([[1.0, 0.0], [-1.0, 0.0]])
    vel = pref.copy()
    free = orca_velocities(pos, vel, pref, [R, R], [1, 1], DT, OrcaParams(max_neighbors=0))
    np.testing.assert_allclose(free, pref)
    far = np.array([[0.0, 0.0], [20.0, 0.0]])
    np.testing.assert_allclose(orca_velocities(far, vel, pref, [R, R], [1, 1], DT), pref)


def test_head_on_pair_passes_without_overlap():
    traj = _simulate([[-4.0, 0.0], [4.0, 0.02]], [[4.0, 0.0], [-4.0, 0.0]], steps=60)
    assert _min_pair_distance(traj) >= 2 * R
    np.testing.assert_allclose(traj[-1], [[4.0, 0.0], [-4.0, 0.0]], atol=0.05)
    # they really had to deviate sideways
    assert np.max(np.abs(traj[:, :, 1])) > 0.1


def test_ten_agents_on_a_circle_swap():
    rng = np.random.default_rng(0)
    n = 10
    ang = 2 * np.pi * np.arange(n) / n
    start = 4.0 * np.stack([np.cos(ang), np.sin(ang)], axis=1) + rng.uniform(-0.03, 0.03, size=(n, 2))
    goals = -4.0 * np.stack([np.cos(ang), np.sin(ang)], axis=1)
    traj = _simulate(start, goals, steps=int(30 / DT))
    assert _min_pair_distance(traj) >= 2 * R
    assert np.max(np.linalg.norm(traj[-1] - goals, axis=1)) < 0.1


def test_wall_is_never_crossed():
    wall = np.array([[-0.1, -1.5], [0.1, -1.5], [0.1, 1.5], [-0.1, 1.5]])
    obstacles = Obstacles.from_polygons([wall])
    goal = np.array([2.0, 2.0])  # behind the wall, up and to the right: the agent slides along it
    traj = _simulate([[-1.0, 0.0]], [goal], steps=100, obstacles=obstacles)[:, 0, :]
    for t in range(traj.shape[0]):
        assert _point_polygon_distance(traj[t], wall) >= R - 1e-6
        if t:
            for i in range(4):
                assert not _segments_cross(traj[t - 1], traj[t], wall[i], wall[(i + 1) % 4])
    assert np.linalg.norm(traj[-1] - goal) < 0.1  # it slid around the wall end and arrived
    assert np.any((traj[:, 0] > -0.5) & (traj[:, 0] < -0.1) & (np.abs(traj[:, 1]) < 1.5))  # it met the wall


def test_head_on_wall_blocks_and_stops():
    wall = np.array([[-0.1, -1.5], [0.1, -1.5], [0.1, 1.5], [-0.1, 1.5]])
    traj = _simulate([[-2.0, 0.0]], [[2.0, 0.0]], steps=60, obstacles=Obstacles.from_polygons([wall]))[:, 0, :]
    assert np.all(traj[:, 0] <= -0.1 - R + 1e-6)


def test_non_convex_l_shape_is_not_penetrated():
    # L-shape with its concave vertex at (1, 1); the agent aims through the inner corner
    L = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 1.0], [1.0, 1.0], [1.0, 3.0], [0.0, 3.0]])
    obstacles = Obstacles.from_polygons([L])
    np.testing.assert_array_equal(obstacles.is_convex, [True, True, True, False, True, True])
    for start in ([2.5, 2.5], [1.6, 2.8], [2.8, 1.6]):
        traj = _simulate([start], [[-1.0, -1.0]], steps=60, obstacles=obstacles)[:, 0, :]
        d = np.array([_point_polygon_distance(p, L) for p in traj])
        assert d.min() >= R - 1e-6, (start, d.min())
        # it ends nestled in the corner, i.e. it was pressing towards the obstacle
        assert np.linalg.norm(traj[-1] - [1.0, 1.0]) < 0.6


def test_two_vertex_segment_obstacle():
    seg = np.array([[0.0, -1.0], [0.0, 1.0]])
    traj = _simulate([[-2.0, 0.0]], [[2.0, 0.0]], steps=40, obstacles=Obstacles.from_polygons([seg]))[:, 0, :]
    assert np.all(traj[:, 0] <= -R + 1e-6)


def test_occupancy_map_obstacles():
    grid = np.zeros((20, 20), dtype=bool)
    grid[5:15, 9:11] = True  # a 0.4 m x 2 m wall at x in [1.8, 2.2], y in [1, 3] (res 0.2)
    occ = OccupancyMap(grid, 0.2, (0.0, 0.0))
    obstacles = Obstacles.from_occupancy(occ)
    assert obstacles.num_vertices == 4 * len(occ.to_rectangles())
    traj = _simulate([[0.5, 2.0]], [[3.5, 2.0]], steps=40, obstacles=obstacles)[:, 0, :]
    dense = np.concatenate([traj[:-1] + s * (traj[1:] - traj[:-1]) for s in np.linspace(0, 1, 5)])
    assert not occ.is_occupied(dense).any()
    assert np.all(traj[:, 0] <= 1.8 - R + 1e-6)
    assert Obstacles.empty().num_vertices == 0


def test_active_mask_semantics():
    rng = np.random.default_rng(1)
    n = 6
    pos = np.stack([np.arange(n) * 1.0, rng.uniform(-0.5, 0.5, n)], axis=1)
    vel = rng.uniform(-1, 1, (n, 2))
    pref = rng.uniform(-1, 1, (n, 2))
    radii, vmax = np.full(n, R), np.ones(n)
    full = orca_velocities(pos, vel, pref, radii, vmax, DT)
    active = np.array([True, False, True, True, False, True])
    part = orca_velocities(pos, vel, pref, radii, vmax, DT, active=active)
    np.testing.assert_array_equal(part[active], full[active])
    np.testing.assert_array_equal(part[~active], vel[~active])
    # an inactive agent (a visible robot) still acts as a neighbour: the pedestrian reacts to it
    ped = np.array([[0.0, 0.0]])
    robot = np.array([[2.0, 0.0]])
    both = orca_velocities(np.vstack([ped, robot]), [[1.0, 0.0], [-1.0, 0.0]], [[1.0, 0.0], [-1.0, 0.0]],
                           [R, R], [1, 1], DT, active=np.array([True, False]))
    np.testing.assert_array_equal(both[1], [-1.0, 0.0])
    assert np.linalg.norm(both[0] - [1.0, 0.0]) > 0.05


def test_all_at_once_equals_crowdnav_per_pedestrian_simulators():
    """CrowdNav: one simulator per pedestrian, others with v_pref 0 and max speed 1 (module docstring)."""
    rng = np.random.default_rng(7)
    n = 8
    pos = rng.uniform(-3, 3, (n, 2))
    vel = rng.uniform(-1, 1, (n, 2))
    goals = rng.uniform(-3, 3, (n, 2))
    radii = rng.uniform(0.2, 0.3, n)
    vpref = rng.uniform(0.5, 1.5, n)
    pref = preferred_velocities(pos, goals)
    together = orca_velocities(pos, vel, pref, radii, vpref, DT)
    for i in range(n):
        pref_i = np.zeros_like(pref)
        pref_i[i] = pref[i]
        vmax_i = np.ones(n)
        vmax_i[i] = vpref[i]
        alone = orca_velocities(pos, vel, pref_i, radii, vmax_i, DT, active=np.arange(n) == i)
        np.testing.assert_allclose(alone[i], together[i], atol=1e-12)


def test_dense_crowd_uses_fallback_and_stays_bounded():
    # the centre agent overlaps four neighbours rushing in: infeasible program -> linearProgram3
    pos = np.array([[0.0, 0.0], [0.4, 0.0], [-0.4, 0.0], [0.0, 0.4], [0.0, -0.4]])
    vel = np.array([[0.0, 0.0], [-1.0, 0.0], [1.0, 0.0], [0.0, -1.0], [0.0, 1.0]])
    new = orca_velocities(pos, vel, -pos, np.full(5, R), np.full(5, 0.8), DT)
    assert np.all(np.isfinite(new))
    assert np.all(np.linalg.norm(new, axis=1) <= 0.8 + 1e-9)
    # zero max speed: the agent stays put
    still = orca_velocities(pos, vel, -pos, np.full(5, R), np.zeros(5), DT)
    np.testing.assert_allclose(still, 0.0, atol=1e-12)


@pytest.mark.parametrize("kwargs, name", [
    (dict(positions=[[0.0, np.nan], [1.0, 0.0]]), "positions"),
    (dict(velocities=np.zeros((3, 2))), "velocities"),
    (dict(pref_velocities=np.zeros((2, 3))), "pref_velocities"),
    (dict(radii=[0.25, -0.1]), "radii"),
    (dict(radii=[0.25]), "radii"),
    (dict(max_speeds=[1.0, np.inf]), "max_speeds"),
    (dict(dt=0.0), "dt"),
    (dict(active=np.array([1, 0])), "active"),
    (dict(obstacles=[np.zeros((4, 2))]), "obstacles"),
])
def test_bad_input_raises_naming_the_argument(kwargs, name):
    args = dict(positions=[[0.0, 0.0], [1.0, 0.0]], velocities=np.zeros((2, 2)), pref_velocities=np.zeros((2, 2)),
                radii=[0.25, 0.25], max_speeds=[1.0, 1.0], dt=DT)
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        orca_velocities(**args)


def test_bad_obstacles_and_params_raise():
    with pytest.raises(ValueError, match="counter-clockwise"):
        Obstacles.from_polygons([np.array([[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]])])
    with pytest.raises(ValueError, match=r"polygons\[0\]"):
        Obstacles.from_polygons([np.array([[0.0, 0.0]])])
    with pytest.raises(ValueError, match="zero-length"):
        Obstacles.from_polygons([np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 1.0]])])
    with pytest.raises(ValueError, match="time_horizon"):
        OrcaParams(time_horizon=-1.0)
    with pytest.raises(ValueError, match="max_neighbors"):
        OrcaParams(max_neighbors=2.5)
    with pytest.raises(ValueError, match="goals"):
        preferred_velocities(np.zeros((2, 2)), np.zeros((3, 2)))


def test_benchmark_reports_timings():
    out = benchmark_orca(5, repeats=20, seed=0)
    assert out["num_agents"] == 5 and out["repeats"] == 20
    assert 0 < out["median_us"] <= out["p90_us"]

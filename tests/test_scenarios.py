"""Tests of the scenario suites (envs/scenarios)."""

from __future__ import annotations

import collections
import math
from pathlib import Path

import numpy as np
import pytest

from envs.scenarios import (dump_yaml_suite, get_scene, iter_scenes, list_suites, load_yaml_suite, suite_size)
from envs.scenarios import geometric, maps, training
from envs.scenarios.common import pedestrians_from_states
from envs.types import Scene


def _signature(scene: Scene) -> bytes:
    parts = [scene.robot_start, scene.goal, scene.ped_positions, scene.ped_velocities, scene.ped_goals]
    return b"".join(np.round(p, 9).tobytes() for p in parts)


# --------------------------------------------------------------------------------------
# registry / API
# --------------------------------------------------------------------------------------
def test_list_and_sizes():
    eth_ucy = [f"eth_ucy{s}{m}" for s in ("", "_eth", "_hotel", "_univ", "_zara1", "_zara2") for m in ("", "_orca")]
    assert list_suites() == sorted(["circle_crossing", "crossing_encounters", "geometric", "geometric_100",
                                    "geometric_fig4", "group_encounters", "random_crowd", "training",
                                    "training_encounters"] + eth_ucy)
    assert suite_size("eth_ucy") == 500 and suite_size("eth_ucy_orca") == 500 and suite_size("eth_ucy_zara2") == 100
    assert suite_size("random_crowd") == 500
    assert suite_size("geometric_fig4") == 4
    assert suite_size("geometric") == 500
    assert suite_size("geometric_100") == 100
    assert suite_size("circle_crossing") == 500
    assert suite_size("training") is None
    assert suite_size("training_encounters") is None
    assert suite_size("crossing_encounters") is None and suite_size("group_encounters") is None


def test_figure_scenes_are_the_named_geometric_scenes():
    from envs.scenarios import FIGURE_SCENES
    for i, source in enumerate(FIGURE_SCENES):
        fig, geo = get_scene("geometric_fig4", i), get_scene("geometric", source)
        assert fig.meta["geometric_index"] == source and fig.index == i
        assert np.array_equal(fig.ped_positions, geo.ped_positions) and fig.category == geo.category


def test_unknown_suite_lists_known():
    with pytest.raises(ValueError, match="known suites.*random_crowd"):
        get_scene("no_such_suite", 0)
    with pytest.raises(ValueError, match="known suites"):
        suite_size("nope")


@pytest.mark.parametrize("name,bad", [("random_crowd", 500), ("random_crowd", -1), ("geometric", 1000),
                                      ("geometric_100", 100), ("circle_crossing", 500)])
def test_index_out_of_range_names_range(name, bad):
    with pytest.raises(ValueError, match=r"valid range: 0\.\.\d+"):
        get_scene(name, bad)


def test_bad_index_types():
    with pytest.raises(ValueError, match="integer"):
        get_scene("random_crowd", 1.5)
    with pytest.raises(ValueError, match="integer"):
        get_scene("random_crowd", True)
    with pytest.raises(ValueError, match="index >= 0"):
        get_scene("training", -3)


def test_iter_scenes_ranges():
    scenes = list(iter_scenes("circle_crossing", 3, 6))
    assert [s.index for s in scenes] == [3, 4, 5]
    it = iter_scenes("training", 10)
    assert [next(it).index for _ in range(3)] == [10, 11, 12]
    assert len(list(iter_scenes("geometric_100", 95))) == 5
    with pytest.raises(ValueError, match="exceeds the size"):
        iter_scenes("random_crowd", 0, 501)
    with pytest.raises(ValueError, match="stop must be"):
        iter_scenes("random_crowd", 5, 2)


@pytest.mark.parametrize("name,index", [("random_crowd", 7), ("geometric", 463), ("geometric_100", 99),
                                        ("circle_crossing", 42), ("training", 123)])
def test_determinism(name, index):
    a, b = get_scene(name, index), get_scene(name, index)
    assert a.same_as(b)
    assert a.suite == name and a.index == index and a.seed >= 0
    assert not a.same_as(get_scene(name, index + 1 if index < 99 else index - 1))


# --------------------------------------------------------------------------------------
# random_crowd
# --------------------------------------------------------------------------------------
def test_random_crowd_first_scene_matches_draw_order():
    rng = np.random.RandomState(1010)
    n = rng.randint(1, 11)
    start = (rng.uniform(-7.5, 7.5), rng.uniform(-7.5, 7.5))
    while True:
        goal = (rng.uniform(-7.5, 7.5), rng.uniform(-7.5, 7.5))
        if math.dist(goal, start) > 5.0:
            break
    heading = rng.uniform(-np.pi, np.pi)
    first_ped = None
    while first_ped is None:
        p = (rng.uniform(-7.5, 7.5), rng.uniform(-7.5, 7.5))
        if math.dist(p, start) >= 1.2:
            first_ped = p
    s = get_scene("random_crowd", 0)
    assert s.seed == 1010
    assert s.num_pedestrians == n and 1 <= n <= 10
    np.testing.assert_array_equal(s.robot_start, [start[0], start[1], heading])
    np.testing.assert_array_equal(s.goal, goal)
    np.testing.assert_array_equal(s.ped_positions[0], first_ped)
    assert np.linalg.norm(s.goal - s.robot_start[:2]) > 5.0


def test_random_crowd_all_scenes():
    scenes = list(iter_scenes("random_crowd"))
    assert len(scenes) == 500
    assert len({_signature(s) for s in scenes}) == 500
    assert [s.seed for s in scenes] == list(range(1010, 1510))
    counts = collections.Counter(s.num_pedestrians for s in scenes)
    assert set(counts) == set(range(1, 11))
    for s in scenes:
        assert s.occupancy is None and s.robot_speed == 0.0
        assert np.all(np.abs(s.ped_positions) <= 7.5) and np.all(np.abs(s.ped_goals) <= 7.5)
        assert np.linalg.norm(s.goal - s.robot_start[:2]) > 5.0
        pts = np.vstack([s.robot_start[None, :2], s.ped_positions])
        d = np.linalg.norm(pts[:, None] - pts[None], axis=2) + np.eye(len(pts)) * 99
        assert d.min() >= 1.2
        g = np.vstack([s.goal[None], s.ped_goals])
        dg = np.linalg.norm(g[:, None] - g[None], axis=2) + np.eye(len(g)) * 99
        assert dg.min() >= 1.2
        assert np.all(s.ped_velocities == 0) and np.all(s.ped_pref_speeds == 1.0)
        assert np.all(s.ped_group_ids == -1) and np.all(s.ped_radii == 0.25)


# --------------------------------------------------------------------------------------
# circle_crossing
# --------------------------------------------------------------------------------------
def test_circle_crossing_geometry():
    scenes = list(iter_scenes("circle_crossing", 0, 100))
    for s in scenes:
        np.testing.assert_array_equal(s.robot_start, [0.0, -4.0, np.pi / 2])
        np.testing.assert_array_equal(s.goal, [0.0, 4.0])
        assert s.num_pedestrians == 5 and s.seed == 1000 + s.index
        np.testing.assert_allclose(s.ped_goals, -s.ped_positions)
        r = np.linalg.norm(s.ped_positions, axis=1)
        assert np.all(r >= 4.0 - 0.5 * math.sqrt(2) - 1e-9) and np.all(r <= 4.0 + 0.5 * math.sqrt(2) + 1e-9)
        pts = np.vstack([[0.0, -4.0], s.ped_positions])
        gls = np.vstack([[0.0, 4.0], s.ped_goals])
        for i in range(1, 6):  # each pedestrian vs every agent placed before it (positions and goals)
            for j in range(i):
                assert np.linalg.norm(pts[i] - pts[j]) >= 0.7 and np.linalg.norm(pts[i] - gls[j]) >= 0.7
    assert len({_signature(s) for s in scenes}) == 100


def test_circle_crossing_first_pedestrian_known_draws():
    rng = np.random.RandomState(1000)
    a = rng.random_sample() * 2 * np.pi
    nx, ny = rng.random_sample() - 0.5, rng.random_sample() - 0.5
    expected = np.array([4 * math.cos(a) + nx, 4 * math.sin(a) + ny])
    s = get_scene("circle_crossing", 0)
    if min(np.linalg.norm(expected - [0, -4]), np.linalg.norm(expected - [0, 4])) >= 0.7:
        np.testing.assert_allclose(s.ped_positions[0], expected)


# --------------------------------------------------------------------------------------
# geometric
# --------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def geometric_scenes():
    return list(iter_scenes("geometric"))


def test_geometric_counts_and_distinct(geometric_scenes):
    counts = collections.Counter(s.category for s in geometric_scenes)
    assert counts == {"group": 160, "yield": 130, "passing": 110, "overtaking": 60, "corridor": 40}
    assert len({_signature(s) + bytes(s.occupancy is not None) for s in geometric_scenes}) == 500
    # category blocks are contiguous, in the documented order
    cats = [s.category for s in geometric_scenes]
    assert cats[0] == "group" and cats[160] == "yield" and cats[290] == "passing"
    assert cats[400] == "overtaking" and cats[460] == "corridor" and cats[499] == "corridor"


def test_geometric_guarantees(geometric_scenes):
    for s in geometric_scenes:
        np.testing.assert_array_equal(s.robot_start, [0.0, 0.0, 0.0])
        np.testing.assert_array_equal(s.goal, [6.0, 0.0])
        assert s.robot_speed == 0.6 and s.robot_omega == 0.0
        assert 1 <= s.num_pedestrians <= 4
        assert np.linalg.norm(s.ped_positions, axis=1).min() >= 1.8
        end = s.ped_positions + s.ped_velocities * 24.0
        assert np.linalg.norm(end - s.goal, axis=1).min() >= 3.66
        speed = np.linalg.norm(s.ped_velocities, axis=1)
        np.testing.assert_allclose(s.ped_pref_speeds, np.maximum(speed, 0.2))
        standing = speed <= 0.05
        np.testing.assert_array_equal(s.ped_goals[standing], s.ped_positions[standing])
        if (~standing).any():
            t = np.linalg.norm(s.ped_goals[~standing] - s.ped_positions[~standing], axis=1) / speed[~standing]
            assert np.all((t >= 30.0 - 1e-9) & (t <= 35.0 + 1e-9))
        if s.category == "group":
            assert s.num_pedestrians >= 2 and np.all(s.ped_group_ids == 0)
            assert np.ptp(s.ped_positions[:, 1]) <= 4.1 + 1e-9
        else:
            assert np.all(s.ped_group_ids == -1)
        assert (s.occupancy is not None) == (s.category == "corridor")


def test_geometric_corridor_map(geometric_scenes):
    corridors = [s for s in geometric_scenes if s.category == "corridor"]
    widths = {s.meta["corridor_half_width"] for s in corridors}
    assert widths == {2.8, 3.2, 3.6}
    for s in corridors:
        occ = s.occupancy
        hw = s.meta["corridor_half_width"]
        assert occ.resolution == 0.1
        assert occ.shape[1] * occ.resolution == pytest.approx(20.0)
        # wall slab |y -+ hw| <= 0.15 occupied, inside free, over the whole length
        xs = np.linspace(-9.95, 9.95, 50)
        for y, occupied in ((hw, True), (hw - 0.1, True), (hw + 0.1, True), (hw - 0.2, False), (0.0, False),
                            (-hw, True), (-hw + 0.2, False)):
            assert np.all(occ.is_occupied(np.stack([xs, np.full_like(xs, y)], 1)) == occupied), (hw, y)
        assert int(occ.grid[:, 0].sum()) == 6  # two walls of exactly 3 cells = 0.3 m
        assert np.all(np.abs(s.ped_positions[:, 1]) < hw - 0.15 - 0.25)


def test_geometric_yield_crossers_arrive_on_time(geometric_scenes):
    for s in (x for x in geometric_scenes if x.category == "yield"):
        first = s.ped_positions[0]
        v = s.ped_velocities[0]
        assert v[0] == 0.0 and np.sign(v[1]) == -np.sign(first[1])
        cx = first[0]
        ratio = abs(first[1]) / abs(v[1]) / (cx / 0.8)
        assert min(abs(ratio - r) for r in (0.7, 0.85, 1.0, 1.15, 1.3)) < 1e-9


def test_thinning_is_even_and_distinct():
    assert geometric.thin_evenly(10, 4) == [0, 3, 6, 9]
    assert geometric.thin_evenly(5, 5) == [0, 1, 2, 3, 4]
    idx = geometric.thin_evenly(246, 130)
    assert len(set(idx)) == 130 and idx[0] == 0 and idx[-1] == 245
    assert max(np.diff(idx)) - min(np.diff(idx)) <= 1
    with pytest.raises(ValueError):
        geometric.thin_evenly(3, 4)
    pools = geometric.category_pool_sizes()
    for cat, target, _ in geometric.CATEGORIES:
        assert pools[cat] >= target


def test_geometric_100_is_a_stratified_copy():
    sub = list(iter_scenes("geometric_100"))
    assert collections.Counter(s.category for s in sub) == {"group": 32, "yield": 26, "passing": 22,
                                                            "overtaking": 12, "corridor": 8}
    sources = [s.meta["geometric_index"] for s in sub]
    assert sources == sorted(sources) and len(set(sources)) == 100
    for i, s in enumerate(sub):
        src = get_scene("geometric", s.meta["geometric_index"])
        assert s.index == i and s.suite == "geometric_100"
        assert s.replace(suite="geometric", index=src.index, meta=src.meta).same_as(src)


# --------------------------------------------------------------------------------------
# training
# --------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def training_scenes():
    return [get_scene("training", i) for i in range(400)]


def test_training_scenes_valid(training_scenes):
    for s in training_scenes[:200]:
        assert isinstance(s, Scene) and s.suite == "training" and s.seed == 2_000_000 + s.index
        np.testing.assert_array_equal(s.robot_start, [0.0, 0.0, 0.0])
        assert 0.0 <= s.robot_speed <= 1.0 and -np.pi <= s.robot_omega <= np.pi
        assert s.num_pedestrians <= 10
        assert np.all(np.abs(s.ped_positions) <= 7.5)
        if s.num_pedestrians:
            assert np.linalg.norm(s.ped_positions, axis=1).min() >= 0.8
        assert np.linalg.norm(s.goal) <= 7.0 + 1e-9
        assert s.category
        assert {"tier", "map_type", "threat", "static_field"} <= set(s.meta)
        if s.meta["static_field"]:
            assert np.all(s.ped_velocities == 0)
        if s.meta["tier"] == "at_goal":
            assert np.linalg.norm(s.goal) <= 0.3 and s.robot_speed <= 0.3
        for gid in set(s.ped_group_ids.tolist()) - {-1}:
            assert int((s.ped_group_ids == gid).sum()) >= 2
        if s.occupancy is not None:
            occ = s.occupancy
            assert occ.shape == (50, 50) and occ.resolution == 0.2 and occ.origin == (-5.0, -5.0)
            assert not occ.is_occupied(np.zeros((1, 2)))[0] and not occ.is_occupied(s.goal[None])[0]
            assert not occ.is_occupied(s.ped_positions).any()
            assert maps.start_is_clear(occ.grid)


def test_training_final_filter_holds(training_scenes):
    for s in training_scenes[:200]:
        occupied = np.zeros((50, 50), bool) if s.occupancy is None else s.occupancy.grid.copy()
        maps.draw_discs(occupied, s.ped_positions, 0.5, 0.2, (-5.0, -5.0))
        assert maps.goal_reachable(occupied, s.goal), s.index


def test_training_covers_map_types_tiers_threats(training_scenes):
    map_types = collections.Counter(s.meta["map_type"] for s in training_scenes)
    assert set(map_types) == set(maps.MAP_TYPES) | {"none"}
    tiers = collections.Counter(s.meta["tier"] for s in training_scenes)
    assert set(tiers) == {"at_goal", "hard", "medium", "easy"}
    assert tiers["hard"] > tiers["medium"] > tiers["at_goal"]
    threats = {s.meta["threat"] for s in training_scenes if s.meta["tier"] == "hard"}
    assert threats == set(training.THREAT_PROBS)
    assert any(s.meta["static_field"] for s in training_scenes)
    walking = [s for s in training_scenes if s.meta["threat"] == "group" and (s.ped_group_ids >= 0).any()
               and not s.meta["static_field"]]
    assert walking
    for s in walking:
        for gid in set(s.ped_group_ids.tolist()) - {-1}:
            v = s.ped_velocities[s.ped_group_ids == gid]
            assert np.abs(v - v.mean(axis=0)).max() < 0.3  # shared velocity + N(0, 0.04) noise


def test_training_pedestrian_speed_law(training_scenes):
    speeds = np.concatenate([np.linalg.norm(s.ped_velocities, axis=1) for s in training_scenes
                             if s.meta["tier"] in ("hard", "medium")])
    moving = speeds[speeds > 0]
    assert moving.max() <= 1.8 + 0.2  # clip + group noise
    assert 1.0 < np.median(moving) < 1.5


# --------------------------------------------------------------------------------------
# maps
# --------------------------------------------------------------------------------------
def test_reachability_known_answers():
    grid = np.zeros((50, 50), bool)
    grid[:, 35:37] = True  # a wall across the whole crop at x ~ 2.0 .. 2.4
    assert not maps.goal_reachable(grid, (4.0, 0.0))
    assert maps.goal_reachable(grid, (6.5, 0.0))  # out of crop: around the wall, outside the crop (free)
    room = np.zeros((50, 50), bool)
    room[10:40, 10] = room[10:40, 39] = room[10, 10:40] = room[39, 10:40] = True
    assert not maps.goal_reachable(room, (6.5, 0.0))  # sealed in: the component never meets the border
    assert maps.goal_reachable(room, (2.0, 2.0))
    assert maps.goal_reachable(grid, (-4.0, 2.0))
    door = grid.copy()
    door[22:28, 35:37] = False  # a 1.2 m door
    assert maps.goal_reachable(door, (4.0, 0.0))
    narrow = grid.copy()
    narrow[24:26, 35:37] = False  # a 0.4 m slit: closed once eroded by the robot radius
    assert not maps.goal_reachable(narrow, (4.0, 0.0))
    # two pedestrians 0.9 m apart (< 2 R_c) seal a 1.2 m door; far apart they do not
    sealed = door.copy()
    maps.draw_discs(sealed, np.array([[2.2, -0.45], [2.2, 0.45]]), 0.5, 0.2, (-5.0, -5.0))
    assert not maps.goal_reachable(sealed, (4.0, 0.0))


def test_draw_segment_and_rectangle_cells():
    grid = np.zeros((50, 50), bool)
    maps.draw_segment(grid, (-1.0, 0.0), (1.0, 0.0), 0.3, 0.2, (-5.0, -5.0))
    rows = np.flatnonzero(grid.any(axis=1))
    assert list(rows) == [24, 25]  # cell centres y = -0.1, 0.1 are within 0.15
    cols = np.flatnonzero(grid.any(axis=0))
    assert cols.min() == 19 and cols.max() == 30  # x centres -1.1 .. 1.1 (round caps)
    box = maps.grid_from_rectangles([[0.0, 0.0, 1.0, 0.4]], (50, 50), 0.2, (-5.0, -5.0))
    assert box.sum() == 5 * 2


@pytest.mark.parametrize("map_type", maps.MAP_TYPES)
def test_each_map_type_builds(map_type):
    rng = np.random.default_rng(3)
    grid = maps.make_procedural_map(map_type, np.array([3.0, 1.0]), rng)
    assert grid.shape == (50, 50) and grid.dtype == bool
    assert (grid.sum() == 0) == (map_type == "open")
    with pytest.raises(ValueError, match="map_type"):
        maps.make_procedural_map("castle", np.zeros(2), rng)


def test_pedestrians_from_states_known_answer():
    rng = np.random.default_rng(0)
    extra = np.random.default_rng(0).uniform(5.0, 10.0, size=2)
    out = pedestrians_from_states([[1.0, 2.0, 0.5, 0.0], [3.0, 4.0, 0.01, 0.0]], rng)
    np.testing.assert_allclose(out["ped_goals"][0], [1.0 + 0.5 * (25.0 + extra[0]), 2.0])
    np.testing.assert_array_equal(out["ped_goals"][1], [3.0, 4.0])
    np.testing.assert_array_equal(out["ped_velocities"][1], [0.0, 0.0])
    np.testing.assert_allclose(out["ped_pref_speeds"], [0.5, 0.2])


# --------------------------------------------------------------------------------------
# YAML suites
# --------------------------------------------------------------------------------------
def test_yaml_round_trip(tmp_path):
    originals = [get_scene("geometric", 0), get_scene("geometric", 470), get_scene("random_crowd", 3)]
    originals += [s for s in (get_scene("training", i) for i in range(20)) if s.occupancy is not None][:2]
    path = dump_yaml_suite(originals, tmp_path / "suite.yaml")
    loaded = load_yaml_suite(path)
    assert len(loaded) == len(originals)
    name = f"yaml:{path}"
    assert suite_size(name) == len(originals)
    for i, (a, b) in enumerate(zip(originals, loaded)):
        assert b.suite == name and b.index == i
        assert b.replace(suite=a.suite, index=a.index).same_as(a)
        assert get_scene(name, i).same_as(b)
    assert [s.index for s in iter_scenes(name, 1)] == list(range(1, len(originals)))
    with pytest.raises(ValueError, match="valid range"):
        get_scene(name, len(originals))


def test_yaml_hand_written_defaults_and_map(tmp_path):
    text = """
defaults:
  robot: {speed: 0.6}
scenes:
  - name: head_on
    category: passing
    robot: {start: [0, 0, 0], goal: [6, 0]}
    pedestrians:
      - {position: [4, 0], velocity: [-0.5, 0]}
      - {position: [3, 2], group: 1}
      - {position: [3, 3], group: 1, goal: [0, 5]}
    map:
      resolution: 0.5
      origin: [-1, -1]
      rows: ["########", "........", "........", "........"]
      allow_outside: true
"""
    path = tmp_path / "mine.yaml"
    path.write_text(text)
    (s,) = load_yaml_suite(path)
    assert s.robot_speed == 0.6 and s.category == "passing" and s.meta["name"] == "head_on"
    np.testing.assert_allclose(s.ped_goals[0], [4 - 0.5 * 30, 0])
    np.testing.assert_array_equal(s.ped_goals[1], [3, 2])
    assert list(s.ped_pref_speeds) == [0.5, 0.2, 1.0]
    assert list(s.ped_group_ids) == [-1, 1, 1]
    # the top line is the highest row (index 3): y in [0.5, 1.0)
    assert s.occupancy.is_occupied(np.array([[0.2, 0.75]]))[0]
    assert not s.occupancy.is_occupied(np.array([[0.2, 0.25]]))[0]


@pytest.mark.parametrize("body,match", [
    ("scenes: [{robot: {start: [0, 0, 0], goal: [1, 0]}, colour: red}]", "unknown key"),
    ("scenes: [{robot: {start: [0, 0], goal: [1, 0]}}]", "robot.start"),
    ("scenes: [{robot: {goal: [1, 0]}}]", "start"),
    ("scenes: [{robot: {start: [0, 0, 0], goal: [1, 0]}, pedestrians: [{velocity: [1, 0]}]}]", "position"),
    ("scenes: [{robot: {start: [0, 0, 0], goal: [1, 0]}, pedestrians: [{position: [0.1, 0]}]}]", "overlaps"),
    ("scenes: [{robot: {start: [0, 0, 0], goal: [1, 0]}, map: {resolution: 1, rows: ['x']}}]", "not allowed"),
    ("foo: 1", "unknown top-level"),
])
def test_yaml_errors(tmp_path, body, match):
    path = tmp_path / "bad.yaml"
    path.write_text(body)
    with pytest.raises(ValueError, match=match):
        load_yaml_suite(path)


def test_yaml_missing_file(tmp_path):
    with pytest.raises(ValueError, match="does not exist"):
        get_scene(f"yaml:{tmp_path / 'none.yaml'}", 0)


def test_training_non_trivial_mix_option():
    plain = [training.generate(i) for i in range(150)]
    mixed = [training.generate(i, non_trivial_mix=True) for i in range(150)]

    def share(scenes):
        m = [s for s in scenes if s.occupancy is not None and s.meta["tier"] != "at_goal"]
        return np.mean([s.meta["non_trivial"] for s in m])

    assert share(mixed) > share(plain) + 0.1
    for s in mixed[:50]:
        assert s.meta["non_trivial"] == training.line_of_sight_blocked(
            None if s.occupancy is None else s.occupancy.grid, s.goal)


# --------------------------------------------------------------------------------------
# training_encounters (pass-axis supplement)
# --------------------------------------------------------------------------------------
def test_encounter_scenes_put_an_open_encounter_on_the_goal_line():
    from envs.scenarios import encounters as E

    scenes = [get_scene("training_encounters", i) for i in range(120)]
    assert get_scene("training_encounters", 7).same_as(scenes[7])
    cats = {s.category for s in scenes}
    assert cats == {"head_on", "overtake"}
    assert 0.55 < np.mean([s.category == "head_on" for s in scenes]) < 0.85
    for s in scenes:
        assert s.suite == "training_encounters" and s.seed == E.SEED_OFFSET + s.index
        assert not s.meta["fallback"] and s.num_pedestrians >= 1
        assert E.GOAL_DISTANCE[0] - 1e-9 <= np.linalg.norm(s.goal) <= E.GOAL_DISTANCE[1] + 1e-9
        assert abs(np.arctan2(s.goal[1], s.goal[0])) <= E.GOAL_BEARING + 1e-9
        assert abs(s.robot_omega) <= E.W0_MAX and 0.0 <= s.robot_speed <= 1.0
        assert np.linalg.norm(s.ped_positions, axis=1).min() >= 0.8
        d = s.goal / np.linalg.norm(s.goal)
        along = s.ped_positions @ d
        lateral = np.abs(s.ped_positions @ np.array([-d[1], d[0]]))
        v_along = s.ped_velocities @ d
        on_line = (lateral < 1.5) & (along > 1.0)
        if s.category == "head_on":  # someone walks against the goal direction on the robot's line
            assert np.any(on_line & (v_along < -0.3)), s.index
        else:  # someone ahead walks with it, slower than the robot's top speed
            assert np.any(on_line & (v_along >= -1e-9) & (v_along < 0.65)), s.index
        occupied = np.zeros((50, 50), bool) if s.occupancy is None else s.occupancy.grid.copy()
        maps.draw_discs(occupied, s.ped_positions, 0.5, 0.2, (-5.0, -5.0))
        assert maps.goal_reachable(occupied, s.goal), s.index


# --------------------------------------------------------------------------------------
# crossing_encounters / group_encounters (yield- and group-axis supplements)
# --------------------------------------------------------------------------------------
def _goal_frame(s):
    d = s.goal / np.linalg.norm(s.goal)
    return s.ped_positions @ d, s.ped_positions @ np.array([-d[1], d[0]]), d


def _check_style_encounter_common(s, SE, suite):
    offset, kind = SE.SUITES[suite]
    assert s.suite == suite and s.seed == offset + s.index and s.category == kind
    assert not s.meta["fallback"] and s.num_pedestrians >= 1
    assert SE.GOAL_DISTANCE[0] - 1e-9 <= np.linalg.norm(s.goal) <= SE.GOAL_DISTANCE[1] + 1e-9
    assert abs(np.arctan2(s.goal[1], s.goal[0])) <= SE.GOAL_BEARING + 1e-9
    assert abs(s.robot_omega) <= SE.W0_MAX and 0.0 <= s.robot_speed <= 1.0
    assert np.linalg.norm(s.ped_positions, axis=1).min() >= 0.8
    occupied = np.zeros((50, 50), bool) if s.occupancy is None else s.occupancy.grid.copy()
    maps.draw_discs(occupied, s.ped_positions, 0.5, 0.2, (-5.0, -5.0))
    assert maps.goal_reachable(occupied, s.goal), s.index


def test_crossing_encounters_put_a_crosser_across_the_goal_line():
    from envs.scenarios import style_encounters as SE

    scenes = [get_scene("crossing_encounters", i) for i in range(80)]
    assert get_scene("crossing_encounters", 11).same_as(scenes[11])
    for s in scenes:
        _check_style_encounter_common(s, SE, "crossing_encounters")
        along, lateral, d = _goal_frame(s)
        v_across = s.ped_velocities @ np.array([-d[1], d[0]])
        # someone ahead walks toward the goal line, across it
        toward = (np.sign(lateral) * v_across < -0.3) & (along > 1.5) & (along < 7.5)
        assert toward.any(), s.index
        assert (s.ped_group_ids == -1).all()


def test_group_encounters_put_one_group_on_the_robots_way():
    from envs.scenarios import style_encounters as SE

    scenes = [get_scene("group_encounters", i) for i in range(80)]
    assert get_scene("group_encounters", 5).same_as(scenes[5])
    sizes, standing = [], []
    for s in scenes:
        _check_style_encounter_common(s, SE, "group_encounters")
        members = s.ped_group_ids == 0
        assert members.sum() >= 2 and set(s.ped_group_ids[~members]) <= {-1}, s.index
        along, lateral, _ = _goal_frame(s)
        assert np.all((along[members] > 1.5) & (along[members] < 5.0)), s.index
        assert np.abs(lateral[members]).min() < 2.5, s.index  # a member near the goal line
        v = s.ped_velocities[members]
        assert np.allclose(v, v[0]), s.index  # the members walk (or stand) together
        sizes.append(int(members.sum()))
        standing.append(bool(np.linalg.norm(v[0]) < 1e-9))
    assert set(sizes) >= {2, 3} and 0.15 < np.mean(standing) < 0.55


def test_style_encounter_suites_are_distinct_streams():
    a, b = get_scene("crossing_encounters", 0), get_scene("group_encounters", 0)
    assert a.seed != b.seed and not np.allclose(a.goal, b.goal)
    with pytest.raises(ValueError, match="known"):
        from envs.scenarios import style_encounters as SE
        SE.generate("training", 0)


# --------------------------------------------------------------------------------------
# the evaluator's suite configs (conf/suite) and ranges
# --------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", list_suites())
def test_every_builtin_suite_has_a_config(name):
    """``suite=<name>`` works for every built-in suite; the unbounded ones get an explicit default range."""
    from omegaconf import OmegaConf

    from bench.evaluate import suite_indices

    path = Path(__file__).resolve().parent.parent / "conf" / "suite" / f"{name}.yaml"
    assert path.is_file(), f"suite={name} has no config {path.name}"
    cfg = OmegaConf.load(path)
    suite, indices = suite_indices(cfg)
    assert suite == name and len(indices) == (suite_size(name) or 100)


@pytest.mark.parametrize("key,value", [("stop", 3.5), ("start", 1.5), ("stop", "abc"), ("stop", True),
                                       ("start", False), ("stop", 3.0)])
def test_suite_range_rejects_non_integer_bounds(key, value):
    from omegaconf import OmegaConf

    from bench.evaluate import suite_range

    cfg = OmegaConf.create({"name": "random_crowd", "start": 0, "stop": 10, key: value})
    allowed = r"must be an integer scene index \(0 <= start < stop <= 500"
    with pytest.raises(ValueError, match=rf"suite\.{key} = .*{allowed}"):
        suite_range(cfg)
    unbounded = OmegaConf.create({"name": "training", "start": 0, "stop": 10, key: value})
    with pytest.raises(ValueError, match=rf"suite\.{key} = .*integer.*unbounded"):
        suite_range(unbounded)

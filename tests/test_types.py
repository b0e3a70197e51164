import numpy as np
import pytest

from envs.types import OccupancyMap
from tests.helpers import make_scene, wall_map


def test_valid_scene_is_read_only():
    sc = make_scene(peds=[(3.0, 0.0, -0.5, 0.0)])
    assert sc.num_pedestrians == 1
    with pytest.raises(ValueError):
        sc.ped_positions[0, 0] = 1.0


@pytest.mark.parametrize("field,kwargs,match", [
    ("nan", dict(goal=(np.nan, 0.0)), "goal"),
    ("inf", dict(robot=(0.0, np.inf, 0.0)), "robot_start"),
    ("overlap robot", dict(peds=[(0.3, 0.0, 0.0, 0.0)]), "overlaps the robot"),
    ("overlap peds", dict(peds=[(3.0, 0.0, 0, 0), (3.2, 0.0, 0, 0)]), "pedestrians 0 and 1 overlap"),
    ("negative radius", dict(peds=[(3.0, 0.0, 0, 0)], radius=-0.1), "ped_radii"),
])
def test_bad_scene_raises_naming_field(field, kwargs, match):
    with pytest.raises(ValueError, match=match):
        make_scene(**kwargs)


def test_nan_pedestrian_velocity_names_field():
    with pytest.raises(ValueError, match="ped_velocities"):
        make_scene(peds=[(3.0, 0.0, np.nan, 0.0)])


def test_start_or_goal_in_occupied_cell():
    occ = wall_map()
    with pytest.raises(ValueError, match="goal"):
        make_scene(goal=(2.15, 0.0), occupancy=occ)
    with pytest.raises(ValueError, match="robot_start"):
        make_scene(robot=(2.15, 1.0, 0.0), occupancy=occ)
    make_scene(goal=(6.0, 0.0), occupancy=occ)  # free goal is fine


def test_occupancy_rectangles_cover_exactly_the_cells():
    rng = np.random.default_rng(0)
    grid = rng.random((17, 23)) < 0.3
    occ = OccupancyMap(grid=grid, resolution=0.2, origin=(-1.0, 2.0))
    rebuilt = np.zeros_like(grid)
    for x0, y0, x1, y1 in occ.to_rectangles():
        c0, c1 = round((x0 + 1.0) / 0.2), round((x1 + 1.0) / 0.2)
        r0, r1 = round((y0 - 2.0) / 0.2), round((y1 - 2.0) / 0.2)
        assert not rebuilt[r0:r1, c0:c1].any()
        rebuilt[r0:r1, c0:c1] = True
    assert np.array_equal(rebuilt, grid)


def test_occupancy_lookup_convention():
    grid = np.zeros((4, 6), dtype=bool)
    grid[1, 4] = True  # row <-> y, col <-> x
    occ = OccupancyMap(grid=grid, resolution=0.5, origin=(0.0, 0.0))
    assert occ.is_occupied(np.array([[2.25, 0.75]]))[0]
    assert not occ.is_occupied(np.array([[0.75, 2.25]]))[0]
    assert np.allclose(occ.occupied_centres(), [[2.25, 0.75]])

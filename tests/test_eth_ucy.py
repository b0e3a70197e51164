"""The recorded-crowd suites (envs.scenarios.eth_ucy) and the crowd models that move them (envs.replay)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from envs.replay import replay_states
from envs.scenarios import eth_ucy, get_scene, suite_size, suite_with_mode
from envs.simulator import CrowdSim, SimConfig
from envs.types import EpisodeLog, PedestrianTracks, Scene

REPO = Path(__file__).resolve().parent.parent
DATA = REPO / "envs" / "scenarios" / "recordings" / "eth_ucy"
SCENE_SUITES = [f"eth_ucy_{s}" for s in eth_ucy.SCENES]


def file_rows(name: str) -> np.ndarray:
    """The recording's rows (frame, id, x, y), parsed here independently of the suite's loader."""
    out = []
    for line in (DATA / f"{name}.txt").read_text().splitlines():
        if line.strip():
            out.append([float(v) for v in line.split()])
    return np.asarray(out)


def far_robot(scene: Scene) -> Scene:
    """The scene with the robot far away (it never meets a pedestrian and never arrives): a full-length episode."""
    return scene.replace(robot_start=np.array([1e3, 1e3, 0.0]), goal=np.array([1e3 + 10.0, 1e3]))


def run_still(scene: Scene, config: SimConfig = SimConfig()) -> EpisodeLog:
    sim = CrowdSim(scene, config)
    while not sim.done:
        sim.step(0.0, 0.0)
    return sim.log()


# --------------------------------------------------------------------------------------
# data and suites
# --------------------------------------------------------------------------------------
def test_the_recordings_and_their_citation_are_in_the_package():
    for files in eth_ucy.SCENES.values():
        for name in files:
            assert (DATA / f"{name}.txt").is_file()
    readme = (DATA / "README.md").read_text()
    assert "Pellegrini" in readme and "Lerner" in readme and "Trajectron" in readme
    assert eth_ucy.DATA_DIR == DATA.resolve()


def test_suite_sizes_and_modes():
    assert suite_size("eth_ucy") == 500
    for name in SCENE_SUITES:
        assert suite_size(name) == 100 and suite_size(name + "_orca") == 100
    assert suite_with_mode("eth_ucy", "replay") == "eth_ucy"
    assert suite_with_mode("eth_ucy_hotel", "orca_seeded") == "eth_ucy_hotel_orca"
    assert suite_with_mode("random_crowd", None) == "random_crowd"
    with pytest.raises(ValueError, match="no pedestrian mode"):
        suite_with_mode("random_crowd", "replay")
    with pytest.raises(ValueError, match="must be one of"):
        suite_with_mode("eth_ucy", "sfm")


def test_the_five_scene_suite_is_the_per_scene_suites_in_order():
    for s, name in enumerate(SCENE_SUITES):
        for k in (0, 57):
            a, b = get_scene("eth_ucy", 100 * s + k), get_scene(name, k)
            assert a.category == b.category == name[len("eth_ucy_"):]
            assert a.seed == b.seed == eth_ucy.SEED_OFFSET + 1000 * s + k
            assert a.suite == "eth_ucy" and a.index == 100 * s + k and b.suite == name and b.index == k
            assert a.replace(suite=b.suite, index=b.index).same_as(b)


@pytest.mark.parametrize("name", SCENE_SUITES)
def test_episodes_are_deterministic_and_admissible(name):
    scene = eth_ucy.SCENES[name[len("eth_ucy_"):]]
    cells = eth_ucy.walkable_cells(name[len("eth_ucy_"):])
    for k in (0, 1, 99):
        sc = get_scene(name, k)
        assert sc.same_as(get_scene(name, k))
        assert sc.meta["recording"] == scene[k % len(scene)]
        d = float(np.hypot(*(sc.goal - sc.robot_start[:2])))
        assert 8.0 <= d <= 12.0
        assert math.isclose(sc.robot_start[2], math.atan2(*(sc.goal - sc.robot_start[:2])[::-1]))
        for p in (sc.robot_start[:2], sc.goal):  # inside a walkable cell
            assert np.any(np.all((cells <= p) & (p < cells + eth_ucy.WALK_CELL), axis=1))
        pos, _, active = replay_states(sc.tracks, 0.25, 5)  # the first second
        assert np.all(np.hypot(*(pos[active] - sc.robot_start[:2]).T) >= 1.0)
        assert sc.occupancy is None and sc.tracks.mode == "replay"
        assert sc.tracks.duration >= SimConfig().time_limit


def test_orca_variant_holds_the_same_episode():
    a, b = get_scene("eth_ucy_zara1", 3), get_scene("eth_ucy_zara1_orca", 3)
    assert b.tracks.mode == "orca_seeded" and b.suite == "eth_ucy_zara1_orca"
    assert np.array_equal(a.robot_start, b.robot_start) and np.array_equal(a.tracks.positions, b.tracks.positions)


# --------------------------------------------------------------------------------------
# replay is faithful to the recording
# --------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", SCENE_SUITES)
def test_replay_equals_the_recording_at_the_recorded_times(name):
    """With the robot out of the way, every replayed position at a recorded time is the file's (to 1e-9) and the
    number of pedestrians in the scene at each recorded time is the file's count for that frame."""
    sc = get_scene(name, 5)
    log = run_still(far_robot(sc))
    rows = file_rows(sc.meta["recording"])
    T = log.num_steps
    assert T == SimConfig().max_steps and log.ped_active.shape == (T + 1, sc.num_pedestrians)
    ids = sc.tracks.ids
    checked = 0
    for k in range(T + 1):
        s = k * 0.25 / sc.tracks.sample_dt
        if abs(s - round(s)) > 1e-12:
            continue
        frame = sc.meta["frame0"] + 10 * int(round(s))
        here = rows[rows[:, 0] == frame]
        assert int(log.ped_active[k].sum()) == here.shape[0]
        for pid, x, y in here[:, 1:]:
            (j,) = np.flatnonzero(ids == int(pid))
            assert log.ped_active[k, j]
            np.testing.assert_allclose(log.ped_positions[k, j], [x, y], rtol=0, atol=1e-9)
        checked += 1
    assert checked == T // 8 + 1


def test_every_recording_runs_on_a_walking_clock():
    """Median speed of every recording at its sample period lies in human walking range; biwi_eth's file,
    resampled to 10 of the 6-frame annotation steps, walks at 1.5 m/s on its 2/3 s clock (2.4 m/s at 0.4 s)."""
    medians = {}
    for files in eth_ucy.SCENES.values():
        for name in files:
            rec = eth_ucy.load_recording(name)
            steps = np.diff(rec.positions, axis=0)
            k = np.arange(rec.positions.shape[0] - 1)[:, None]
            moving = (k >= rec.first) & (k < rec.last)
            medians[name] = float(np.median(np.hypot(steps[..., 0], steps[..., 1])[moving])) / rec.sample_dt
    assert eth_ucy.load_recording("biwi_eth").sample_dt == pytest.approx(2.0 / 3.0)
    assert eth_ucy.load_recording("biwi_hotel").sample_dt == 0.4
    assert all(0.4 <= v <= 1.6 for v in medians.values()), medians

def test_replay_interpolates_between_samples_and_the_count_changes():
    sc = get_scene("eth_ucy_univ", 2)
    log = run_still(far_robot(sc))
    P = sc.tracks.positions
    # t = 0.25 s lies 0.625 of the way from sample 0 to sample 1
    both = (sc.tracks.first == 0) & (sc.tracks.last >= 1)
    np.testing.assert_allclose(log.ped_positions[1, both], 0.375 * P[0, both] + 0.625 * P[1, both], atol=1e-12)
    counts = log.ped_active.sum(axis=1)
    assert len(set(counts.tolist())) > 1  # pedestrians enter and leave within the episode
    # a pedestrian that is not there has zero velocity and holds a position it has in the scene
    absent = ~log.ped_active
    assert np.all(log.ped_velocities[absent] == 0.0)


def test_velocity_is_the_displacement_over_the_previous_step():
    sc = get_scene("eth_ucy_hotel", 0)
    log = run_still(far_robot(sc))
    a = log.ped_active
    for k in range(1, 20):
        both = a[k] & a[k - 1]
        np.testing.assert_allclose(log.ped_velocities[k, both],
                                   (log.ped_positions[k, both] - log.ped_positions[k - 1, both]) / 0.25, atol=1e-12)


def test_replay_ignores_the_robot():
    sc = get_scene("eth_ucy_zara2", 4)
    near = run_still(sc, SimConfig(robot_visible=True))
    far = run_still(far_robot(sc))
    T = near.num_steps
    np.testing.assert_array_equal(near.ped_positions, far.ped_positions[:T + 1])


# --------------------------------------------------------------------------------------
# a hand-built recorded crowd: observation, collisions, orca_seeded
# --------------------------------------------------------------------------------------
def small_scene(mode="replay") -> Scene:
    """Pedestrian 0 stands at (3, 0) throughout; pedestrian 1 walks along y = 0.5 towards -x and enters at
    t = 2 s (sample 5) at (2, 0.5); pedestrian 2 stands at (-4, 0) and leaves after t = 1.2 s (sample 3)."""
    K = 101
    P = np.zeros((K, 3, 2))
    P[:, 0] = [3.0, 0.0]
    s = np.arange(K)
    P[:, 1, 0] = 2.0 - 0.4 * np.clip(s - 5, 0, None)
    P[:, 1, 1] = 0.5
    P[:, 2] = [-4.0, 0.0]
    tracks = PedestrianTracks(sample_dt=0.4, positions=P, first=np.array([0, 5, 0]), last=np.array([100, 100, 3]),
                              ids=np.array([7, 8, 9]), mode=mode)
    return Scene(robot_start=np.array([0.0, 0.0, 0.0]), goal=np.array([-2.0, 6.0]), ped_positions=P[0],
                 ped_velocities=np.zeros((3, 2)), ped_goals=np.array([[3.0, 0.0], [-30.0, 0.5], [-4.0, 0.0]]),
                 ped_pref_speeds=np.array([0.0, 1.0, 0.0]), ped_radii=np.full(3, 0.25),
                 ped_group_ids=np.full(3, -1), tracks=tracks)


def test_observation_holds_only_the_pedestrians_in_the_scene():
    sim = CrowdSim(small_scene())
    obs = sim.observation()
    assert obs.pedestrian_mask.sum() == 2
    np.testing.assert_allclose(obs.pedestrians[:2, :2], [[3.0, 0.0], [-4.0, 0.0]])  # nearest first, not ped 1
    for _ in range(8):  # t = 2 s: ped 1 has entered, ped 2 has left
        sim.step(0.0, 0.0)
    obs = sim.observation()
    assert obs.pedestrian_mask.sum() == 2
    np.testing.assert_allclose(obs.pedestrians[:2, :2], [[2.0, 0.5], [3.0, 0.0]])
    np.testing.assert_allclose(obs.pedestrians[0, 2:], [-1.0, 0.0])


def test_an_absent_pedestrian_does_not_collide_and_an_entered_one_does():
    sc = small_scene()
    sc_in_way = sc.replace(robot_start=np.array([2.0, 0.6, 0.0]))  # on pedestrian 1's entry point, before it enters
    sim = CrowdSim(sc_in_way)
    for _ in range(7):
        assert sim.step(0.0, 0.0).outcome.value == "running"
    assert sim.step(0.0, 0.0).outcome.value == "collision"  # t = 2 s: it enters onto the robot


def test_the_log_round_trips_the_mask_and_old_logs_load(tmp_path):
    log = run_still(far_robot(small_scene()))
    log.save_npz(tmp_path / "a.npz")
    back = EpisodeLog.load_npz(tmp_path / "a.npz")
    np.testing.assert_array_equal(back.ped_active, log.ped_active)
    assert not back.ped_active[-1, 2] and back.ped_active[-1, 1]
    # a log of an ORCA scene has no mask, stores none, and loads as "everyone present"
    plain = run_still(Scene(robot_start=np.zeros(3), goal=np.array([5.0, 0.0]), ped_positions=[[2.0, 2.0]],
                            ped_velocities=[[0.0, 0.0]], ped_goals=[[2.0, 2.0]], ped_pref_speeds=[1.0],
                            ped_radii=[0.25], ped_group_ids=[-1]))
    assert plain.ped_active is None
    plain.save_npz(tmp_path / "b.npz")
    with np.load(tmp_path / "b.npz") as z:
        assert "ped_active" not in z.files
    old = EpisodeLog.load_npz(tmp_path / "b.npz")
    assert old.ped_active is None and old.active_mask().all()


def test_orca_seeded_agents_enter_at_their_recorded_start_and_leave_at_their_goal():
    sim = CrowdSim(far_robot(small_scene("orca_seeded")))
    while not sim.done:
        sim.step(0.0, 0.0)
    log = sim.log()
    a = log.ped_active
    assert not a[:8, 1].any() and a[8, 1]  # enters at t = 2 s ...
    np.testing.assert_allclose(log.ped_positions[8, 1], [2.0, 0.5])  # ... at its recorded start
    # then walks to its goal at its preferred speed (1 m/s): about 0.25 m per step
    np.testing.assert_allclose(log.ped_positions[12, 1], [1.0, 0.5], atol=0.05)
    assert a[:5, 2].all() and not a[6:, 2].any()  # at its goal: leaves once its last sample (1.2 s) has passed
    assert a[:, 0].all()  # stands at its goal, whose recorded last sample is after the episode


def test_orca_seeded_agents_react_to_each_other_and_to_a_visible_robot():
    sc = get_scene("eth_ucy_univ_orca", 0)
    replay = run_still(far_robot(get_scene("eth_ucy_univ", 0)))
    orca = run_still(far_robot(sc))
    assert np.array_equal(orca.ped_active[0], replay.ped_active[0])
    here = orca.ped_active[0]
    np.testing.assert_allclose(orca.ped_positions[0, here], replay.ped_positions[0, here])
    assert np.max(np.abs(orca.ped_positions - replay.ped_positions)) > 0.5  # not a replay
    blind = run_still(sc, SimConfig(robot_visible=False))
    seen = run_still(sc, SimConfig(robot_visible=True))
    T = min(blind.num_steps, seen.num_steps)
    assert not np.allclose(blind.ped_positions[:T + 1], seen.ped_positions[:T + 1])


def test_a_time_limit_beyond_the_recorded_tracks_is_refused():
    with pytest.raises(ValueError, match="recorded tracks cover"):
        CrowdSim(small_scene(), SimConfig(time_limit=60.0))


def test_render_draws_only_the_pedestrians_in_the_scene():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle

    from envs.render import draw_frame

    log = run_still(far_robot(small_scene()))
    for t, peds in ((0, [[3.0, 0.0], [-4.0, 0.0]]), (8, [[3.0, 0.0], [2.0, 0.5]])):
        fig, ax = plt.subplots()
        draw_frame(ax, log, t=t)
        centres = sorted(tuple(np.round(p.center, 6)) for p in ax.patches if isinstance(p, Circle))
        assert centres == sorted([tuple(p) for p in peds] + [(1e3, 1e3)])  # the pedestrians in the scene and the robot
        plt.close(fig)


def test_the_evaluator_resolves_the_mode():
    from omegaconf import OmegaConf

    from bench.evaluate import suite_indices

    name, idx = suite_indices(OmegaConf.create({"name": "eth_ucy", "mode": "orca_seeded", "start": 0, "stop": 3}))
    assert name == "eth_ucy_orca" and idx == [0, 1, 2]
    assert suite_indices(OmegaConf.load(REPO / "conf" / "suite" / "eth_ucy_hotel.yaml"))[0] == "eth_ucy_hotel"
    with pytest.raises(ValueError, match="no pedestrian mode"):
        suite_indices(OmegaConf.create({"name": "random_crowd", "mode": "replay"}))


def test_a_recorded_scene_is_not_written_as_yaml(tmp_path):
    from envs.scenarios import dump_yaml_suite

    with pytest.raises(ValueError, match="recorded pedestrian tracks"):
        dump_yaml_suite([get_scene("eth_ucy_eth", 0)], tmp_path / "x.yaml")


def test_path_density_counts_the_pedestrians_in_view_near_the_path():
    from bench.diagnostics.crowd_density import path_density

    # path (0, 0) -> (-2, 6): ped 0 (3, 0) is 3 m from it, ped 2 (-4, 0) 3.79 m; ped 1 enters at 2 s (state 8)
    near, in_view = path_density(small_scene(), SimConfig(), radius=5.0)
    assert near[:5].tolist() == [2] * 5 and near[5:8].tolist() == [1] * 3 and near[8] == 2
    assert np.array_equal(near[:12], in_view[:12]) and in_view[-1] == 2 and near[-1] == 1  # ped 1 walked off
    near, _ = path_density(small_scene(), SimConfig(), radius=3.5)
    assert near[:5].tolist() == [1] * 5

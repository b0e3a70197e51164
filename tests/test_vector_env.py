"""The vectorised crowd environment against SyncVectorEnv over the single environment."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from envs.crowd_env import CrowdNavEnv, RewardConfig
from envs.orca import orca_velocities, orca_velocities_scenes
from envs.scenarios import get_scene
from envs.vector_env import CrowdNavVectorEnv

REWARD = RewardConfig(success=10.0, collision=-20.0, discomfort_dist=0.25, discomfort_scale=10.0, progress_weight=2.0)


@pytest.mark.parametrize("suite", ["random_crowd", "circle_crossing"])
def test_same_trajectories_as_sync_vector_env(suite):
    B = 6
    sync = gym.vector.SyncVectorEnv([lambda: CrowdNavEnv(suite, reward=REWARD) for _ in range(B)])
    vec = CrowdNavVectorEnv(B, suite, reward=REWARD)
    o1, i1 = sync.reset(seed=11)
    o2, i2 = vec.reset(seed=11)
    assert list(i1["scene_index"]) == list(i2["scene_index"])
    rng = np.random.default_rng(5)
    ended = 0
    for t in range(150):
        a = np.stack([rng.uniform(0, 1, B), rng.uniform(-2, 2, B)], axis=1).astype(np.float32)
        if t % 3 == 0:
            a[:, 0] = 1.0  # drive ahead sometimes, so that episodes reach goals and pedestrians too
        s1, s2 = sync.step(a), vec.step(a)
        for key in o1:
            np.testing.assert_allclose(s1[0][key], s2[0][key], rtol=0, atol=1e-5, err_msg=f"{key} at step {t}")
        np.testing.assert_allclose(s1[1], s2[1], rtol=0, atol=1e-9)
        np.testing.assert_array_equal(s1[2], s2[2])
        np.testing.assert_array_equal(s1[3], s2[3])
        ended += int(s1[2].sum() + s1[3].sum())
    assert ended >= 3  # the comparison crossed autoresets


def test_orca_of_many_scenes_is_each_scene_alone():
    scenes = [get_scene("random_crowd", i) for i in range(4)]
    pos = np.concatenate([s.ped_positions for s in scenes])
    rng = np.random.default_rng(0)
    vel = rng.normal(scale=0.5, size=pos.shape)
    pref = rng.normal(scale=0.5, size=pos.shape)
    radii = np.concatenate([s.ped_radii for s in scenes])
    speeds = np.concatenate([s.ped_pref_speeds for s in scenes])
    offsets = np.concatenate([[0], np.cumsum([s.num_pedestrians for s in scenes])])
    many = orca_velocities_scenes(pos, vel, pref, radii, speeds, offsets, 0.25)
    for k in range(4):
        lo, hi = offsets[k], offsets[k + 1]
        alone = orca_velocities(pos[lo:hi], vel[lo:hi], pref[lo:hi], radii[lo:hi], speeds[lo:hi], 0.25)
        np.testing.assert_array_equal(many[lo:hi], alone)
    with pytest.raises(ValueError, match="offsets"):
        orca_velocities_scenes(pos, vel, pref, radii, speeds, [0, 3], 0.25)


def test_scenes_with_a_map_are_refused():
    vec = CrowdNavVectorEnv(2, "crossing_encounters")
    with pytest.raises(ValueError, match="map"):
        vec.reset(seed=0, options={"index": 0})

"""Tests of envs/render.py (Agg only)."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.figure import Figure

from envs.render import draw_frame, draw_trajectory_distribution, render_episode_gif, render_scene_png
from envs.scenarios import get_scene
from envs.types import EpisodeLog, Outcome


def _fake_log(scene, steps: int = 6, dx: float = 0.2) -> EpisodeLog:
    """A tiny straight-line episode from a scene's start (pedestrians at constant velocity)."""
    T = steps
    t = np.arange(T + 1) * 0.25
    x0, y0, th = scene.robot_start
    robot = np.zeros((T + 1, 5))
    robot[:, 0] = x0 + np.cos(th) * dx * np.arange(T + 1)
    robot[:, 1] = y0 + np.sin(th) * dx * np.arange(T + 1)
    robot[:, 2] = th
    robot[:, 3] = dx / 0.25
    peds = scene.ped_positions[None] + scene.ped_velocities[None] * t[:, None, None]
    vels = np.repeat(scene.ped_velocities[None], T + 1, axis=0)
    actions = np.tile([dx / 0.25, 0.0], (T, 1))
    return EpisodeLog(dt=0.25, robot_states=robot, ped_positions=peds, ped_velocities=vels,
                      ped_radii=scene.ped_radii, ped_group_ids=scene.ped_group_ids, goal=scene.goal,
                      robot_radius=scene.robot_radius, actions=actions, applied_actions=actions.copy(),
                      outcome=Outcome.TIMEOUT, planner_latency=np.full(T, 1e-3), category=scene.category,
                      suite=scene.suite, index=scene.index, seed=scene.seed)


def test_render_scene_png(tmp_path):
    scene = get_scene("geometric", 465)  # corridor: map + pedestrians
    path = render_scene_png(scene, tmp_path / "scene.png")
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000


def test_draw_frame_scene_content():
    scene = get_scene("geometric", 0)  # a group: discs, link and velocity arrows
    fig = Figure()
    ax = fig.add_subplot(1, 1, 1)
    draw_frame(ax, scene, plan=np.array([[0, 0], [1, 0.1], [2, 0.3]]), candidates=np.zeros((3, 4, 2)))
    assert len(ax.patches) == 1 + scene.num_pedestrians  # robot + pedestrians
    assert len(ax.collections) >= 2  # group link + candidates (+ quiver)
    x0, x1 = ax.get_xlim()
    assert x0 < 0 and x1 > 6  # robot and goal in view
    with pytest.raises(ValueError, match="plan"):
        draw_frame(ax, scene, plan=np.zeros(3))
    with pytest.raises(ValueError, match="t="):
        draw_frame(ax, scene, t=3)


def test_draw_frame_map_extent():
    scene = get_scene("geometric", 499)
    fig = Figure()
    ax = fig.add_subplot(1, 1, 1)
    draw_frame(ax, scene)
    (img,) = ax.images
    occ = scene.occupancy
    ox, oy = occ.origin
    np.testing.assert_allclose(img.get_extent(), [ox, ox + occ.shape[1] * occ.resolution,
                                                  oy, oy + occ.shape[0] * occ.resolution])


def test_render_episode_gif(tmp_path):
    import imageio.v3 as iio

    scene = get_scene("training", 3)
    log = _fake_log(scene, steps=5)
    plans = [np.array([[0, 0], [0.5, 0.0]])] * 6
    path = render_episode_gif(log, tmp_path / "ep.gif", scene=scene, fps=4, plans=plans)
    assert path.stat().st_size > 1000
    frames = iio.imread(path, index=None)
    assert frames.shape[0] == 6
    with pytest.raises(ValueError, match="fps"):
        render_episode_gif(log, tmp_path / "bad.gif", fps=0)


def test_draw_frame_log_out_of_range():
    scene = get_scene("random_crowd", 0)
    log = _fake_log(scene, steps=3)
    fig = Figure()
    ax = fig.add_subplot(1, 1, 1)
    draw_frame(ax, log, t=2)
    assert "t = 0.50 s" in ax.get_title()
    with pytest.raises(ValueError, match="outside"):
        draw_frame(ax, log, t=4)


def test_trajectory_distribution(tmp_path):
    scene = get_scene("geometric", 300)
    logs = [_fake_log(scene, steps=8, dx=0.1 + 0.05 * k) for k in range(3)]
    fig = Figure()
    ax = fig.add_subplot(1, 1, 1)
    draw_trajectory_distribution(ax, logs, colors=["r", "g", "b"], labels=["a", "a", "b"], scene=scene)
    legend = ax.get_legend()
    assert [t.get_text() for t in legend.get_texts()] == ["a", "b"]
    with pytest.raises(ValueError, match="colors"):
        draw_trajectory_distribution(ax, logs, colors=["r"])
    with pytest.raises(ValueError, match="empty"):
        draw_trajectory_distribution(ax, [])

"""Rendering of scenes and episodes with matplotlib (Agg only; nothing is ever shown on screen).

* :func:`draw_frame` - one frame of a Scene (its start) or of an EpisodeLog (step ``t``) on a given axes:
  occupancy map as an image, robot disc with a heading tick, goal star, pedestrian discs with velocity
  arrows (1 s of motion) and group links, trails, the planned trajectory and candidate plans.
* :func:`render_episode_gif` - an animated GIF of a whole episode.
* :func:`render_scene_png` - a PNG of a scene's initial state.
* :func:`draw_trajectory_distribution` - overlaid robot paths of several episodes of one scene
  (the paper's trajectory-distribution figure).

Functions that create figures use :class:`matplotlib.figure.Figure` with an Agg canvas directly, so they
touch no global pyplot state and work without a display.
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional, Union

import matplotlib
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from envs.types import EpisodeLog, OccupancyMap, Scene

ROBOT_COLOR = "tab:blue"
PED_COLOR = "tab:orange"
GOAL_COLOR = "gold"
PLAN_COLOR = "tab:green"
CANDIDATE_COLOR = "0.55"
MAP_CMAP = "Greys"
_GROUP_COLORS = ("tab:red", "tab:purple", "tab:brown", "tab:pink", "tab:olive", "tab:cyan")


# --------------------------------------------------------------------------------------
# state extraction
# --------------------------------------------------------------------------------------
def _scene_present(scene: Scene) -> np.ndarray:
    """The pedestrians in the scene at t = 0 (a recorded one may enter later)."""
    if scene.tracks is None:
        return np.ones(scene.num_pedestrians, dtype=bool)
    return scene.tracks.first == 0


def _ped_segments(positions: np.ndarray, active: np.ndarray) -> list[np.ndarray]:
    """Each pedestrian's path ``(t, 2)`` over the steps it is in the scene (``positions (T, N, 2)``,
    ``active (T, N)``); paths of fewer than two points are left out."""
    segs = [positions[active[:, j], j] for j in range(positions.shape[1])]
    return [seg for seg in segs if seg.shape[0] > 1]


def _frame_state(scene_or_log, t: Optional[int]):
    """(robot (x, y, theta), ped positions, ped velocities, radii, robot radius, group ids, goal, t, T) of the
    pedestrians in the scene at that frame."""
    if isinstance(scene_or_log, Scene):
        s = scene_or_log
        if t not in (None, 0):
            raise ValueError(f"draw_frame: t={t!r} given for a Scene, which has only its initial state (t=0)")
        m = _scene_present(s)
        return (s.robot_start, s.ped_positions[m], s.ped_velocities[m], s.ped_radii[m], s.robot_radius,
                s.ped_group_ids[m], s.goal, 0, 0)
    if isinstance(scene_or_log, EpisodeLog):
        log = scene_or_log
        last = log.robot_states.shape[0] - 1
        t = last if t is None else int(t)
        if not 0 <= t <= last:
            raise ValueError(f"draw_frame: t={t} outside the episode's states 0..{last}")
        m = log.active_mask()[t]
        return (log.robot_states[t, :3], np.asarray(log.ped_positions[t])[m], np.asarray(log.ped_velocities[t])[m],
                np.asarray(log.ped_radii)[m], log.robot_radius, np.asarray(log.ped_group_ids)[m], log.goal, t, last)
    raise ValueError(f"draw_frame: expected a Scene or an EpisodeLog, got {type(scene_or_log).__name__}")


def _content_limits(points: list[np.ndarray], margin: float = 1.0) -> tuple[float, float, float, float]:
    pts = np.concatenate([np.asarray(p, dtype=np.float64).reshape(-1, 2) for p in points if np.size(p)], axis=0)
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    lo, hi = pts.min(axis=0) - margin, pts.max(axis=0) + margin
    centre, half = (lo + hi) / 2, max(float(np.max(hi - lo)) / 2, 2.0)
    return centre[0] - half, centre[0] + half, centre[1] - half, centre[1] + half


def _log_limits(log: EpisodeLog, scene: Optional[Scene] = None) -> tuple[float, float, float, float]:
    pts = [log.robot_states[:, :2], log.goal[None, :]]
    if log.ped_positions.size:
        pts.append(log.ped_positions.reshape(-1, 2))
    if scene is not None:
        pts.append(scene.robot_start[None, :2])
    return _content_limits(pts)


def _scene_limits(scene: Scene) -> tuple[float, float, float, float]:
    pts = [scene.robot_start[None, :2], scene.goal[None, :], scene.ped_positions,
           scene.ped_positions + scene.ped_velocities]
    return _content_limits(pts)


# --------------------------------------------------------------------------------------
# drawing primitives
# --------------------------------------------------------------------------------------
def draw_occupancy(ax, occupancy: OccupancyMap, alpha: float = 0.9) -> None:
    """The occupancy grid as an image; free cells transparent; extent from origin and resolution."""
    grid = occupancy.grid
    rows, cols = grid.shape
    ox, oy = occupancy.origin
    res = occupancy.resolution
    img = np.ma.masked_where(~grid, grid.astype(float))
    ax.imshow(img, origin="lower", extent=(ox, ox + cols * res, oy, oy + rows * res), cmap=MAP_CMAP,
              vmin=0.0, vmax=1.0, interpolation="nearest", alpha=alpha, zorder=0)


def _draw_robot(ax, pose, radius: float, color=ROBOT_COLOR, alpha: float = 1.0) -> None:
    x, y, th = float(pose[0]), float(pose[1]), float(pose[2])
    ax.add_patch(Circle((x, y), radius, facecolor=color, edgecolor="k", lw=0.8, alpha=alpha, zorder=5))
    ax.plot([x, x + 1.6 * radius * np.cos(th)], [y, y + 1.6 * radius * np.sin(th)], color="k", lw=1.5,
            alpha=alpha, zorder=6)


def _draw_goal(ax, goal) -> None:
    ax.plot([goal[0]], [goal[1]], marker="*", markersize=16, color=GOAL_COLOR, markeredgecolor="k", zorder=4,
            linestyle="none")


def _group_color(gid: int) -> str:
    return _GROUP_COLORS[int(gid) % len(_GROUP_COLORS)]


def _draw_pedestrians(ax, pos, vel, radii, group_ids, alpha: float = 1.0) -> None:
    n = pos.shape[0]
    if n == 0:
        return
    for i in range(n):
        gid = int(group_ids[i]) if group_ids is not None and len(group_ids) == n else -1
        color = _group_color(gid) if gid >= 0 else PED_COLOR
        ax.add_patch(Circle((pos[i, 0], pos[i, 1]), float(radii[i]), facecolor=color, edgecolor="k", lw=0.6,
                            alpha=alpha, zorder=5))
    moving = np.hypot(vel[:, 0], vel[:, 1]) > 1e-6
    if moving.any():
        ax.quiver(pos[moving, 0], pos[moving, 1], vel[moving, 0], vel[moving, 1], angles="xy", scale_units="xy",
                  scale=1.0, width=0.004, color="k", alpha=alpha, zorder=6)
    if group_ids is not None and len(group_ids) == n:
        segments, colors = [], []
        for gid in sorted({int(g) for g in group_ids if g >= 0}):
            members = np.flatnonzero(group_ids == gid)
            for a in range(len(members)):
                for b in range(a + 1, len(members)):
                    segments.append([pos[members[a]], pos[members[b]]])
                    colors.append(_group_color(gid))
        if segments:
            ax.add_collection(LineCollection(segments, colors=colors, linewidths=1.5, linestyles="--",
                                             alpha=0.8 * alpha, zorder=4))


def _draw_plan(ax, plan, candidates) -> None:
    if candidates is not None:
        cand = np.asarray(candidates, dtype=np.float64)
        if cand.ndim != 3 or cand.shape[-1] != 2:
            raise ValueError(f"draw_frame: candidates must have shape (K, T, 2), got {cand.shape}")
        ax.add_collection(LineCollection(list(cand), colors=CANDIDATE_COLOR, linewidths=0.8, alpha=0.7, zorder=3))
    if plan is not None:
        p = np.asarray(plan, dtype=np.float64)
        if p.ndim != 2 or p.shape[-1] != 2:
            raise ValueError(f"draw_frame: plan must have shape (T, 2), got {p.shape}")
        ax.plot(p[:, 0], p[:, 1], color=PLAN_COLOR, lw=2.0, marker=".", markersize=3, zorder=7)


# --------------------------------------------------------------------------------------
# public API
# --------------------------------------------------------------------------------------
def draw_frame(ax, scene_or_log: Union[Scene, EpisodeLog], t: int | None = None, plan: np.ndarray | None = None,
               candidates=None, trail: bool = True, scene: Optional[Scene] = None, limits=None,
               title: Optional[str] = None):
    """Draw one frame on ``ax``.

    ``scene_or_log``: a Scene (its initial state) or an EpisodeLog (the state at
    step ``t``, default the final state).  ``plan``: a world-frame trajectory
    ``(T, 2)``; ``candidates``: ``(K, T, 2)`` candidate trajectories.  ``trail``:
    the paths travelled up to ``t``.  ``scene``: supplies the occupancy map when
    drawing a log (an EpisodeLog does not carry it).  ``limits``: fixed
    ``(x0, x1, y0, y1)``; by default fitted to the content.  Returns ``ax``.
    """
    pose, pos, vel, radii, r_robot, gids, goal, t_idx, last = _frame_state(scene_or_log, t)
    occ_source = scene_or_log if isinstance(scene_or_log, Scene) else scene
    if occ_source is not None and occ_source.occupancy is not None:
        draw_occupancy(ax, occ_source.occupancy)
    is_log = isinstance(scene_or_log, EpisodeLog)
    if is_log and trail and t_idx > 0:
        log = scene_or_log
        ax.plot(log.robot_states[:t_idx + 1, 0], log.robot_states[:t_idx + 1, 1], color=ROBOT_COLOR, lw=1.5,
                alpha=0.8, zorder=2)
        if log.ped_positions.shape[1]:
            segs = _ped_segments(np.asarray(log.ped_positions)[:t_idx + 1], log.active_mask()[:t_idx + 1])
            ax.add_collection(LineCollection(segs, colors=PED_COLOR, linewidths=0.8, alpha=0.4, zorder=1))
    _draw_goal(ax, goal)
    _draw_pedestrians(ax, np.asarray(pos), np.asarray(vel), np.asarray(radii), np.asarray(gids))
    _draw_robot(ax, pose, r_robot)
    _draw_plan(ax, plan, candidates)
    if limits is None:
        limits = _log_limits(scene_or_log, scene) if is_log else _scene_limits(scene_or_log)
    ax.set_xlim(limits[0], limits[1])
    ax.set_ylim(limits[2], limits[3])
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    if title is None:
        src = scene_or_log
        head = f"{src.suite} #{src.index}" if src.suite else "scene"
        if src.category:
            head += f" ({src.category})"
        if is_log:
            head += f"  t = {t_idx * src.dt:.2f} s"
            if t_idx == last:
                head += f"  [{src.outcome.value}]"
        title = head
    ax.set_title(title, fontsize=9)
    return ax


def _new_figure(figsize=(6.0, 6.0), dpi: int = 80) -> Figure:
    fig = Figure(figsize=figsize, dpi=dpi)
    FigureCanvasAgg(fig)
    return fig


def _canvas_rgb(fig: Figure) -> np.ndarray:
    fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()


def render_scene_png(scene: Scene, path) -> Path:
    """Save a PNG of the scene's initial state; returns the path."""
    if not isinstance(scene, Scene):
        raise ValueError(f"render_scene_png: expected a Scene, got {type(scene).__name__}")
    path = Path(path)
    fig = _new_figure(dpi=100)
    ax = fig.add_subplot(1, 1, 1)
    draw_frame(ax, scene)
    fig.tight_layout()
    fig.savefig(path, format="png")
    return path


def render_episode_gif(log: EpisodeLog, path, scene: Scene | None = None, fps: int = 8, plans=None) -> Path:
    """Write an animated GIF with one frame per recorded state.

    ``plans``: per-step planned trajectories (a sequence indexed by step, entries
    ``(T, 2)`` arrays or None); by default ``log.extras.get("plans")``.  The axes
    limits are fixed over the episode.
    """
    if not isinstance(log, EpisodeLog):
        raise ValueError(f"render_episode_gif: expected an EpisodeLog, got {type(log).__name__}")
    if isinstance(fps, bool) or not isinstance(fps, (int, float)) or not np.isfinite(fps) or fps <= 0:
        raise ValueError(f"render_episode_gif: fps must be a positive number, got {fps!r}")
    import imageio.v3 as iio

    if plans is None:
        plans = log.extras.get("plans") if isinstance(log.extras, dict) else None
    path = Path(path)
    limits = _log_limits(log, scene)
    fig = _new_figure()
    ax = fig.add_subplot(1, 1, 1)
    frames = []
    for t in range(log.robot_states.shape[0]):
        ax.clear()
        plan = plans[t] if plans is not None and t < len(plans) else None
        draw_frame(ax, log, t=t, plan=plan, scene=scene, limits=limits)
        frames.append(_canvas_rgb(fig))
    iio.imwrite(path, np.stack(frames), extension=".gif", duration=int(round(1000.0 / fps)), loop=0)
    return path


def draw_trajectory_distribution(ax, logs: list[EpisodeLog], colors=None, labels=None, scene=None):
    """Overlay the robot paths of several episodes (e.g. seeds or styles) of one scene.

    ``colors`` / ``labels``: one per log (a label shown once in the legend per
    distinct value).  Pedestrians are drawn at their start with their paths from
    the first log (they do not react to the robot); the map and goal come from
    ``scene`` when given.  Returns ``ax``.
    """
    logs = list(logs)
    if not logs:
        raise ValueError("draw_trajectory_distribution: logs is empty")
    for name, seq in (("colors", colors), ("labels", labels)):
        if seq is not None and len(seq) != len(logs):
            raise ValueError(f"draw_trajectory_distribution: {name} has {len(seq)} entries for {len(logs)} logs")
    if colors is None:
        cmap = matplotlib.colormaps["viridis"]
        colors = [cmap(v) for v in np.linspace(0.1, 0.9, len(logs))] if len(logs) > 1 else [ROBOT_COLOR]
    if scene is not None and scene.occupancy is not None:
        draw_occupancy(ax, scene.occupancy)
    first = logs[0]
    if first.ped_positions.shape[1]:
        segs = _ped_segments(np.asarray(first.ped_positions), first.active_mask())
        ax.add_collection(LineCollection(segs, colors=PED_COLOR, linewidths=0.8, linestyles=":", alpha=0.6,
                                         zorder=1))
    if scene is not None:
        m = _scene_present(scene)
        _draw_pedestrians(ax, scene.ped_positions[m], scene.ped_velocities[m], scene.ped_radii[m],
                          scene.ped_group_ids[m], alpha=0.8)
        _draw_goal(ax, scene.goal)
        _draw_robot(ax, scene.robot_start, scene.robot_radius, alpha=0.6)
    else:
        m = first.active_mask()[0]
        _draw_pedestrians(ax, np.asarray(first.ped_positions[0])[m], np.asarray(first.ped_velocities[0])[m],
                          np.asarray(first.ped_radii)[m], np.asarray(first.ped_group_ids)[m], alpha=0.8)
        _draw_goal(ax, first.goal)
        _draw_robot(ax, first.robot_states[0, :3], first.robot_radius, alpha=0.6)
    seen = set()
    for i, log in enumerate(logs):
        label = None
        if labels is not None and labels[i] not in seen:
            label = str(labels[i])
            seen.add(labels[i])
        ax.plot(log.robot_states[:, 0], log.robot_states[:, 1], color=colors[i], lw=1.4, alpha=0.85, label=label,
                zorder=3)
    pts = [lg.robot_states[:, :2] for lg in logs] + [first.goal[None, :]]
    if first.ped_positions.size:
        pts.append(first.ped_positions[0])
    lim = _content_limits(pts)
    ax.set_xlim(lim[0], lim[1])
    ax.set_ylim(lim[2], lim[3])
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    if labels is not None:
        ax.legend(fontsize=8, loc="best")
    return ax

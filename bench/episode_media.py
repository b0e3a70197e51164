"""Small images of stored episodes for the results page: a trajectory thumbnail (PNG), an animated GIF
and a side-by-side overlay of several episodes of one scene (PNG).

They are drawn with Pillow on a palette image rather than with matplotlib (:mod:`envs.render`), because
the page shows hundreds of them: a matplotlib frame costs tens of milliseconds, a Pillow frame well
under one.  The look follows :mod:`envs.render`: occupancy map in grey, robot blue with a heading
tick, pedestrians orange with their velocity (1 s of motion), goal gold.  Every function takes the
:class:`envs.types.EpisodeLog` and, optionally, the occupancy map of its scene (the log does not carry
the map; see :func:`scene_map`).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Optional, Sequence

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from envs.types import EpisodeLog, OccupancyMap, Outcome

#: Palette entries (index -> RGB) shared by every image; planner colours start at LABEL_BASE.
PALETTE = {"bg": (255, 255, 255), "map": (120, 120, 120), "ped": (255, 127, 14), "ped_path": (255, 205, 160),
           "robot": (31, 119, 180), "goal": (255, 215, 0), "ink": (0, 0, 0), "grid": (225, 225, 225),
           "success": (31, 119, 180), "collision": (214, 39, 40), "collision_map": (214, 39, 40),
           "timeout": (148, 103, 189), "error": (140, 86, 75), "faint": (150, 150, 150),
           "faint_path": (215, 215, 215)}
LABEL_COLORS = [(31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189), (140, 86, 75),
                (227, 119, 194), (127, 127, 127), (188, 189, 34), (23, 190, 207),  # tab10, then darker shades
                (16, 60, 90), (128, 64, 7), (22, 80, 22), (107, 20, 20), (74, 52, 95), (70, 43, 38),
                (114, 60, 97), (64, 64, 64), (94, 95, 17), (12, 95, 104)]
_NAMES = list(PALETTE)
LABEL_BASE = len(_NAMES)


def _color(name: str) -> int:
    return _NAMES.index(name)


def label_color(k: int) -> tuple[int, int, int]:
    """The RGB colour of the k-th label of a side-by-side figure (matplotlib's tab10 order, then darker shades
    of it; the 21st label repeats the first)."""
    return LABEL_COLORS[k % len(LABEL_COLORS)]


def _palette_bytes() -> list[int]:
    flat = [c for rgb in list(PALETTE.values()) + LABEL_COLORS for c in rgb]
    return flat + [0] * (768 - len(flat))


def _font():
    """Pillow's built-in bitmap font: a GIF frame's text costs microseconds with it, a millisecond with the
    scalable default font."""
    return ImageFont.load_default_imagefont()


def scene_map(suite: str, index: int) -> Optional[OccupancyMap]:
    """The occupancy map of scene (suite, index), rebuilt from the suite; None when the scene has none or
    cannot be rebuilt here (with a warning: the images are drawn without the map)."""
    try:
        from envs.scenarios import get_scene

        return get_scene(str(suite), int(index)).occupancy
    except Exception as exc:  # an optional underlay: never fail an image for it
        warnings.warn(f"{suite} #{index}: scene not rebuilt ({exc}); drawing without the map", stacklevel=2)
        return None


class View:
    """A square world window (x0, x1, y0, y1) drawn on ``size`` x ``size`` pixels, y pointing up."""

    def __init__(self, points: Sequence[np.ndarray], size: int, margin: float = 1.0, top: int = 0):
        pts = np.concatenate([np.asarray(p, dtype=np.float64).reshape(-1, 2) for p in points if np.size(p)])
        pts = pts[np.all(np.isfinite(pts), axis=1)]
        lo, hi = pts.min(axis=0) - margin, pts.max(axis=0) + margin
        centre, half = (lo + hi) / 2.0, max(float(np.max(hi - lo)) / 2.0, 2.0)
        self.x0, self.y0 = centre - half
        self.span = 2.0 * half
        self.size = int(size)
        self.scale = self.size / self.span  # pixels per metre
        self.top = int(top)  # rows above the drawing (a title line)

    def px(self, xy) -> np.ndarray:
        xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        return np.column_stack([(xy[:, 0] - self.x0) * self.scale,
                                self.top + self.size - (xy[:, 1] - self.y0) * self.scale])

    def background(self, occupancy: Optional[OccupancyMap], bottom: int = 0) -> Image.Image:
        """A palette image of ``top + size + bottom`` rows: white, the occupied cells of ``occupancy`` grey
        (sampled at the pixel centres)."""
        idx = np.full((self.top + self.size + int(bottom), self.size), _color("bg"), dtype=np.uint8)
        if occupancy is not None:
            c = (np.arange(self.size) + 0.5) / self.scale
            x = self.x0 + c
            y = self.y0 + self.span - c
            col = np.floor((x - occupancy.origin[0]) / occupancy.resolution).astype(int)
            row = np.floor((y - occupancy.origin[1]) / occupancy.resolution).astype(int)
            rows, cols = occupancy.grid.shape
            ok_c, ok_r = (col >= 0) & (col < cols), (row >= 0) & (row < rows)
            occ = np.zeros((self.size, self.size), dtype=bool)
            occ[np.ix_(ok_r, ok_c)] = occupancy.grid[np.ix_(row[ok_r], col[ok_c])]
            idx[self.top:self.top + self.size][occ] = _color("map")
        img = Image.fromarray(idx, mode="P")
        img.putpalette(_palette_bytes())
        return img


def _line(draw, view: View, xy, fill: int, width: int = 1) -> None:
    p = view.px(xy)
    if len(p) >= 2:
        draw.line([tuple(q) for q in p], fill=fill, width=width)


def _disc(draw, view: View, xy, radius_m: float, fill: int, outline: Optional[int] = None,
          min_px: float = 1.5) -> None:
    (cx, cy), = view.px(xy)
    r = max(float(radius_m) * view.scale, min_px)
    draw.ellipse([cx - r, cy - r, cx + r, cy + r], fill=fill, outline=outline)


def _goal(draw, view: View, goal, min_px: float = 4.0) -> None:
    (cx, cy), = view.px(goal)
    r = max(0.45 * view.scale, min_px)  # larger than the robot, so that a robot on the goal leaves it seen
    star = [(cx + (r if k % 2 == 0 else 0.45 * r) * np.sin(k * np.pi / 5),
             cy - (r if k % 2 == 0 else 0.45 * r) * np.cos(k * np.pi / 5)) for k in range(10)]
    draw.polygon(star, fill=_color("goal"), outline=_color("ink"))


def _robot(draw, view: View, state, radius_m: float, fill: int) -> None:
    x, y, th = (float(v) for v in state[:3])
    (cx, cy), = view.px([x, y])
    rr = max(float(radius_m) * view.scale, 2.0)
    draw.ellipse([cx - rr, cy - rr, cx + rr, cy + rr], fill=fill, outline=_color("ink"))
    draw.line([(cx, cy), (cx + 1.6 * rr * np.cos(th), cy - 1.6 * rr * np.sin(th))], fill=_color("ink"), width=2)


def _view_of(logs: Sequence[EpisodeLog], size: int, top: int = 0) -> View:
    pts = []
    for log in logs:
        pts += [log.robot_states[:, :2], log.goal[None, :]]
        if log.ped_positions.size:
            pts.append(log.ped_positions.reshape(-1, 2))
    return View(pts, size, top=top)


def _outcome_color(log: EpisodeLog) -> int:
    name = log.outcome.value
    return _color(name) if name in PALETTE else _color("robot")


def thumbnail(log: EpisodeLog, path, occupancy: Optional[OccupancyMap] = None, size: int = 160) -> Path:
    """A PNG of the whole episode: map, pedestrian paths (light) and final positions, the robot's path in
    the colour of its outcome (blue success, red collision, purple timeout, brown error), start and goal."""
    view = _view_of([log], size)
    img = view.background(occupancy)
    draw = ImageDraw.Draw(img)
    for j in range(log.ped_positions.shape[1]):
        _line(draw, view, log.ped_positions[:, j], _color("ped_path"))
    for j in range(log.ped_positions.shape[1]):
        _disc(draw, view, log.ped_positions[-1, j], log.ped_radii[j], _color("ped"))
    _goal(draw, view, log.goal)
    _line(draw, view, log.robot_states[:, :2], _outcome_color(log), width=2)
    (sx, sy), = view.px(log.robot_states[0, :2])
    draw.rectangle([sx - 2.5, sy - 2.5, sx + 2.5, sy + 2.5], fill=_color("ink"))
    _disc(draw, view, log.robot_states[-1, :2], log.robot_radius, _outcome_color(log), outline=_color("ink"))
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    img.save(path, format="PNG", optimize=False)
    return path


def episode_gif(log: EpisodeLog, path, occupancy: Optional[OccupancyMap] = None, size: int = 256,
                max_frames: int = 60, title: str = "") -> Path:
    """An animated GIF of the episode, at real time: at most ``max_frames`` frames evenly spaced over the
    recorded states (the last always kept, and held for a second), each with the robot's trail, the
    pedestrians (discs, velocity ticks of 1 s), ``title`` and the time; the last frame names the outcome."""
    if int(max_frames) < 2:
        raise ValueError(f"episode_gif: max_frames must be >= 2, got {max_frames!r}")
    view = _view_of([log], size, top=26)  # two text lines: the title, then the time and outcome
    base = view.background(occupancy)
    font = _font()
    ImageDraw.Draw(base).text((3, 1), title, fill=_color("ink"), font=font)
    T, N = log.robot_states.shape[0], log.ped_positions.shape[1]
    steps = np.unique(np.linspace(0, T - 1, min(int(max_frames), T)).round().astype(int))
    stride = np.diff(steps, append=steps[-1] + 1)
    robot_px = [tuple(q) for q in view.px(log.robot_states[:, :2])]
    ped_px = view.px(log.ped_positions).reshape(T, N, 2)  # every pixel position at once: numpy per frame is slow
    tip_px = view.px(log.ped_positions + log.ped_velocities).reshape(T, N, 2)
    ped_r = np.maximum(np.asarray(log.ped_radii, dtype=np.float64) * view.scale, 1.5)
    frames = []
    for t in steps:
        img = base.copy()
        draw = ImageDraw.Draw(img)
        _goal(draw, view, log.goal)
        if t > 0:
            draw.line(robot_px[:t + 1], fill=_color("robot"), width=2)
        for (cx, cy), (vx, vy), r in zip(ped_px[t].tolist(), tip_px[t].tolist(), ped_r.tolist()):
            draw.ellipse([cx - r, cy - r, cx + r, cy + r], fill=_color("ped"), outline=_color("ink"))
            draw.line([(cx, cy), (vx, vy)], fill=_color("ink"))
        final = t == T - 1
        _robot(draw, view, log.robot_states[t], log.robot_radius, _outcome_color(log) if final else _color("robot"))
        text = f"t = {t * log.dt:.2f} s" + (f"  [{log.outcome.value}]" if final else "")
        draw.text((3, 13), text, fill=_color("ink"), font=font)
        frames.append(img)
    durations = [max(int(round(1000.0 * log.dt * s)), 20) for s in stride]
    durations[-1] = 1000
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    frames[0].save(path, format="GIF", save_all=True, append_images=frames[1:], duration=durations, loop=0,
                   optimize=False, disposal=1)
    return path


@dataclass
class PathLog:
    """The parts of an :class:`envs.types.EpisodeLog` that :func:`side_by_side` draws (see :func:`read_path_log`)."""

    robot_states: np.ndarray
    ped_positions: np.ndarray
    ped_radii: np.ndarray
    goal: np.ndarray
    robot_radius: float
    dt: float
    outcome: Outcome
    has_map: bool
    suite: str
    index: int


def read_path_log(path) -> PathLog:
    """Read only what :func:`side_by_side` needs from an ``EpisodeLog.save_npz`` file (an .npz decompresses
    each array on access, so a third of the arrays is about a third of the time)."""
    with np.load(path, allow_pickle=False) as z:
        return PathLog(robot_states=z["robot_states"], ped_positions=z["ped_positions"], ped_radii=z["ped_radii"],
                       goal=z["goal"], robot_radius=float(z["robot_radius"]), dt=float(z["dt"]),
                       outcome=Outcome(str(z["outcome"])), has_map=bool(z["has_map"]), suite=str(z["suite"]),
                       index=int(z["index"]))


def side_by_side(logs: Sequence, labels: Sequence[str], path, occupancy: Optional[OccupancyMap] = None,
                 size: int = 420, title: str = "") -> Path:
    """One scene, several episodes (:class:`envs.types.EpisodeLog` or :class:`PathLog`): every robot path in
    the colour of its label (k-th label = :func:`label_color` (k)), ending in a disc of that colour with a
    black (success) or red (any other outcome) outline; the pedestrians' paths (grey) of the first log (they
    do not react to the robot, so they are the same in every episode of the scene), start and goal; a legend
    with each label's outcome."""
    logs = list(logs)
    if not logs or len(logs) != len(labels):
        raise ValueError(f"side_by_side: {len(logs)} logs for {len(labels)} labels (need the same, at least one)")
    order = list(dict.fromkeys(labels))
    line_h = 12
    view = _view_of(logs, size, top=14)
    canvas = view.background(occupancy, bottom=line_h * len(logs) + 6)
    draw = ImageDraw.Draw(canvas)
    font = _font()
    first = logs[0]
    for j in range(first.ped_positions.shape[1]):  # grey, apart from the labels' colours
        _line(draw, view, first.ped_positions[:, j], _color("faint_path"))
        _disc(draw, view, first.ped_positions[0, j], first.ped_radii[j], _color("faint"), outline=_color("ink"))
    _goal(draw, view, first.goal, min_px=6.0)
    (sx, sy), = view.px(first.robot_states[0, :2])
    draw.rectangle([sx - 3, sy - 3, sx + 3, sy + 3], fill=_color("ink"))
    for log, label in zip(logs, labels):
        c = LABEL_BASE + order.index(label) % len(LABEL_COLORS)
        _line(draw, view, log.robot_states[:, :2], c, width=2)
        (ex, ey), = view.px(log.robot_states[-1, :2])
        rr = max(float(log.robot_radius) * view.scale, 2.5)
        ring = _color("ink") if log.outcome.value == "success" else _color("collision")
        draw.ellipse([ex - rr, ey - rr, ex + rr, ey + rr], fill=c, outline=ring, width=2)
    draw.text((3, 1), title, fill=_color("ink"), font=font)
    y = view.top + size + 3
    for log, label in zip(logs, labels):
        c = LABEL_BASE + order.index(label) % len(LABEL_COLORS)
        draw.rectangle([4, y + 2, 14, y + 10], fill=c)
        seconds = (log.robot_states.shape[0] - 1) * log.dt
        draw.text((18, y), f"{label}: {log.outcome.value} after {seconds:.2f} s", fill=_color("ink"),
                  font=font)
        y += line_h
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    canvas.save(path, format="PNG", optimize=False)
    return path

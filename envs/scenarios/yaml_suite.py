"""User-defined scenes in a YAML file (suite name ``"yaml:<path>"``).

Format (all lengths in metres, world frame, angles in radians)::

    # optional top-level defaults, merged into every scene (scene keys win)
    defaults:
      robot: {speed: 0.6}
    scenes:
      - name: head_on              # optional, stored in meta["name"]
        category: passing          # optional tag (default "yaml")
        seed: 7                    # optional (default: the scene's position in the file)
        robot:
          start: [0.0, 0.0, 0.0]   # x, y, heading (required)
          goal: [6.0, 0.0]         # required
          speed: 0.6               # v0 (default 0)
          omega: 0.0               # w0 (default 0)
          radius: 0.25             # default 0.25
        pedestrians:               # optional list
          - position: [4.0, 0.0]   # required
            velocity: [-0.5, 0.0]  # default [0, 0]
            goal: [-10.0, 0.0]     # default: position + velocity * 30 if moving, else the position
            pref_speed: 0.5        # default: its speed if moving, 1.0 if at rest with a distinct goal,
                                   # else 0.2 (the stored-scene floor)
            radius: 0.25           # default 0.25
            group: -1              # group id, -1 = none (default)
        map:                       # optional occupancy grid (OccupancyMap conventions)
          resolution: 0.1
          origin: [-5.0, -5.0]     # world position of the grid's lower-left corner
          # either a picture, first line = TOP row (highest y), '#' (or '1') occupied, '.' (or '0') free:
          rows: ["..........", "..####....", ".........."]
          # or boxes [x0, y0, x1, y1] on a grid of `shape: [rows, cols]`:
          # shape: [100, 100]
          # rectangles: [[1.0, 1.0, 2.0, 3.0]]
          allow_outside: false     # default: every position and goal must lie on the grid (see below)
        meta: {source: "my lab"}   # optional mapping of plain values

A file may also be a bare list of scenes.  Every scene is validated by
:class:`envs.types.Scene` (no overlapping agents) and, when it has a map, every
robot start and goal and every pedestrian position and goal must lie in a free
cell of the grid: a point in a wall is always an error, a point off the grid is
an error unless ``allow_outside: true`` (the world beyond the grid is then free
space, as in the built-in ``training`` maps), because a typo in a coordinate
otherwise only shows as an episode that times out.  :func:`load_yaml_suite`
checks every scene and reports all the broken ones at once, one line each,
naming the scene position and the key.  :func:`dump_yaml_suite` writes scenes
in this format (``rows`` pictures, ``allow_outside`` where a point lies off the
grid) so that loading them back gives the same scenes (``suite`` becomes
``"yaml:<path>"``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Iterable

import numpy as np
import yaml

from envs.scenarios.maps import grid_from_rectangles
from envs.types import DEFAULT_RADIUS, OccupancyMap, Scene

_SCENE_KEYS = {"name", "category", "seed", "robot", "pedestrians", "map", "meta"}
_ROBOT_KEYS = {"start", "goal", "speed", "omega", "radius"}
_PED_KEYS = {"position", "velocity", "goal", "pref_speed", "radius", "group"}
_MAP_KEYS = {"resolution", "origin", "rows", "shape", "rectangles", "allow_outside"}
_OCCUPIED = {"#": True, "1": True, ".": False, "0": False}
DEFAULT_GOAL_HORIZON = 30.0


def _check_keys(where: str, mapping, allowed: set) -> dict:
    if not isinstance(mapping, dict):
        raise ValueError(f"{where}: expected a mapping, got {type(mapping).__name__}")
    unknown = set(mapping) - allowed
    if unknown:
        raise ValueError(f"{where}: unknown key(s) {sorted(unknown)}; allowed: {sorted(allowed)}")
    return mapping


def _vector(where: str, value, n: int) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        raise ValueError(f"{where}: expected {n} numbers, got {value!r}") from None
    if arr.shape != (n,) or not np.all(np.isfinite(arr)):
        raise ValueError(f"{where}: expected {n} finite numbers, got {value!r}")
    return arr


def _merge(defaults: dict, scene: dict) -> dict:
    out = dict(defaults)
    for key, val in scene.items():
        if isinstance(val, dict) and isinstance(out.get(key), dict):
            out[key] = {**out[key], **val}
        else:
            out[key] = val
    return out


def _pedestrian(where: str, spec: dict) -> tuple:
    _check_keys(where, spec, _PED_KEYS)
    if "position" not in spec:
        raise ValueError(f"{where}: missing required key 'position'")
    pos = _vector(f"{where}.position", spec["position"], 2)
    vel = _vector(f"{where}.velocity", spec.get("velocity", [0.0, 0.0]), 2)
    speed = float(np.hypot(*vel))
    moving = speed > 0.05
    if "goal" in spec:
        goal = _vector(f"{where}.goal", spec["goal"], 2)
    else:
        goal = pos + vel * DEFAULT_GOAL_HORIZON if moving else pos.copy()
    if "pref_speed" in spec:
        pref = float(spec["pref_speed"])
    elif moving:
        pref = speed
    else:
        pref = 1.0 if float(np.hypot(*(goal - pos))) > 1e-9 else 0.2
    radius = float(spec.get("radius", DEFAULT_RADIUS))
    group = spec.get("group", -1)
    if isinstance(group, bool) or not isinstance(group, int):
        raise ValueError(f"{where}.group: expected an integer (-1 = no group), got {group!r}")
    return pos, vel, goal, pref, radius, group


def _occupancy(where: str, spec: dict) -> OccupancyMap:
    _check_keys(where, spec, _MAP_KEYS)
    if not isinstance(spec.get("allow_outside", False), bool):
        raise ValueError(f"{where}.allow_outside: expected true or false, got {spec['allow_outside']!r}")
    if "resolution" not in spec:
        raise ValueError(f"{where}: missing required key 'resolution'")
    res = float(spec["resolution"])
    origin = tuple(_vector(f"{where}.origin", spec.get("origin", [0.0, 0.0]), 2))
    if ("rows" in spec) == ("rectangles" in spec):
        raise ValueError(f"{where}: give exactly one of 'rows' (a picture) or 'rectangles'")
    if "rows" in spec:
        lines = spec["rows"]
        if not isinstance(lines, list) or not lines or not all(isinstance(s, str) for s in lines):
            raise ValueError(f"{where}.rows: expected a non-empty list of strings")
        if len({len(s) for s in lines}) != 1:
            raise ValueError(f"{where}.rows: all rows must have the same length, got {sorted({len(s) for s in lines})}")
        bad = sorted({ch for s in lines for ch in s} - set(_OCCUPIED))
        if bad:
            raise ValueError(f"{where}.rows: characters {bad} are not allowed; use '#'/'1' occupied, '.'/'0' free")
        grid = np.array([[_OCCUPIED[ch] for ch in s] for s in reversed(lines)], dtype=bool)
    else:
        if "shape" not in spec:
            raise ValueError(f"{where}: 'rectangles' needs 'shape: [rows, cols]'")
        shape = spec["shape"]
        if (not isinstance(shape, list) or len(shape) != 2
                or not all(isinstance(v, int) and not isinstance(v, bool) and v > 0 for v in shape)):
            raise ValueError(f"{where}.shape: expected two positive integers [rows, cols], got {shape!r}")
        if not isinstance(spec["rectangles"], list):
            raise ValueError(f"{where}.rectangles: expected a list of [x0, y0, x1, y1]")
        grid = grid_from_rectangles(spec["rectangles"], (shape[0], shape[1]), res, origin)
    try:
        return OccupancyMap(grid=grid, resolution=res, origin=origin)
    except ValueError as err:
        raise ValueError(f"{where}: {err}") from None


def _on_grid(occ: OccupancyMap, point: np.ndarray) -> bool:
    row, col = occ.world_to_cell(point[None, :])
    return bool(0 <= row[0] < occ.grid.shape[0] and 0 <= col[0] < occ.grid.shape[1])


def _check_on_map(occ: OccupancyMap, points: list, allow_outside: bool) -> None:
    """Reject a ``(key, point, hint)`` in a wall, or off the grid unless ``allow_outside``; the first one raises."""
    x0, y0 = occ.origin
    x1, y1 = x0 + occ.grid.shape[1] * occ.resolution, y0 + occ.grid.shape[0] * occ.resolution
    for key, point, hint in points:
        shown = np.round(point, 3).tolist()
        if not _on_grid(occ, point):
            if not allow_outside:
                raise ValueError(f"{key}: {hint}{shown} is outside the map (x in [{x0:g}, {x1:g}), y in "
                                 f"[{y0:g}, {y1:g})); move it onto the grid, or set map.allow_outside: true "
                                 f"if the world beyond the grid is meant to be free space")
        elif occ.is_occupied(point[None, :])[0]:
            raise ValueError(f"{key}: {hint}{shown} lies inside a wall (an occupied map cell); "
                             f"positions and goals must be in free cells")


def scene_from_dict(spec: dict, position: int, suite: str) -> Scene:
    """One Scene from its YAML mapping (``position`` = index in the file)."""
    where = f"scenes[{position}]"
    _check_keys(where, spec, _SCENE_KEYS)
    if "robot" not in spec:
        raise ValueError(f"{where}: missing required key 'robot'")
    robot = _check_keys(f"{where}.robot", spec["robot"], _ROBOT_KEYS)
    for key in ("start", "goal"):
        if key not in robot:
            raise ValueError(f"{where}.robot: missing required key {key!r}")
    peds_spec = spec.get("pedestrians") or []
    if not isinstance(peds_spec, list):
        raise ValueError(f"{where}.pedestrians: expected a list, got {type(peds_spec).__name__}")
    peds = [_pedestrian(f"{where}.pedestrians[{i}]", p) for i, p in enumerate(peds_spec)]
    n = len(peds)
    meta = spec.get("meta") or {}
    if not isinstance(meta, dict):
        raise ValueError(f"{where}.meta: expected a mapping, got {type(meta).__name__}")
    meta = dict(meta)
    if "name" in spec:
        meta["name"] = str(spec["name"])
    seed = spec.get("seed", position)
    if isinstance(seed, bool) or not isinstance(seed, int):
        raise ValueError(f"{where}.seed: expected an integer, got {seed!r}")
    start = _vector(f"{where}.robot.start", robot["start"], 3)
    goal = _vector(f"{where}.robot.goal", robot["goal"], 2)
    occupancy = _occupancy(f"{where}.map", spec["map"]) if spec.get("map") is not None else None
    if occupancy is not None:
        points = [(f"{where}.robot.start", start[:2], ""), (f"{where}.robot.goal", goal, "")]
        for i, (ped, ped_spec) in enumerate(zip(peds, peds_spec)):
            points.append((f"{where}.pedestrians[{i}].position", ped[0], ""))
            hint = "" if "goal" in ped_spec else f"the default goal (position + velocity * {DEFAULT_GOAL_HORIZON:g} s) "
            points.append((f"{where}.pedestrians[{i}].goal", ped[2], hint))
        _check_on_map(occupancy, points, bool(spec["map"].get("allow_outside", False)))
    try:
        return Scene(
            robot_start=start,
            goal=goal,
            ped_positions=np.array([p[0] for p in peds]).reshape(n, 2),
            ped_velocities=np.array([p[1] for p in peds]).reshape(n, 2),
            ped_goals=np.array([p[2] for p in peds]).reshape(n, 2),
            ped_pref_speeds=np.array([p[3] for p in peds], dtype=np.float64),
            ped_radii=np.array([p[4] for p in peds], dtype=np.float64),
            ped_group_ids=np.array([p[5] for p in peds], dtype=np.int64),
            robot_speed=float(robot.get("speed", 0.0)),
            robot_omega=float(robot.get("omega", 0.0)),
            robot_radius=float(robot.get("radius", DEFAULT_RADIUS)),
            occupancy=occupancy,
            category=str(spec.get("category", "yaml")),
            suite=suite,
            index=position,
            seed=seed,
            meta=meta,
        )
    except ValueError as err:
        if str(err).startswith(where):
            raise
        raise ValueError(f"{where}: {err}") from None


def _read(path) -> list:
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"YAML suite file {str(path)!r} does not exist")
    with open(path, "r", encoding="utf-8") as fh:
        try:
            data = yaml.safe_load(fh)
        except yaml.YAMLError as err:
            raise ValueError(f"{path}: not a valid YAML file: {' '.join(str(err).split())}") from None
    if isinstance(data, list):
        return data
    if isinstance(data, dict):
        unknown = set(data) - {"scenes", "defaults"}
        if unknown:
            raise ValueError(f"{path}: unknown top-level key(s) {sorted(unknown)}; allowed: ['defaults', 'scenes']")
        scenes = data.get("scenes")
        if not isinstance(scenes, list):
            raise ValueError(f"{path}: 'scenes' must be a list of scene mappings")
        defaults = data.get("defaults") or {}
        if not isinstance(defaults, dict):
            raise ValueError(f"{path}: 'defaults' must be a mapping")
        return [_merge(defaults, s) if isinstance(s, dict) else s for s in scenes]
    raise ValueError(f"{path}: expected a list of scenes or a mapping with 'scenes', got {type(data).__name__}")


def load_yaml_suite(path) -> list[Scene]:
    """All scenes of a YAML suite file (format in the module docstring); ``suite = "yaml:<path>"``.

    Every scene is checked before any is returned; a ValueError lists every broken scene, one line each
    (``scenes[<i>].<key>: <what is wrong>``), so that a file is fixed in one pass rather than one error a run.
    """
    suite = f"yaml:{path}"
    specs = _read(path)
    scenes, errors = [], []
    for i, spec in enumerate(specs):
        try:
            scenes.append(scene_from_dict(spec, i, suite))
        except ValueError as err:
            errors.append(" ".join(str(err).split()))
    if errors:
        raise ValueError(f"YAML suite file {str(path)!r}: {len(errors)} of {len(specs)} scenes are invalid:\n"
                         + "\n".join(f"  {e}" for e in errors))
    return scenes


def yaml_suite_size(path) -> int:
    return len(_read(path))


def load_yaml_scene(path, index: int) -> Scene:
    specs = _read(path)
    if not 0 <= index < len(specs):
        raise ValueError(f"scene index {index} is outside suite 'yaml:{path}'; valid range: 0..{len(specs) - 1}")
    return scene_from_dict(specs[index], index, f"yaml:{path}")


def _plain(value):
    """numpy scalars/arrays -> Python values yaml.safe_dump accepts."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, np.generic):
        return value.item()
    return value


def scene_to_dict(scene: Scene) -> dict:
    """The YAML mapping of a Scene (pedestrian goals and preferred speeds written explicitly).

    A scene with recorded pedestrian tracks (the ``eth_ucy`` suites) has no YAML form: ValueError."""
    if scene.tracks is not None:
        raise ValueError(f"scene {scene.suite or 'scene'} #{scene.index} replays recorded pedestrian tracks, which the "
                         f"YAML format cannot hold")
    out = {
        "category": scene.category,
        "seed": int(scene.seed),
        "robot": {"start": scene.robot_start.tolist(), "goal": scene.goal.tolist(), "speed": scene.robot_speed,
                  "omega": scene.robot_omega, "radius": scene.robot_radius},
        "pedestrians": [
            {"position": scene.ped_positions[i].tolist(), "velocity": scene.ped_velocities[i].tolist(),
             "goal": scene.ped_goals[i].tolist(), "pref_speed": float(scene.ped_pref_speeds[i]),
             "radius": float(scene.ped_radii[i]), "group": int(scene.ped_group_ids[i])}
            for i in range(scene.num_pedestrians)],
    }
    if scene.occupancy is not None:
        occ = scene.occupancy
        out["map"] = {"resolution": float(occ.resolution), "origin": list(occ.origin),
                      "rows": ["".join("#" if v else "." for v in row) for row in occ.grid[::-1]]}
        points = [scene.robot_start[:2], scene.goal, *scene.ped_positions, *scene.ped_goals]
        if not all(_on_grid(occ, np.asarray(p, dtype=np.float64)) for p in points):
            out["map"]["allow_outside"] = True
    meta = dict(scene.meta)
    if "name" in meta:
        out["name"] = str(meta.pop("name"))
    if meta:
        out["meta"] = _plain(meta)
    return out


def dump_yaml_suite(scenes: Iterable[Scene], path) -> Path:
    """Write scenes to a YAML suite file that :func:`load_yaml_suite` reads back to the same scenes."""
    path = Path(path)
    data = {"scenes": [_plain(scene_to_dict(s)) for s in scenes]}
    with open(path, "w", encoding="utf-8") as fh:
        yaml.safe_dump(data, fh, sort_keys=False, default_flow_style=None, width=10_000)
    return path

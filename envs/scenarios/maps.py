"""Procedural indoor occupancy maps and grid utilities.

The training maps are ego-centred crops of 50 x 50 cells of 0.2 m (10 m x 10 m,
robot at the centre, origin ``(-5, -5)``) in the :class:`envs.types.OccupancyMap`
convention: ``grid[row, col]``, row <-> y, col <-> x, cell centres at
``origin + (index + 0.5) * resolution``.  Every shape is rasterised by testing
cell *centres*, so there is no half-cell ambiguity between the two conventions
the original code mixed.

Map types and their probabilities: open 0.05, single_wall 0.15,
corridor 0.15, L_corner 0.12, dead_end 0.10, doorway 0.13, room 0.10,
pillars 0.12, narrow_passage 0.08.  Walls are 0.3 m thick; corridor half-width
U(1.0, 1.5) and length U(4, 6.5); door width U(1.5, 2.2); narrow-passage gap
U(1.5, 1.8); 3-7 pillars of 0.3-0.6 m; start clearance >= 0.6 m.  The remaining
shape parameters (wall lengths and offsets, pocket and room sizes) are the
values of the public procedural generator.

Also here: the corridor map of the ``geometric`` suite and the reachability
test (rasterised pedestrian discs, free space eroded by the robot radius,
8-connected components from the robot cell to the goal cell) used as the
training suite's final filter.
"""

from __future__ import annotations

import math
from typing import Optional, Sequence

import numpy as np

from envs.scenarios.common import categorical
from envs.types import OccupancyMap
from envs.validation import check_number


#: Ego crop of the training maps.
CROP_CELLS = 50
CROP_RESOLUTION = 0.2
CROP_ORIGIN = (-5.0, -5.0)
CROP_HALF_EXTENT = 5.0

WALL_THICKNESS = 0.3
START_CLEARANCE = 0.6
MAX_MAP_RETRIES = 8

#: Procedural map types and probabilities, in draw order.
MAP_TYPE_PROBS: dict[str, float] = {
    "open": 0.05,
    "single_wall": 0.15,
    "corridor": 0.15,
    "L_corner": 0.12,
    "dead_end": 0.10,
    "doorway": 0.13,
    "room": 0.10,
    "pillars": 0.12,
    "narrow_passage": 0.08,
}
MAP_TYPES = tuple(MAP_TYPE_PROBS)


# --------------------------------------------------------------------------------------
# rasterisation primitives
# --------------------------------------------------------------------------------------
def _index_window(lo: float, hi: float, origin: float, resolution: float, n: int) -> tuple[int, int]:
    """Index range ``[i0, i1)`` of the cells whose centres may lie in ``[lo, hi]``."""
    i0 = max(0, int(math.floor((lo - origin) / resolution - 0.5)))
    i1 = min(n, int(math.ceil((hi - origin) / resolution + 0.5)) + 1)
    return i0, i1


def draw_segment(grid: np.ndarray, p0, p1, thickness: float, resolution: float, origin) -> None:
    """Mark (in place) every cell whose centre lies within ``thickness / 2`` of segment p0-p1."""
    x0, y0 = float(p0[0]), float(p0[1])
    x1, y1 = float(p1[0]), float(p1[1])
    half = thickness / 2.0
    rows, cols = grid.shape
    c0, c1 = _index_window(min(x0, x1) - half, max(x0, x1) + half, origin[0], resolution, cols)
    r0, r1 = _index_window(min(y0, y1) - half, max(y0, y1) + half, origin[1], resolution, rows)
    if c0 >= c1 or r0 >= r1:
        return
    xs = origin[0] + (np.arange(c0, c1) + 0.5) * resolution
    ys = origin[1] + (np.arange(r0, r1) + 0.5) * resolution
    dx, dy = x1 - x0, y1 - y0
    seg2 = dx * dx + dy * dy
    px = xs[None, :] - x0
    py = ys[:, None] - y0
    if seg2 < 1e-12:
        t = np.zeros((1, 1))
    else:
        t = np.clip((px * dx + py * dy) / seg2, 0.0, 1.0)
    ex = px - t * dx
    ey = py - t * dy
    grid[r0:r1, c0:c1] |= (ex * ex + ey * ey) <= half * half + 1e-12


def draw_rectangle(grid: np.ndarray, centre, size, angle: float, resolution: float, origin) -> None:
    """Mark (in place) every cell whose centre lies inside a rotated ``size = (w, h)`` rectangle."""
    cx, cy = float(centre[0]), float(centre[1])
    w, h = float(size[0]), float(size[1])
    reach = 0.5 * math.hypot(w, h)
    rows, cols = grid.shape
    c0, c1 = _index_window(cx - reach, cx + reach, origin[0], resolution, cols)
    r0, r1 = _index_window(cy - reach, cy + reach, origin[1], resolution, rows)
    if c0 >= c1 or r0 >= r1:
        return
    xs = origin[0] + (np.arange(c0, c1) + 0.5) * resolution - cx
    ys = origin[1] + (np.arange(r0, r1) + 0.5) * resolution - cy
    ca, sa = math.cos(angle), math.sin(angle)
    lx = ca * xs[None, :] + sa * ys[:, None]
    ly = -sa * xs[None, :] + ca * ys[:, None]
    grid[r0:r1, c0:c1] |= (np.abs(lx) <= w / 2) & (np.abs(ly) <= h / 2)


def draw_discs(grid: np.ndarray, centres: np.ndarray, radius: float, resolution: float, origin) -> None:
    """Mark (in place) every cell whose centre lies within ``radius`` of any of ``centres [M, 2]``."""
    for x, y in np.asarray(centres, dtype=np.float64).reshape(-1, 2):
        rows, cols = grid.shape
        c0, c1 = _index_window(x - radius, x + radius, origin[0], resolution, cols)
        r0, r1 = _index_window(y - radius, y + radius, origin[1], resolution, rows)
        if c0 >= c1 or r0 >= r1:
            continue
        xs = origin[0] + (np.arange(c0, c1) + 0.5) * resolution - x
        ys = origin[1] + (np.arange(r0, r1) + 0.5) * resolution - y
        grid[r0:r1, c0:c1] |= (xs[None, :] ** 2 + ys[:, None] ** 2) <= radius * radius


def disc_structure(radius_cells: float) -> np.ndarray:
    """Boolean structuring element of the cell offsets within ``radius_cells`` of the centre."""
    k = int(math.floor(radius_cells))
    off = np.arange(-k, k + 1)
    return (off[None, :] ** 2 + off[:, None] ** 2) <= radius_cells * radius_cells + 1e-9


def crop_map(grid: np.ndarray) -> OccupancyMap:
    """Wrap a 50 x 50 ego grid as an :class:`OccupancyMap` (0.2 m cells, origin (-5, -5))."""
    return OccupancyMap(grid=grid, resolution=CROP_RESOLUTION, origin=CROP_ORIGIN)


def empty_crop() -> np.ndarray:
    return np.zeros((CROP_CELLS, CROP_CELLS), dtype=bool)


# --------------------------------------------------------------------------------------
# procedural map types (ego crop, robot at the origin)
# --------------------------------------------------------------------------------------
def _unit(angle: float) -> np.ndarray:
    return np.array([math.cos(angle), math.sin(angle)])


def _goal_angle(goal: np.ndarray, rng: np.random.Generator, fallback_hi: float) -> float:
    """Direction of the goal, or a random angle in [0, fallback_hi) for a goal at the robot."""
    if float(np.hypot(goal[0], goal[1])) < 0.1:
        return float(rng.uniform(0.0, fallback_hi))
    return float(math.atan2(goal[1], goal[0]))


def _wall(grid, p0, p1):
    draw_segment(grid, p0, p1, WALL_THICKNESS, CROP_RESOLUTION, CROP_ORIGIN)


def _rect(grid, centre, size, angle):
    draw_rectangle(grid, centre, size, angle, CROP_RESOLUTION, CROP_ORIGIN)


def _single_wall(goal, rng):
    """A wall segment of length U(2, 4.5) roughly across the goal direction, U(1.5, 3) m to one side."""
    grid = empty_crop()
    near_zero = float(np.hypot(*goal)) < 0.1
    wall_angle = rng.uniform(0.0, math.pi) if near_zero else \
        math.atan2(goal[1], goal[0]) + math.pi / 2 + rng.normal(0.0, 0.3)
    length = rng.uniform(2.0, 4.5)
    offset = rng.uniform(1.5, 3.0) * rng.choice([-1.0, 1.0])
    centre = _unit(wall_angle - math.pi / 2) * offset
    axis = _unit(wall_angle)
    _wall(grid, centre + axis * length / 2, centre - axis * length / 2)
    return grid


def _corridor(goal, rng):
    """Two parallel walls along the goal direction; half-width U(1.0, 1.5), length U(4, 6.5)."""
    grid = empty_crop()
    axis_angle = _goal_angle(goal, rng, math.pi)
    half_w = rng.uniform(1.0, 1.5)
    length = rng.uniform(4.0, 6.5)
    axis = _unit(axis_angle)
    perp = np.array([-axis[1], axis[0]])
    for side in (-1.0, 1.0):
        c = side * half_w * perp
        _wall(grid, c + axis * length / 2, c - axis * length / 2)
    return grid


def _l_corner(goal, rng):
    """Two perpendicular arms of U(2, 3.5) m meeting at a corner in U(-2.5, 2.5)^2."""
    grid = empty_crop()
    corner = rng.uniform(-2.5, 2.5, size=2)
    arm1 = _unit(rng.uniform(0.0, 2 * math.pi))
    arm2 = np.array([-arm1[1], arm1[0]])
    if rng.random() < 0.5:
        arm2 = -arm2
    len1, len2 = rng.uniform(2.0, 3.5), rng.uniform(2.0, 3.5)
    _wall(grid, corner, corner + arm1 * len1)
    _wall(grid, corner, corner + arm2 * len2)
    return grid


def _dead_end(goal, rng):
    """A three-sided pocket (half-width U(1.2, 2.0), depth U(1.5, 2.5)) placed away from the goal."""
    grid = empty_crop()
    gnorm = float(np.hypot(*goal))
    if gnorm > 0.1:
        centre = -goal / gnorm * rng.uniform(2.0, 3.0) + rng.normal(0.0, 0.8, size=2)
    else:
        centre = rng.uniform(-2.5, 2.5, size=2)
    open_dir = _unit(rng.uniform(0.0, 2 * math.pi))
    perp = np.array([-open_dir[1], open_dir[0]])
    half_w = rng.uniform(1.2, 2.0)
    depth = rng.uniform(1.5, 2.5)
    back = centre - open_dir * depth
    a, b = back + perp * half_w, back - perp * half_w
    _wall(grid, a, b)
    _wall(grid, a, centre + perp * half_w)
    _wall(grid, b, centre - perp * half_w)
    return grid


def _doorway(goal, rng):
    """A 7 m wall across the goal direction at U(0.35, 0.65) of the way, door U(1.5, 2.2) m wide."""
    grid = empty_crop()
    near_zero = float(np.hypot(*goal)) < 0.1
    wall_angle = rng.uniform(0.0, math.pi) if near_zero else \
        math.atan2(goal[1], goal[0]) + math.pi / 2 + rng.normal(0.0, 0.2)
    axis = _unit(wall_angle)
    midpoint = np.zeros(2) if near_zero else goal * rng.uniform(0.35, 0.65)
    door_w = rng.uniform(1.5, 2.2)
    door_c = midpoint + axis * rng.uniform(-0.5, 0.5)
    half_len = 3.5
    _wall(grid, door_c + axis * door_w / 2, door_c + axis * half_len)
    _wall(grid, door_c - axis * door_w / 2, door_c - axis * half_len)
    return grid


def _room(goal, rng):
    """A room of half-sizes U(2, 3) around the robot with one door U(1.5, 2.2) on the side nearest the goal."""
    grid = empty_crop()
    half_w, half_h = rng.uniform(2.0, 3.0), rng.uniform(2.0, 3.0)
    cx, cy = rng.uniform(-0.5, 0.5, size=2)
    corners = [np.array([cx - half_w, cy - half_h]), np.array([cx + half_w, cy - half_h]),
               np.array([cx + half_w, cy + half_h]), np.array([cx - half_w, cy + half_h])]
    if float(np.hypot(*goal)) > 0.1:
        gx, gy = goal
        gaps = [abs(gy - (cy - half_h)), abs(gx - (cx + half_w)), abs(gy - (cy + half_h)), abs(gx - (cx - half_w))]
        door_side = int(np.argmin(gaps))
    else:
        door_side = int(rng.integers(0, 4))
    door_w = rng.uniform(1.5, 2.2)
    for i in range(4):
        a, b = corners[i], corners[(i + 1) % 4]
        if i == door_side:
            mid = (a + b) / 2
            u = (b - a) / np.linalg.norm(b - a)
            _wall(grid, a, mid - u * door_w / 2)
            _wall(grid, mid + u * door_w / 2, b)
        else:
            _wall(grid, a, b)
    return grid


def _pillars(goal, rng):
    """3-7 square pillars of 0.3-0.6 m in [-3, 3]^2, >= 0.8 m from the robot and each other, 0.6 m from the goal."""
    grid = empty_crop()
    placed: list[tuple[float, float]] = []
    for _ in range(int(rng.integers(3, 8))):
        for _ in range(20):
            x, y = rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)
            if math.hypot(x, y) < 0.8 or math.hypot(x - goal[0], y - goal[1]) < 0.6:
                continue
            if any(math.hypot(x - px, y - py) < 0.8 for px, py in placed):
                continue
            size = rng.uniform(0.3, 0.6)
            _rect(grid, (x, y), (size, size), rng.uniform(0.0, math.pi / 2))
            placed.append((x, y))
            break
    return grid


def _narrow_passage(goal, rng):
    """Two blocks of U(0.8, 1.4)^2 either side of a U(1.5, 1.8) m gap on the way to the goal."""
    grid = empty_crop()
    if float(np.hypot(*goal)) < 0.1:
        angle = rng.uniform(0.0, math.pi)
        midpoint = rng.uniform(-2.0, 2.0, size=2)
    else:
        angle = math.atan2(goal[1], goal[0]) + math.pi / 2
        midpoint = goal * rng.uniform(0.3, 0.6)
    perp = _unit(angle)
    gap = rng.uniform(1.5, 1.8)
    for side in (-1.0, 1.0):
        centre = midpoint + side * perp * (gap / 2 + 0.6)
        size = (rng.uniform(0.8, 1.4), rng.uniform(0.8, 1.4))
        _rect(grid, centre, size, rng.uniform(0.0, math.pi / 2))
    return grid


_BUILDERS = {
    "open": lambda goal, rng: empty_crop(),
    "single_wall": _single_wall,
    "corridor": _corridor,
    "L_corner": _l_corner,
    "dead_end": _dead_end,
    "doorway": _doorway,
    "room": _room,
    "pillars": _pillars,
    "narrow_passage": _narrow_passage,
}


def make_procedural_map(map_type: str, goal, rng: np.random.Generator) -> np.ndarray:
    """One 50 x 50 ego grid of the given type, laid out relative to the goal (robot at the origin)."""
    if map_type not in _BUILDERS:
        raise ValueError(f"map_type {map_type!r} is unknown; allowed: {list(MAP_TYPES)}")
    return _BUILDERS[map_type](np.asarray(goal, dtype=np.float64), rng)


# --------------------------------------------------------------------------------------
# checks
# --------------------------------------------------------------------------------------
def start_is_clear(grid: np.ndarray, clearance: float = START_CLEARANCE) -> bool:
    """True if no occupied cell centre of the ego crop lies within ``clearance`` (+ half a cell) of the robot."""
    rows, cols = np.nonzero(grid)
    if rows.size == 0:
        return True
    x = CROP_ORIGIN[0] + (cols + 0.5) * CROP_RESOLUTION
    y = CROP_ORIGIN[1] + (rows + 0.5) * CROP_RESOLUTION
    lim = clearance + CROP_RESOLUTION / 2
    return bool(np.min(x * x + y * y) >= lim * lim)


def point_cell_occupied(grid: np.ndarray, point, resolution: float = CROP_RESOLUTION,
                        origin=CROP_ORIGIN) -> bool:
    """True if ``point`` falls in an occupied cell (outside the grid counts as free)."""
    col = int(math.floor((float(point[0]) - origin[0]) / resolution))
    row = int(math.floor((float(point[1]) - origin[1]) / resolution))
    if 0 <= row < grid.shape[0] and 0 <= col < grid.shape[1]:
        return bool(grid[row, col])
    return False


def goal_reachable(occupied: np.ndarray, goal, robot_radius: float = 0.25,
                   start=(0.0, 0.0), resolution: float = CROP_RESOLUTION, origin=CROP_ORIGIN) -> bool:
    """Reachability in configuration space (final filter).

    Occupied cells are dilated by the robot radius plus half a cell (the
    environment's map-collision distance), i.e. the free space is
    eroded; then the 8-connected free component of the robot's cell must contain
    the goal's cell.  A goal outside the grid counts as reachable when that
    component touches the grid border (everything outside the crop is free).
    """
    from scipy import ndimage  # imported here: `import envs.scenarios` stays fast for map-free suites

    radius_cells = (robot_radius + resolution / 2) / resolution
    blocked = ndimage.binary_dilation(occupied, structure=disc_structure(radius_cells))
    rows, cols = blocked.shape

    def cell(p):
        return (int(math.floor((float(p[1]) - origin[1]) / resolution)),
                int(math.floor((float(p[0]) - origin[0]) / resolution)))

    sr, sc = cell(start)
    if not (0 <= sr < rows and 0 <= sc < cols):
        raise ValueError(f"goal_reachable: start {tuple(start)} lies outside the grid")
    if blocked[sr, sc]:
        return False
    labels, _ = ndimage.label(~blocked, structure=np.ones((3, 3), dtype=bool))
    comp = labels == labels[sr, sc]
    gr, gc = cell(goal)
    if 0 <= gr < rows and 0 <= gc < cols:
        return bool(comp[gr, gc])
    return bool(comp[0, :].any() or comp[-1, :].any() or comp[:, 0].any() or comp[:, -1].any())


def sample_procedural_map(goal, rng: np.random.Generator, max_retries: int = MAX_MAP_RETRIES,
                          probs: Optional[dict[str, float]] = None) -> tuple[Optional[np.ndarray], str]:
    """Draw a map type by its probability and build it; retry until admissible.

    A map is admissible when the start is clear by 0.6 m, the goal cell is free
    and the goal is reachable (:func:`goal_reachable`).  After ``max_retries``
    failures there is no map: returns ``(None, "none")``.
    """
    table = MAP_TYPE_PROBS if probs is None else probs
    goal = np.asarray(goal, dtype=np.float64)
    for _ in range(max_retries):
        map_type = categorical(rng, table)
        grid = make_procedural_map(map_type, goal, rng)
        if not start_is_clear(grid) or point_cell_occupied(grid, goal):
            continue
        if map_type != "open" and not goal_reachable(grid, goal):
            continue
        return grid, map_type
    return None, "none"


# --------------------------------------------------------------------------------------
# geometric-suite corridor
# --------------------------------------------------------------------------------------
def corridor_map(half_width: float, length: float = 20.0, wall_thickness: float = WALL_THICKNESS,
                 resolution: float = 0.1, margin: float = 0.2) -> OccupancyMap:
    """A straight corridor along +x centred on the origin (category COR).

    Wall centre lines at ``y = +-half_width`` from ``x = -length/2`` to
    ``+length/2``, ``wall_thickness`` thick.  The grid covers exactly the corridor
    length and the walls plus ``margin``; its origin is chosen so that the wall
    faces fall on cell edges whenever ``half_width``, ``wall_thickness / 2`` and
    ``margin`` are multiples of ``resolution`` (true for the suite's 0.1 m grid).
    """
    for name, val in (("half_width", half_width), ("length", length), ("wall_thickness", wall_thickness),
                      ("resolution", resolution)):
        check_number(val, f"corridor_map: {name}")
    if wall_thickness >= 2 * half_width:
        raise ValueError(f"corridor_map: wall_thickness {wall_thickness} leaves no free width at half_width "
                         f"{half_width}")
    outer = half_width + wall_thickness / 2 + margin
    n_rows = int(round(2 * outer / resolution))
    n_cols = int(round(length / resolution))
    origin = (-length / 2, -outer)
    grid = np.zeros((n_rows, n_cols), dtype=bool)
    for side in (-1.0, 1.0):
        y = side * half_width
        draw_segment(grid, (-length / 2, y), (length / 2, y), wall_thickness, resolution, origin)
    return OccupancyMap(grid=grid, resolution=resolution, origin=origin)


def grid_from_rectangles(rectangles: Sequence[Sequence[float]], shape: tuple[int, int], resolution: float,
                         origin) -> np.ndarray:
    """A boolean grid with every cell whose centre lies in one of the boxes ``(x0, y0, x1, y1)`` occupied."""
    grid = np.zeros(shape, dtype=bool)
    for k, rect in enumerate(rectangles):
        if len(rect) != 4:
            raise ValueError(f"rectangles[{k}] must be [x0, y0, x1, y1], got {list(rect)!r}")
        x0, y0, x1, y1 = (float(v) for v in rect)
        if not (x1 > x0 and y1 > y0):
            raise ValueError(f"rectangles[{k}] = {list(rect)!r} needs x1 > x0 and y1 > y0")
        draw_rectangle(grid, ((x0 + x1) / 2, (y0 + y1) / 2), (x1 - x0, y1 - y0), 0.0, resolution, origin)
    return grid

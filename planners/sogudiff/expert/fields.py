"""Maps and fields of the SoGuDiff expert: the ego-frame occupancy crop and its clearance (:class:`EgoMap`)
and the geodesic distance-to-goal field (:class:`GoalField`, fast marching around the static map and the
pedestrians' space-time footprints), both sampled bilinearly between cell centres.  The frame conventions
are those of :mod:`planners.sogudiff.expert.cost`."""

from __future__ import annotations

import math
from typing import Optional

import numpy as np
from numba import njit

from planners.sogudiff.conditioning import MAP_CELLS, MAP_RES
from planners.sogudiff.expert.constants import MAP_CLEARANCE, PED_BLOCK_RADIUS, T_LOOK, V_MAX


def check_peds(peds) -> np.ndarray:
    if peds is None:
        return np.zeros((0, 4))
    arr = np.asarray(peds, dtype=np.float64)
    if arr.size == 0:
        return np.zeros((0, 4))
    if arr.ndim != 2 or arr.shape[1] != 4:
        raise ValueError(f"peds: expected shape [M, 4] (x, y, vx, vy), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError("peds: contains a non-finite value; drop padded rows instead of filling them with NaN")
    return np.ascontiguousarray(arr)


def cell_centres(n: int = MAP_CELLS, res: float = MAP_RES) -> tuple[np.ndarray, np.ndarray]:
    """Ego-frame centres of the crop cells: X[row, col] = (col - n/2 + 0.5) res, Y[row, col] = (row - n/2 + 0.5) res."""
    c = (np.arange(n) - n / 2 + 0.5) * res
    X, Y = np.meshgrid(c, c)
    return X, Y


@njit(cache=True, fastmath=True)
def _bilinear_kernel(grid, xs, ys, res, out):
    """Bilinear lookup of a cell-centre field; +inf neighbours are left out and the weights renormalised.

    Out-of-grid points are clamped to the border cells.  All four neighbours
    infinite (or carrying zero weight) gives +inf.
    """
    n_r, n_c = grid.shape[0], grid.shape[1]
    half_r = n_r / 2.0
    half_c = n_c / 2.0
    for k in range(xs.shape[0]):
        fx = xs[k] / res + half_c - 0.5
        fy = ys[k] / res + half_r - 0.5
        fx = min(max(fx, 0.0), n_c - 1.0)
        fy = min(max(fy, 0.0), n_r - 1.0)
        c0 = min(int(math.floor(fx)), n_c - 2) if n_c > 1 else 0
        r0 = min(int(math.floor(fy)), n_r - 2) if n_r > 1 else 0
        wx = fx - c0
        wy = fy - r0
        s = 0.0
        wsum = 0.0
        for dr in range(2):
            for dc in range(2):
                w = (wy if dr else 1.0 - wy) * (wx if dc else 1.0 - wx)
                val = grid[min(r0 + dr, n_r - 1), min(c0 + dc, n_c - 1)]
                if w > 0.0 and val < 1e300:
                    s += w * val
                    wsum += w
        out[k] = s / wsum if wsum > 1e-12 else np.inf


def bilinear(grid: np.ndarray, xy: np.ndarray, res: float = MAP_RES) -> np.ndarray:
    """Sample a cell-centre field at ego-frame points ``xy [..., 2]`` (see :func:`_bilinear_kernel`)."""
    pts = np.asarray(xy, dtype=np.float64)
    shape = pts.shape[:-1]
    flat = pts.reshape(-1, 2)
    out = np.empty(flat.shape[0])
    g = np.where(np.isfinite(grid), grid, 1e308).astype(np.float64)
    _bilinear_kernel(np.ascontiguousarray(g), np.ascontiguousarray(flat[:, 0]), np.ascontiguousarray(flat[:, 1]),
                     float(res), out)
    return out.reshape(shape)


def _fmm(blocked: np.ndarray, X: np.ndarray, Y: np.ndarray, src: np.ndarray, res: float) -> np.ndarray:
    """Geodesic distance [m] from the point ``src`` over the unblocked cells (scikit-fmm, dx = res).

    The zero level set is a circle of radius r0 = 0.75 res around src (so it always
    encloses src's own cell centre, which is forced free); the result is
    ``fmm_distance + r0`` (Euclidean inside the circle), +inf where unreachable.
    """
    import skfmm

    r0 = 0.75 * res
    phi = np.hypot(X - src[0], Y - src[1]) - r0
    mask = blocked.copy()
    mask[phi < 0] = False
    if not np.any(phi < 0):  # src outside the grid: nothing to start from
        return np.full(blocked.shape, np.inf)
    try:
        d = skfmm.distance(np.ma.MaskedArray(phi, mask), dx=res)
    except ValueError:  # no zero level set: every cell around the source circle is blocked (walled in)
        out = np.full(blocked.shape, np.inf)
        inside = phi < 0
        out[inside] = np.hypot(X - src[0], Y - src[1])[inside]
        return out
    out = np.ma.filled(d.astype(np.float64), np.inf) + r0
    out[np.ma.getmaskarray(d)] = np.inf
    return out


class EgoMap:
    """An ego-frame 50 x 50 occupancy crop (0.2 m cells; convention in the module docstring) and its clearance field.

    ``clearance[row, col]`` is the Euclidean distance transform of the free cells
    times the resolution: the distance from a cell centre to the nearest occupied
    cell centre (0 on occupied cells, +inf when nothing is occupied).
    ``blocked = clearance < 0.25``.
    """

    def __init__(self, occupancy, res: float = MAP_RES):
        occ = np.asarray(occupancy)
        if occ.ndim != 2 or occ.shape[0] < 2 or occ.shape[1] < 2:
            raise ValueError(f"occupancy: expected a 2-d grid [50, 50], got shape {occ.shape}")
        occ = occ.astype(np.float64)
        if not np.all(np.isfinite(occ)):
            raise ValueError("occupancy: contains a non-finite value")
        self.occupied = occ > 0.5
        self.res = float(res)
        if self.occupied.any():
            from scipy.ndimage import distance_transform_edt

            self.clearance = distance_transform_edt(~self.occupied) * self.res
        else:
            self.clearance = np.full(self.occupied.shape, np.inf)
        self.blocked = self.clearance < MAP_CLEARANCE
        self.X, self.Y = cell_centres(self.occupied.shape[0], self.res)
        if self.occupied.shape[0] != self.occupied.shape[1]:
            c = (np.arange(self.occupied.shape[1]) - self.occupied.shape[1] / 2 + 0.5) * self.res
            r = (np.arange(self.occupied.shape[0]) - self.occupied.shape[0] / 2 + 0.5) * self.res
            self.X, self.Y = np.meshgrid(c, r)

    @classmethod
    def coerce(cls, occupancy) -> Optional["EgoMap"]:
        """None -> None, an EgoMap or GoalField -> its EgoMap, an array -> a new EgoMap."""
        if occupancy is None:
            return None
        if isinstance(occupancy, EgoMap):
            return occupancy
        if isinstance(occupancy, GoalField):
            return occupancy.ego_map
        return cls(occupancy)

    def clearance_at(self, xy) -> np.ndarray:
        """Bilinear clearance [m] at ego-frame points ``xy [..., 2]``."""
        if not np.isfinite(self.clearance).any():
            return np.full(np.asarray(xy).shape[:-1], np.inf)
        return bilinear(self.clearance, xy, self.res)

    def geodesic_from(self, src, extra_blocked: Optional[np.ndarray] = None) -> np.ndarray:
        """Geodesic distance field [m] from the point ``src`` (FMM on the unblocked cells)."""
        blocked = self.blocked if extra_blocked is None else (self.blocked | extra_blocked)
        return _fmm(blocked, self.X, self.Y, np.asarray(src, dtype=np.float64), self.res)

    def contains(self, point) -> bool:
        half_x = self.occupied.shape[1] * self.res / 2
        half_y = self.occupied.shape[0] * self.res / 2
        return bool(-half_x <= point[0] < half_x and -half_y <= point[1] < half_y)


class GoalField:
    """Distance-to-goal field delta(p) for J_goal.

    Without a map: Euclidean distance to the goal.  With a map (ego crop):

    1. the human-free geodesic from the robot (origin) gives the earliest arrival
       time ``T(c) = geo_robot(c) / V_MAX`` of each cell;
    2. a goal outside the +-5 m crop is replaced by the reachable border cell
       minimising ``geo_robot(cell) + |cell - goal|`` (the subgoal; ``goal`` keeps the
       original); a goal inside the crop on a blocked or unreachable cell is moved
       to the reachable free cell nearest to it (an addition of ours);
    3. pedestrian space-time footprint: a cell with ``T(c) <= T_LOOK`` is blocked
       when some pedestrian, at constant velocity, is within 0.5 m of its centre
       at time T(c);
    4. delta = FMM geodesic to the subgoal (dx = 0.2) over cells that are neither
       map-blocked (clearance < 0.25 m) nor footprint-blocked; if the footprint
       disconnects the robot from the subgoal, the human-free field is used
       (``used_ped_blockers`` tells which);
    5. lookup is bilinear between cell centres (+inf where unreachable).
    """

    def __init__(self, goal, occupancy=None, peds=None, *, use_ped_blockers: bool = True):
        g = np.asarray(goal, dtype=np.float64).reshape(-1)
        if g.shape != (2,) or not np.all(np.isfinite(g)):
            raise ValueError(f"goal: expected 2 finite values (ego frame), got {np.asarray(goal).tolist()!r}")
        self.goal = g
        self.subgoal = g.copy()
        self.ego_map = EgoMap.coerce(occupancy)
        self.used_ped_blockers = False
        self.field = None
        if self.ego_map is None:
            return
        em = self.ego_map
        origin = np.zeros(2)
        geo_robot = em.geodesic_from(origin)
        reach = np.isfinite(geo_robot) & ~em.blocked
        if not em.contains(g):
            border = np.zeros_like(reach)
            border[0, :] = border[-1, :] = border[:, 0] = border[:, -1] = True
            cand = border & reach
            if cand.any():
                score = np.where(cand, geo_robot + np.hypot(em.X - g[0], em.Y - g[1]), np.inf)
                r, c = np.unravel_index(np.argmin(score), score.shape)
                self.subgoal = np.array([em.X[r, c], em.Y[r, c]])
        else:
            row = int(math.floor(g[1] / em.res + em.occupied.shape[0] / 2))
            col = int(math.floor(g[0] / em.res + em.occupied.shape[1] / 2))
            if not reach[row, col] and reach.any():
                dist = np.where(reach, np.hypot(em.X - g[0], em.Y - g[1]), np.inf)
                r, c = np.unravel_index(np.argmin(dist), dist.shape)
                self.subgoal = np.array([em.X[r, c], em.Y[r, c]])
        field_free = em.geodesic_from(self.subgoal)
        self.field = field_free
        peds = check_peds(peds)
        if use_ped_blockers and peds.shape[0]:
            t_arr = geo_robot / V_MAX
            near = np.isfinite(t_arr) & (t_arr <= T_LOOK)
            if near.any():
                rr, cc = np.nonzero(near)
                tt = t_arr[rr, cc][:, None]
                px = peds[None, :, 0] + peds[None, :, 2] * tt
                py = peds[None, :, 1] + peds[None, :, 3] * tt
                hit = (np.hypot(px - em.X[rr, cc][:, None], py - em.Y[rr, cc][:, None]) < PED_BLOCK_RADIUS).any(1)
                if hit.any():
                    extra = np.zeros_like(em.blocked)
                    extra[rr[hit], cc[hit]] = True
                    field_ped = em.geodesic_from(self.subgoal, extra_blocked=extra)
                    if np.isfinite(bilinear(field_ped, origin[None], em.res)[0]):
                        self.field = field_ped
                        self.used_ped_blockers = True

    @property
    def has_map(self) -> bool:
        return self.ego_map is not None

    def distance(self, xy) -> np.ndarray:
        """delta at ego-frame points ``xy [..., 2]`` (metres; +inf where unreachable)."""
        pts = np.asarray(xy, dtype=np.float64)
        if self.field is None:
            return np.hypot(pts[..., 0] - self.goal[0], pts[..., 1] - self.goal[1])
        return bilinear(self.field, pts, self.ego_map.res)

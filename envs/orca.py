"""ORCA (optimal reciprocal collision avoidance): the RVO2 algorithm for all agents at once.

This is a from-scratch implementation of ``Agent::computeNewVelocity`` of the RVO2
library (van den Berg, Guy, Lin, Manocha, "Reciprocal n-body collision avoidance",
2011), compiled with numba.  For each
*active* agent ``a`` (position ``p_a``, velocity ``v_a``, radius ``r_a`` = physical
radius + ``radius_margin``, maximum speed ``vmax_a``, preferred velocity ``v_pref_a``):

1. **Obstacle neighbours.** Every polygon edge (vertex ``i`` to its successor) that
   the agent sees from its outer side (the agent lies strictly to the right of the
   directed edge, i.e. outside a counter-clockwise polygon) and whose distance is
   below ``time_horizon_obst * vmax_a + r_a``, sorted by distance.  (RVO2 finds them
   with an obstacle k-d tree that may split edges; we test every edge, which is the
   same set without the splits.)
2. **Obstacle ORCA lines** (horizon ``tau_o = time_horizon_obst``), nearest edge
   first: an edge whose truncated velocity obstacle is already covered by earlier
   obstacle lines is skipped; a colliding agent gets a line through the origin
   pushing it away from the vertex or edge; otherwise the legs from the two
   vertices are built (both from one vertex when the edge is seen obliquely;
   a non-convex vertex's leg runs along the edge; a leg that would point into the
   neighbouring edge is replaced by that edge's direction and marked *foreign*),
   and the current velocity is projected on the nearest of the left / right
   cut-off circle, the cut-off segment, or a non-foreign leg.  These lines are hard.
3. **Agent neighbours.** The ``max_neighbors`` nearest other agents (active or not)
   with squared centre distance below ``neighbor_dist**2``, nearest first.
4. **Agent ORCA lines** (horizon ``tau = time_horizon``), one per neighbour, see
   :func:`agent_orca_line`; when the two discs already overlap, the cut-off circle
   of horizon ``dt`` is used instead.
5. **linearProgram2**: the velocity closest to ``v_pref_a`` inside the disc of
   radius ``vmax_a`` and on the permitted (left) side of every line, by
   incremental 1-D programs (**linearProgram1**) along each violated line.
6. **linearProgram3** when step 5 is infeasible: starting at the first failing
   line, minimise the largest penetration of the agent lines while keeping the
   obstacle lines hard (each violated line becomes the objective of a 2-D program
   in direction-optimisation mode over the bisectors with the earlier agent lines).

The new velocity is holonomic with no acceleration limit (RVO2 ``Agent::update``).

**CrowdNav equivalence.** CrowdNav (and the paper's environment)
builds a fresh RVO2 simulator per pedestrian and step, in which the other
pedestrians get preferred velocity 0.  An agent's new velocity depends only on its
own preferred velocity and on the *current* positions and velocities of the
others - never on their preferred velocities - so computing every agent in one call
with each agent's own preferred velocity gives exactly the per-pedestrian result.
(The per-pedestrian simulators of CrowdNav give the other agents max speed 1; that
too only affects the others' own solutions, which are discarded.)

Numerics: double precision (RVO2 uses float), ``RVO_EPSILON = 1e-5`` as in RVO2.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Optional, Sequence

import numpy as np
from numba import njit

from envs.types import OccupancyMap
from envs.validation import check_fields

#: RVO2's epsilon for parallel lines and the "already covered" test.
RVO_EPSILON = 1e-5


@dataclass(frozen=True)
class OrcaParams:
    """RVO2 parameters of the paper's pedestrians.

    ``radius_margin`` is added to every physical radius inside :func:`orca_velocities`
    (CrowdNav adds ``r + 0.01`` for every agent, so the combined radius of a pair is
    ``r_a + r_b + 0.02``).
    """

    neighbor_dist: float = 10.0
    max_neighbors: int = 10
    time_horizon: float = 2.0
    time_horizon_obst: float = 0.5
    radius_margin: float = 0.01

    def __post_init__(self):
        check_fields(self, ("neighbor_dist", "time_horizon", "time_horizon_obst"))
        if not (isinstance(self.radius_margin, (int, float)) and math.isfinite(self.radius_margin)
                and self.radius_margin >= 0):
            raise ValueError(f"OrcaParams.radius_margin must be a finite number >= 0, got {self.radius_margin!r}")
        mn = self.max_neighbors
        if isinstance(mn, bool) or not isinstance(mn, (int, np.integer)) or mn < 0:
            raise ValueError(f"OrcaParams.max_neighbors must be an integer >= 0, got {mn!r}")


# ---------------------------------------------------------------------------------------------
# Obstacles
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Obstacles:
    """Polygon obstacles packed into flat arrays for the numba kernel (RVO2 ``Obstacle`` list).

    Vertex ``i`` of the flat list starts the edge ``vertices[i] -> vertices[next[i]]``;
    ``prev[i]`` is the vertex before it, ``unit_dir[i]`` the unit edge direction and
    ``is_convex[i]`` whether the polygon is convex at vertex ``i`` (RVO2:
    ``leftOf(prev, i, next) >= 0``; both vertices of a two-vertex segment are convex).
    Polygons are counter-clockwise (interior on the left of every edge).  Arrays are
    read-only.
    """

    vertices: np.ndarray  # (M, 2) float64
    next: np.ndarray  # (M,) int64
    prev: np.ndarray  # (M,) int64
    unit_dir: np.ndarray  # (M, 2) float64
    is_convex: np.ndarray  # (M,) bool

    @classmethod
    def from_polygons(cls, polygons: Sequence[np.ndarray]) -> "Obstacles":
        """Pack polygons, each ``[K, 2]`` (K >= 2) counter-clockwise and implicitly closed.

        A two-vertex polygon is a line segment (seen from both sides, as in RVO2).
        Raises ``ValueError`` for non-finite vertices, K < 2, zero-length edges or a
        clockwise / zero-area polygon.
        """
        verts, nxt, prv, convex = [], [], [], []
        offset = 0
        for k, poly in enumerate(polygons):
            p = np.asarray(poly, dtype=np.float64)
            if p.ndim != 2 or p.shape[1] != 2 or p.shape[0] < 2:
                raise ValueError(f"polygons[{k}] must have shape [K, 2] with K >= 2, got {p.shape}")
            if not np.all(np.isfinite(p)):
                raise ValueError(f"polygons[{k}] has non-finite vertices")
            K = p.shape[0]
            edges = np.roll(p, -1, axis=0) - p
            if np.any(np.hypot(edges[:, 0], edges[:, 1]) <= 1e-12):
                raise ValueError(f"polygons[{k}] has a zero-length edge (repeated consecutive vertex)")
            if K >= 3:
                area2 = float(np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1]))
                if area2 <= 0.0:
                    raise ValueError(f"polygons[{k}] must be counter-clockwise with positive area "
                                     f"(signed area {0.5 * area2:.6g})")
            for i in range(K):
                verts.append(p[i])
                nxt.append(offset + (i + 1) % K)
                prv.append(offset + (i - 1) % K)
                if K == 2:
                    convex.append(True)
                else:
                    a, b, c = p[(i - 1) % K], p[i], p[(i + 1) % K]
                    convex.append(_left_of(a, b, c) >= 0.0)
            offset += K
        if not verts:
            return cls.empty()
        vertices = np.asarray(verts, dtype=np.float64).reshape(-1, 2)
        nxt_a = np.asarray(nxt, dtype=np.int64)
        d = vertices[nxt_a] - vertices
        unit = d / np.hypot(d[:, 0], d[:, 1])[:, None]
        return cls._frozen(vertices, nxt_a, np.asarray(prv, dtype=np.int64), unit, np.asarray(convex, dtype=bool))

    @classmethod
    def from_occupancy(cls, occ: OccupancyMap) -> "Obstacles":
        """One counter-clockwise rectangle per ``occ.to_rectangles()`` box (the map's merged occupied cells)."""
        if not isinstance(occ, OccupancyMap):
            raise ValueError(f"occ must be an OccupancyMap, got {type(occ).__name__}")
        polys = [np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]]) for (x0, y0, x1, y1) in occ.to_rectangles()]
        return cls.from_polygons(polys)

    @classmethod
    def empty(cls) -> "Obstacles":
        return cls._frozen(np.zeros((0, 2)), np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros((0, 2)),
                           np.zeros(0, bool))

    @classmethod
    def _frozen(cls, vertices, nxt, prv, unit, convex) -> "Obstacles":
        arrays = [np.ascontiguousarray(a) for a in (vertices, nxt, prv, unit, convex)]
        for a in arrays:
            a.setflags(write=False)
        return cls(*arrays)

    @property
    def num_vertices(self) -> int:
        return int(self.vertices.shape[0])

    def polygons(self) -> list[np.ndarray]:
        """The packed polygons back as a list of ``[K, 2]`` arrays (for plotting and tests)."""
        out, seen = [], np.zeros(self.num_vertices, dtype=bool)
        for start in range(self.num_vertices):
            if seen[start]:
                continue
            ring, i = [], start
            while not seen[i]:
                seen[i] = True
                ring.append(self.vertices[i])
                i = int(self.next[i])
            out.append(np.asarray(ring))
        return out


def _left_of(a, b, c) -> float:
    """RVO2 ``leftOf``: > 0 when c is to the left of the directed line a -> b."""
    return float((a[0] - c[0]) * (b[1] - a[1]) - (a[1] - c[1]) * (b[0] - a[0]))


# ---------------------------------------------------------------------------------------------
# Single agent line: numpy reference
# ---------------------------------------------------------------------------------------------


def agent_orca_line(rel_position, rel_velocity, own_velocity, combined_radius: float, time_horizon: float,
                    dt: float) -> tuple[np.ndarray, np.ndarray]:
    """The ORCA half-plane that agent A gets from neighbour B (RVO2 ``Agent.cpp``), in numpy.

    Inputs: ``p = rel_position = p_B - p_A``, ``v = rel_velocity = v_A - v_B``,
    ``own_velocity = v_A``, ``R = combined_radius`` (r_A + r_B, margins included),
    ``tau = time_horizon`` and the simulation step ``dt``.  With ``det(a, b) =
    a_x b_y - a_y b_x``:

    * **No overlap** (``|p|^2 > R^2``): ``w = v - p / tau``.

      - *Cut-off circle* if ``w . p < 0`` and ``(w . p)^2 > R^2 |w|^2``: with
        ``w_hat = w / |w|``, ``direction = (w_hat_y, -w_hat_x)`` and
        ``u = (R / tau - |w|) w_hat``.
      - *Legs* otherwise, with ``leg = sqrt(|p|^2 - R^2)``: if ``det(p, w) > 0``
        (left leg) ``direction = (p_x leg - p_y R, p_x R + p_y leg) / |p|^2``,
        else (right leg) ``direction = -(p_x leg + p_y R, -p_x R + p_y leg) / |p|^2``;
        then ``u = (v . direction) direction - v``.

    * **Overlap** (``|p|^2 <= R^2``): the cut-off circle of horizon ``dt``:
      ``w = v - p / dt``, ``direction = (w_hat_y, -w_hat_x)``, ``u = (R / dt - |w|) w_hat``.

    ``u`` is the smallest change of the relative velocity that leaves the truncated
    velocity obstacle; A takes half of it (the *reciprocal* share):
    ``point = v_A + 0.5 u``.  The permitted half-plane is to the left of
    ``direction`` through ``point``: ``{x : det(direction, x - point) >= 0}``
    (linearProgram2 calls a velocity ``x`` infeasible when ``det(direction, point - x) > 0``).

    Degenerate ``w = 0`` in the overlap case (not handled by RVO2) uses
    ``w_hat = -p / |p|`` (or (1, 0) when the centres coincide).

    Returns ``(point, direction)``, both ``(2,)`` arrays; ``direction`` has unit length.
    """
    p = np.asarray(rel_position, dtype=np.float64).reshape(2)
    v = np.asarray(rel_velocity, dtype=np.float64).reshape(2)
    va = np.asarray(own_velocity, dtype=np.float64).reshape(2)
    R = float(combined_radius)
    dist_sq = float(p @ p)
    if dist_sq > R * R:
        w = v - p / time_horizon
        w_len_sq = float(w @ w)
        dot1 = float(w @ p)
        if dot1 < 0.0 and dot1 * dot1 > R * R * w_len_sq:
            w_len = math.sqrt(w_len_sq)
            unit_w = w / w_len
            direction = np.array([unit_w[1], -unit_w[0]])
            u = (R / time_horizon - w_len) * unit_w
        else:
            leg = math.sqrt(dist_sq - R * R)
            if p[0] * w[1] - p[1] * w[0] > 0.0:
                direction = np.array([p[0] * leg - p[1] * R, p[0] * R + p[1] * leg]) / dist_sq
            else:
                direction = -np.array([p[0] * leg + p[1] * R, -p[0] * R + p[1] * leg]) / dist_sq
            u = float(v @ direction) * direction - v
    else:
        w = v - p / dt
        w_len = math.sqrt(float(w @ w))
        if w_len > 1e-12:
            unit_w = w / w_len
        elif dist_sq > 0.0:
            unit_w = -p / math.sqrt(dist_sq)
        else:
            unit_w = np.array([1.0, 0.0])
        direction = np.array([unit_w[1], -unit_w[0]])
        u = (R / dt - w_len) * unit_w
    return va + 0.5 * u, direction


# ---------------------------------------------------------------------------------------------
# numba kernel
# ---------------------------------------------------------------------------------------------


@njit(cache=True)
def _lp1(lp, ld, line_no, radius, opt_x, opt_y, direction_opt, res_x, res_y):
    """linearProgram1: optimum on line ``line_no`` within the speed disc and lines < line_no.

    Returns (ok, x, y); on failure the input result is returned unchanged.
    """
    px, py = lp[line_no, 0], lp[line_no, 1]
    dx, dy = ld[line_no, 0], ld[line_no, 1]
    dot = px * dx + py * dy
    disc = dot * dot + radius * radius - (px * px + py * py)
    if disc < 0.0:
        return False, res_x, res_y
    sq = math.sqrt(disc)
    t_left = -dot - sq
    t_right = -dot + sq
    for i in range(line_no):
        denom = dx * ld[i, 1] - dy * ld[i, 0]  # det(d_line, d_i)
        numer = ld[i, 0] * (py - lp[i, 1]) - ld[i, 1] * (px - lp[i, 0])  # det(d_i, p_line - p_i)
        if abs(denom) <= RVO_EPSILON:
            if numer < 0.0:
                return False, res_x, res_y
            continue
        t = numer / denom
        if denom >= 0.0:
            if t < t_right:
                t_right = t
        else:
            if t > t_left:
                t_left = t
        if t_left > t_right:
            return False, res_x, res_y
    if direction_opt:
        if opt_x * dx + opt_y * dy > 0.0:
            t = t_right
        else:
            t = t_left
    else:
        t = dx * (opt_x - px) + dy * (opt_y - py)
        if t < t_left:
            t = t_left
        elif t > t_right:
            t = t_right
    return True, px + t * dx, py + t * dy


@njit(cache=True)
def _lp2(lp, ld, n, radius, opt_x, opt_y, direction_opt):
    """linearProgram2: returns (index of the first infeasible line or n, x, y)."""
    if direction_opt:
        rx, ry = opt_x * radius, opt_y * radius
    else:
        nsq = opt_x * opt_x + opt_y * opt_y
        if nsq > radius * radius:
            s = radius / math.sqrt(nsq)
            rx, ry = opt_x * s, opt_y * s
        else:
            rx, ry = opt_x, opt_y
    for i in range(n):
        if ld[i, 0] * (lp[i, 1] - ry) - ld[i, 1] * (lp[i, 0] - rx) > 0.0:
            ok, nx, ny = _lp1(lp, ld, i, radius, opt_x, opt_y, direction_opt, rx, ry)
            if not ok:
                return i, rx, ry
            rx, ry = nx, ny
    return n, rx, ry


@njit(cache=True)
def _lp3(lp, ld, n, num_obst, begin, radius, rx, ry, pp, pd):
    """linearProgram3: minimise the largest violation of agent lines, obstacle lines hard."""
    distance = 0.0
    for i in range(begin, n):
        dix, diy = ld[i, 0], ld[i, 1]
        if dix * (lp[i, 1] - ry) - diy * (lp[i, 0] - rx) > distance:
            for k in range(num_obst):
                pp[k, 0], pp[k, 1] = lp[k, 0], lp[k, 1]
                pd[k, 0], pd[k, 1] = ld[k, 0], ld[k, 1]
            m = num_obst
            for j in range(num_obst, i):
                djx, djy = ld[j, 0], ld[j, 1]
                det_ij = dix * djy - diy * djx
                if abs(det_ij) <= RVO_EPSILON:
                    if dix * djx + diy * djy > 0.0:
                        continue  # same direction: line j is implied
                    qx = 0.5 * (lp[i, 0] + lp[j, 0])
                    qy = 0.5 * (lp[i, 1] + lp[j, 1])
                else:
                    # point on line i where it meets line j
                    t = (djx * (lp[i, 1] - lp[j, 1]) - djy * (lp[i, 0] - lp[j, 0])) / det_ij
                    qx = lp[i, 0] + t * dix
                    qy = lp[i, 1] + t * diy
                ex, ey = djx - dix, djy - diy
                en = math.sqrt(ex * ex + ey * ey)
                pp[m, 0], pp[m, 1] = qx, qy
                pd[m, 0], pd[m, 1] = ex / en, ey / en
                m += 1
            fail, nx, ny = _lp2(pp, pd, m, radius, -diy, dix, True)
            if fail >= m:
                rx, ry = nx, ny
            # else: floating-point failure; keep the previous result (RVO2 does the same)
            distance = dix * (lp[i, 1] - ry) - diy * (lp[i, 0] - rx)
    return rx, ry


@njit(cache=True)
def obstacle_lines(px, py, vx, vy, r, vmax, tau_obst, ov, onext, oprev, odir, oconvex, ob_idx, ob_d, lp, ld):
    """Obstacle neighbours and their ORCA lines (RVO2 computeObstacleNeighbors + first half of
    computeNewVelocity).  Returns the number of lines written to lp/ld."""
    m = ov.shape[0]
    range_sq = (tau_obst * vmax + r) ** 2
    n_ob = 0
    for j in range(m):
        k = onext[j]
        ax, ay = ov[j, 0], ov[j, 1]
        bx, by = ov[k, 0], ov[k, 1]
        left = (ax - px) * (by - ay) - (ay - py) * (bx - ax)
        if left >= 0.0:
            continue  # agent on the inner side (or on the line): edge not visible
        ex, ey = bx - ax, by - ay
        s = ((px - ax) * ex + (py - ay) * ey) / (ex * ex + ey * ey)
        if s < 0.0:
            d = (px - ax) ** 2 + (py - ay) ** 2
        elif s > 1.0:
            d = (px - bx) ** 2 + (py - by) ** 2
        else:
            d = (px - ax - s * ex) ** 2 + (py - ay - s * ey) ** 2
        if d < range_sq:
            q = n_ob
            while q > 0 and d < ob_d[q - 1]:
                ob_d[q] = ob_d[q - 1]
                ob_idx[q] = ob_idx[q - 1]
                q -= 1
            ob_d[q] = d
            ob_idx[q] = j
            n_ob += 1

    inv_t = 1.0 / tau_obst
    r_sq = r * r
    nl = 0
    for q in range(n_ob):
        o1 = ob_idx[q]
        o2 = onext[o1]
        rp1x, rp1y = ov[o1, 0] - px, ov[o1, 1] - py
        rp2x, rp2y = ov[o2, 0] - px, ov[o2, 1] - py

        covered = False
        for j in range(nl):
            a1 = (inv_t * rp1x - lp[j, 0]) * ld[j, 1] - (inv_t * rp1y - lp[j, 1]) * ld[j, 0]
            a2 = (inv_t * rp2x - lp[j, 0]) * ld[j, 1] - (inv_t * rp2y - lp[j, 1]) * ld[j, 0]
            if a1 - inv_t * r >= -RVO_EPSILON and a2 - inv_t * r >= -RVO_EPSILON:
                covered = True
                break
        if covered:
            continue

        dist_sq1 = rp1x * rp1x + rp1y * rp1y
        dist_sq2 = rp2x * rp2x + rp2y * rp2y
        obx, oby = ov[o2, 0] - ov[o1, 0], ov[o2, 1] - ov[o1, 1]
        s = (-rp1x * obx - rp1y * oby) / (obx * obx + oby * oby)
        dist_sq_line = (-rp1x - s * obx) ** 2 + (-rp1y - s * oby) ** 2

        if s < 0.0 and dist_sq1 <= r_sq:
            # colliding with the left vertex; ignored if non-convex
            if oconvex[o1]:
                nrm = math.sqrt(dist_sq1)
                lp[nl, 0], lp[nl, 1] = 0.0, 0.0
                if nrm > 0.0:
                    ld[nl, 0], ld[nl, 1] = -rp1y / nrm, rp1x / nrm
                else:
                    ld[nl, 0], ld[nl, 1] = -odir[o1, 0], -odir[o1, 1]
                nl += 1
            continue
        elif s > 1.0 and dist_sq2 <= r_sq:
            # colliding with the right vertex; ignored if non-convex or handled by the next edge
            if oconvex[o2] and rp2x * odir[o2, 1] - rp2y * odir[o2, 0] >= 0.0:
                nrm = math.sqrt(dist_sq2)
                lp[nl, 0], lp[nl, 1] = 0.0, 0.0
                if nrm > 0.0:
                    ld[nl, 0], ld[nl, 1] = -rp2y / nrm, rp2x / nrm
                else:
                    ld[nl, 0], ld[nl, 1] = -odir[o1, 0], -odir[o1, 1]
                nl += 1
            continue
        elif s >= 0.0 and s < 1.0 and dist_sq_line <= r_sq:
            # colliding with the edge
            lp[nl, 0], lp[nl, 1] = 0.0, 0.0
            ld[nl, 0], ld[nl, 1] = -odir[o1, 0], -odir[o1, 1]
            nl += 1
            continue

        # no collision: legs
        if s < 0.0 and dist_sq_line <= r_sq:
            # seen obliquely: both legs from the left vertex
            if not oconvex[o1]:
                continue
            o2 = o1
            leg1 = math.sqrt(dist_sq1 - r_sq)
            llx = (rp1x * leg1 - rp1y * r) / dist_sq1
            lly = (rp1x * r + rp1y * leg1) / dist_sq1
            rlx = (rp1x * leg1 + rp1y * r) / dist_sq1
            rly = (-rp1x * r + rp1y * leg1) / dist_sq1
        elif s > 1.0 and dist_sq_line <= r_sq:
            # seen obliquely: both legs from the right vertex
            if not oconvex[o2]:
                continue
            o1 = o2
            leg2 = math.sqrt(dist_sq2 - r_sq)
            llx = (rp2x * leg2 - rp2y * r) / dist_sq2
            lly = (rp2x * r + rp2y * leg2) / dist_sq2
            rlx = (rp2x * leg2 + rp2y * r) / dist_sq2
            rly = (-rp2x * r + rp2y * leg2) / dist_sq2
        else:
            if oconvex[o1]:
                leg1 = math.sqrt(dist_sq1 - r_sq)
                llx = (rp1x * leg1 - rp1y * r) / dist_sq1
                lly = (rp1x * r + rp1y * leg1) / dist_sq1
            else:
                llx, lly = -odir[o1, 0], -odir[o1, 1]
            if oconvex[o2]:
                leg2 = math.sqrt(dist_sq2 - r_sq)
                rlx = (rp2x * leg2 + rp2y * r) / dist_sq2
                rly = (-rp2x * r + rp2y * leg2) / dist_sq2
            else:
                rlx, rly = odir[o1, 0], odir[o1, 1]

        # a leg that points into the neighbouring edge is replaced by it ("foreign" leg)
        left_nb = oprev[o1]
        left_foreign = False
        right_foreign = False
        if oconvex[o1] and llx * (-odir[left_nb, 1]) - lly * (-odir[left_nb, 0]) >= 0.0:
            llx, lly = -odir[left_nb, 0], -odir[left_nb, 1]
            left_foreign = True
        if oconvex[o2] and rlx * odir[o2, 1] - rly * odir[o2, 0] <= 0.0:
            rlx, rly = odir[o2, 0], odir[o2, 1]
            right_foreign = True

        lcx, lcy = inv_t * (ov[o1, 0] - px), inv_t * (ov[o1, 1] - py)
        rcx, rcy = inv_t * (ov[o2, 0] - px), inv_t * (ov[o2, 1] - py)
        cvx, cvy = rcx - lcx, rcy - lcy
        same = o1 == o2
        if same:
            t = 0.5
        else:
            t = ((vx - lcx) * cvx + (vy - lcy) * cvy) / (cvx * cvx + cvy * cvy)
        t_left = (vx - lcx) * llx + (vy - lcy) * lly
        t_right = (vx - rcx) * rlx + (vy - rcy) * rly

        if (t < 0.0 and t_left < 0.0) or (same and t_left < 0.0 and t_right < 0.0):
            wx, wy = vx - lcx, vy - lcy
            wn = math.sqrt(wx * wx + wy * wy)
            if wn > 0.0:
                ux, uy = wx / wn, wy / wn
            else:
                ux, uy = -lcx, -lcy
                un = math.sqrt(ux * ux + uy * uy)
                ux, uy = ux / un, uy / un
            ld[nl, 0], ld[nl, 1] = uy, -ux
            lp[nl, 0], lp[nl, 1] = lcx + r * inv_t * ux, lcy + r * inv_t * uy
            nl += 1
            continue
        elif t > 1.0 and t_right < 0.0:
            wx, wy = vx - rcx, vy - rcy
            wn = math.sqrt(wx * wx + wy * wy)
            if wn > 0.0:
                ux, uy = wx / wn, wy / wn
            else:
                ux, uy = -rcx, -rcy
                un = math.sqrt(ux * ux + uy * uy)
                ux, uy = ux / un, uy / un
            ld[nl, 0], ld[nl, 1] = uy, -ux
            lp[nl, 0], lp[nl, 1] = rcx + r * inv_t * ux, rcy + r * inv_t * uy
            nl += 1
            continue

        inf = np.inf
        if t < 0.0 or t > 1.0 or same:
            d_cut = inf
        else:
            d_cut = (vx - lcx - t * cvx) ** 2 + (vy - lcy - t * cvy) ** 2
        d_left = inf if t_left < 0.0 else (vx - lcx - t_left * llx) ** 2 + (vy - lcy - t_left * lly) ** 2
        d_right = inf if t_right < 0.0 else (vx - rcx - t_right * rlx) ** 2 + (vy - rcy - t_right * rly) ** 2

        if d_cut <= d_left and d_cut <= d_right:
            dx, dy = -odir[o1, 0], -odir[o1, 1]
            ld[nl, 0], ld[nl, 1] = dx, dy
            lp[nl, 0], lp[nl, 1] = lcx + r * inv_t * (-dy), lcy + r * inv_t * dx
            nl += 1
        elif d_left <= d_right:
            if left_foreign:
                continue
            ld[nl, 0], ld[nl, 1] = llx, lly
            lp[nl, 0], lp[nl, 1] = lcx + r * inv_t * (-lly), lcy + r * inv_t * llx
            nl += 1
        else:
            if right_foreign:
                continue
            dx, dy = -rlx, -rly
            ld[nl, 0], ld[nl, 1] = dx, dy
            lp[nl, 0], lp[nl, 1] = rcx + r * inv_t * (-dy), rcy + r * inv_t * dx
            nl += 1
    return nl


@njit(cache=True)
def _orca_kernel(pos, vel, pref, radius, max_speed, active, dt, neighbor_dist, max_neighbors, tau, tau_obst,
                 ov, onext, oprev, odir, oconvex, out):
    n = pos.shape[0]
    m = ov.shape[0]
    k_max = min(max_neighbors, max(n - 1, 0))
    n_lines = m + k_max
    lp = np.empty((max(n_lines, 1), 2))
    ld = np.empty((max(n_lines, 1), 2))
    pp = np.empty((max(n_lines, 1), 2))
    pd = np.empty((max(n_lines, 1), 2))
    nb_idx = np.empty(max(k_max, 1), np.int64)
    nb_d = np.empty(max(k_max, 1))
    ob_idx = np.empty(max(m, 1), np.int64)
    ob_d = np.empty(max(m, 1))
    inv_tau = 1.0 / tau
    inv_dt = 1.0 / dt
    nb_range_sq0 = neighbor_dist * neighbor_dist

    for a in range(n):
        if not active[a]:
            out[a, 0], out[a, 1] = vel[a, 0], vel[a, 1]
            continue
        px, py = pos[a, 0], pos[a, 1]
        vx, vy = vel[a, 0], vel[a, 1]
        ra = radius[a]
        vmax = max_speed[a]

        nl = 0
        if m > 0:
            nl = obstacle_lines(px, py, vx, vy, ra, vmax, tau_obst, ov, onext, oprev, odir, oconvex,
                                 ob_idx, ob_d, lp, ld)
        num_obst = nl

        # agent neighbours: nearest k_max within neighbor_dist (insertion sort, shrinking range)
        n_nb = 0
        range_sq = nb_range_sq0
        if k_max > 0:
            for b in range(n):
                if b == a:
                    continue
                d = (pos[b, 0] - px) ** 2 + (pos[b, 1] - py) ** 2
                if d < range_sq:
                    if n_nb < k_max:
                        n_nb += 1
                    q = n_nb - 1
                    while q > 0 and d < nb_d[q - 1]:
                        nb_d[q] = nb_d[q - 1]
                        nb_idx[q] = nb_idx[q - 1]
                        q -= 1
                    nb_d[q] = d
                    nb_idx[q] = b
                    if n_nb == k_max:
                        range_sq = nb_d[n_nb - 1]

        for q in range(n_nb):
            b = nb_idx[q]
            rpx, rpy = pos[b, 0] - px, pos[b, 1] - py
            rvx, rvy = vx - vel[b, 0], vy - vel[b, 1]
            dist_sq = rpx * rpx + rpy * rpy
            R = ra + radius[b]
            R_sq = R * R
            if dist_sq > R_sq:
                wx, wy = rvx - inv_tau * rpx, rvy - inv_tau * rpy
                w_len_sq = wx * wx + wy * wy
                dot1 = wx * rpx + wy * rpy
                if dot1 < 0.0 and dot1 * dot1 > R_sq * w_len_sq:
                    w_len = math.sqrt(w_len_sq)
                    ux, uy = wx / w_len, wy / w_len
                    dx, dy = uy, -ux
                    sc = R * inv_tau - w_len
                    cx, cy = sc * ux, sc * uy
                else:
                    leg = math.sqrt(dist_sq - R_sq)
                    if rpx * wy - rpy * wx > 0.0:
                        dx = (rpx * leg - rpy * R) / dist_sq
                        dy = (rpx * R + rpy * leg) / dist_sq
                    else:
                        dx = -(rpx * leg + rpy * R) / dist_sq
                        dy = -(-rpx * R + rpy * leg) / dist_sq
                    dot2 = rvx * dx + rvy * dy
                    cx, cy = dot2 * dx - rvx, dot2 * dy - rvy
            else:
                wx, wy = rvx - inv_dt * rpx, rvy - inv_dt * rpy
                w_len = math.sqrt(wx * wx + wy * wy)
                if w_len > 1e-12:
                    ux, uy = wx / w_len, wy / w_len
                elif dist_sq > 0.0:
                    dn = math.sqrt(dist_sq)
                    ux, uy = -rpx / dn, -rpy / dn
                else:
                    ux, uy = 1.0, 0.0
                dx, dy = uy, -ux
                sc = R * inv_dt - w_len
                cx, cy = sc * ux, sc * uy
            lp[nl, 0], lp[nl, 1] = vx + 0.5 * cx, vy + 0.5 * cy
            ld[nl, 0], ld[nl, 1] = dx, dy
            nl += 1

        fail, nx, ny = _lp2(lp, ld, nl, vmax, pref[a, 0], pref[a, 1], False)
        if fail < nl:
            nx, ny = _lp3(lp, ld, nl, num_obst, fail, vmax, nx, ny, pp, pd)
        out[a, 0], out[a, 1] = nx, ny


@njit(cache=True)
def _orca_scenes_kernel(pos, vel, pref, radius, max_speed, offsets, dt, neighbor_dist, max_neighbors, tau, tau_obst,
                        ov, onext, oprev, odir, oconvex, out):
    active = np.ones(pos.shape[0], dtype=np.bool_)
    for s in range(offsets.shape[0] - 1):
        lo, hi = offsets[s], offsets[s + 1]
        if hi > lo:
            _orca_kernel(pos[lo:hi], vel[lo:hi], pref[lo:hi], radius[lo:hi], max_speed[lo:hi], active[lo:hi], dt,
                         neighbor_dist, max_neighbors, tau, tau_obst, ov, onext, oprev, odir, oconvex, out[lo:hi])


# ---------------------------------------------------------------------------------------------
# Public API
# ---------------------------------------------------------------------------------------------


def orca_velocities_scenes(positions, velocities, pref_velocities, radii, max_speeds, offsets, dt,
                           params: OrcaParams = OrcaParams()) -> np.ndarray:
    """:func:`orca_velocities` of several independent scenes without obstacles, in one compiled call.

    The agents of scene ``s`` are rows ``offsets[s]:offsets[s + 1]`` of the ``[N, 2]`` / ``[N]`` arrays;
    every agent is active and sees only the agents of its own scene, so each scene's rows are exactly
    what :func:`orca_velocities` returns for that scene alone.
    """
    pos, vel, pref, rad, vmax = _agent_arrays(positions, velocities, pref_velocities, radii, max_speeds)
    n = pos.shape[0]
    off = np.ascontiguousarray(offsets, dtype=np.int64)
    if off.ndim != 1 or off.shape[0] < 1 or off[0] != 0 or off[-1] != n or np.any(np.diff(off) < 0):
        raise ValueError(f"offsets must rise from 0 to the number of agents {n}, got {off!r}")
    out = np.empty((n, 2))
    e = _EMPTY_OBSTACLES
    _orca_scenes_kernel(pos, vel, pref, rad + params.radius_margin, vmax, off, float(dt), float(params.neighbor_dist),
                        int(params.max_neighbors), float(params.time_horizon), float(params.time_horizon_obst),
                        e.vertices, e.next, e.prev, e.unit_dir, e.is_convex, out)
    return out


def _writable(arr: np.ndarray) -> np.ndarray:
    """A writable array (read-only inputs, e.g. a Scene's arrays, are copied) so that the kernel is compiled
    for one signature only."""
    return arr if arr.flags.writeable else arr.copy()


def _vec_array(value, name: str, n: Optional[int]) -> np.ndarray:
    arr = _writable(np.ascontiguousarray(value, dtype=np.float64))
    if arr.ndim != 2 or arr.shape[1] != 2 or (n is not None and arr.shape[0] != n):
        want = "[N, 2]" if n is None else f"[{n}, 2]"
        raise ValueError(f"{name}: expected shape {want}, got {arr.shape}")
    if not np.isfinite(arr).all():
        idx = tuple(int(i) for i in np.argwhere(~np.isfinite(arr))[0])
        raise ValueError(f"{name} has a non-finite value {arr[idx]!r} at index {idx}")
    return arr


def _scalar_array(value, name: str, n: int) -> np.ndarray:
    arr = _writable(np.ascontiguousarray(value, dtype=np.float64))
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,):
        raise ValueError(f"{name}: expected shape [{n}], got {arr.shape}")
    if not np.isfinite(arr).all():
        i = int(np.argmax(~np.isfinite(arr)))
        raise ValueError(f"{name} has a non-finite value {arr[i]!r} at index {i}")
    if arr.size and arr.min() < 0.0:
        i = int(np.argmin(arr))
        raise ValueError(f"{name} must be >= 0, got {arr[i]!r} at index {i}")
    return arr


def _agent_arrays(positions, velocities, pref_velocities, radii, max_speeds):
    """The agents' inputs checked and as contiguous float arrays: positions, velocities and preferred velocities
    ``[N, 2]``, radii and maximum speeds ``[N]``, N taken from ``positions``."""
    pos = _vec_array(positions, "positions", None)
    n = pos.shape[0]
    return (pos, _vec_array(velocities, "velocities", n), _vec_array(pref_velocities, "pref_velocities", n),
            _scalar_array(radii, "radii", n), _scalar_array(max_speeds, "max_speeds", n))


def preferred_velocities(positions, goals, pref_speeds=None) -> np.ndarray:
    """CrowdNav's preferred velocity ``(goal - pos) / max(|goal - pos|, 1)``.

    Unit length when the goal is farther than 1 m, the raw offset otherwise.  With
    ``pref_speeds [N]`` the result is additionally multiplied by each agent's speed
    (``min(|goal - pos|, 1) * pref_speed`` in magnitude); CrowdNav does not scale and
    lets the ORCA speed disc cap the speed at ``v_pref`` instead.
    """
    pos = _vec_array(positions, "positions", None)
    goal = _vec_array(goals, "goals", pos.shape[0])
    d = goal - pos
    norm = np.sqrt(d[:, 0] ** 2 + d[:, 1] ** 2)
    out = d / np.maximum(norm, 1.0)[:, None]
    if pref_speeds is not None:
        out *= _scalar_array(pref_speeds, "pref_speeds", pos.shape[0])[:, None]
    return out


def orca_velocities(positions, velocities, pref_velocities, radii, max_speeds, dt, params: OrcaParams = OrcaParams(),
                    obstacles: Optional[Obstacles] = None, active=None) -> np.ndarray:
    """New ORCA velocities ``[N, 2]`` of all agents (one RVO2 ``computeNewVelocity`` each).

    ``radii [N]`` are physical radii (``params.radius_margin`` is added here);
    ``max_speeds [N]`` the speed discs; ``dt`` the step used in the overlap case;
    ``active [N]`` (bool, default all) selects the agents that get a new velocity.
    Inactive agents (e.g. a visible robot) still act as neighbours of the others,
    and their rows return their current velocity unchanged.
    """
    pos, vel, pref, rad, vmax = _agent_arrays(positions, velocities, pref_velocities, radii, max_speeds)
    n = pos.shape[0]
    if not (isinstance(dt, (int, float, np.floating, np.integer)) and math.isfinite(dt) and dt > 0):
        raise ValueError(f"dt must be a positive finite number, got {dt!r}")
    if not isinstance(params, OrcaParams):
        raise ValueError(f"params must be an OrcaParams, got {type(params).__name__}")
    if obstacles is None:
        obstacles = _EMPTY_OBSTACLES
    elif not isinstance(obstacles, Obstacles):
        raise ValueError(f"obstacles must be an Obstacles instance or None, got {type(obstacles).__name__}")
    if active is None:
        act = np.ones(n, dtype=np.bool_)
    else:
        act = _writable(np.ascontiguousarray(active))
        if act.shape != (n,) or act.dtype != np.bool_:
            raise ValueError(f"active: expected a bool array of shape [{n}], got {act.dtype} {act.shape}")
    out = np.empty((n, 2))
    if n == 0:
        return out
    _orca_kernel(pos, vel, pref, rad + params.radius_margin, vmax, act, float(dt), float(params.neighbor_dist),
                 int(params.max_neighbors), float(params.time_horizon), float(params.time_horizon_obst),
                 obstacles.vertices, obstacles.next, obstacles.prev, obstacles.unit_dir, obstacles.is_convex, out)
    return out


def orca_step(positions, velocities, pref_velocities, radii, max_speeds, dt, params: OrcaParams = OrcaParams(),
              obstacles: Optional[Obstacles] = None, active=None) -> tuple[np.ndarray, np.ndarray]:
    """One holonomic Euler step: ``v' = orca_velocities(...)``, ``p' = p + v' dt`` (RVO2 ``doStep``).

    Inactive agents keep their velocity and are moved with it.
    """
    new_vel = orca_velocities(positions, velocities, pref_velocities, radii, max_speeds, dt, params, obstacles,
                              active)
    return np.asarray(positions, dtype=np.float64) + new_vel * float(dt), new_vel


_EMPTY_OBSTACLES = Obstacles.empty()  # immutable (read-only arrays), shared default


# ---------------------------------------------------------------------------------------------
# Benchmark
# ---------------------------------------------------------------------------------------------


def benchmark_orca(num_agents: int, repeats: int = 400, seed: int = 0, with_obstacles: bool = False,
                   episode_steps: int = 100) -> dict:
    """Time one pedestrian step (``preferred_velocities`` + ``orca_step`` for all agents, Python call included).

    Scene: ``num_agents`` agents (radius 0.25, v_pref 1) on a circle of radius
    ``max(4, 0.12 * num_agents)`` m, starts perturbed by U(-0.1, 0.1) m, goals at the
    antipodes; restarted every ``episode_steps`` steps (dt 0.25).  With
    ``with_obstacles`` four 1 m boxes stand around the centre.  The first
    (compilation / warm-up) steps are not timed.  Returns median / p90 / mean
    microseconds per call.
    """
    if int(num_agents) < 1:
        raise ValueError(f"num_agents must be >= 1, got {num_agents!r}")
    if int(repeats) < 1:
        raise ValueError(f"repeats must be >= 1, got {repeats!r}")
    rng = np.random.default_rng(seed)
    n = int(num_agents)
    ring = max(4.0, 0.12 * n)
    ang = 2 * np.pi * np.arange(n) / n
    base = ring * np.stack([np.cos(ang), np.sin(ang)], axis=1)
    radii = np.full(n, 0.25)
    vmax = np.ones(n)
    obstacles = None
    if with_obstacles:
        boxes = [np.array([[x, y], [x + 1, y], [x + 1, y + 1], [x, y + 1]]) for x, y in
                 ((-2.5, -0.5), (1.5, -0.5), (-0.5, -2.5), (-0.5, 1.5))]
        obstacles = Obstacles.from_polygons(boxes)
    params = OrcaParams()
    dt = 0.25

    def new_episode():
        p = base + rng.uniform(-0.1, 0.1, size=base.shape)
        return p, np.zeros_like(p), -base.copy()

    pos, vel, goals = new_episode()
    for _ in range(5):  # warm-up (compilation on a cold cache)
        pref = preferred_velocities(pos, goals)
        orca_step(pos, vel, pref, radii, vmax, dt, params, obstacles)
    times = np.empty(int(repeats))
    for k in range(int(repeats)):
        if k % episode_steps == 0:
            pos, vel, goals = new_episode()
        t0 = time.perf_counter()
        pref = preferred_velocities(pos, goals)
        pos, vel = orca_step(pos, vel, pref, radii, vmax, dt, params, obstacles)
        times[k] = time.perf_counter() - t0
    us = times * 1e6
    return {"num_agents": n, "repeats": int(repeats), "with_obstacles": bool(with_obstacles),
            "median_us": float(np.median(us)), "p90_us": float(np.percentile(us, 90)), "mean_us": float(us.mean())}

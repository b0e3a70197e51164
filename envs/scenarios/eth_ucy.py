"""``eth_ucy`` suites: the recorded crowds of ETH (Pellegrini et al. 2009) and UCY (Lerner et al. 2007).

Five scenes, the usual split of trajectory-prediction work: eth (``biwi_eth``),
hotel (``biwi_hotel``), univ (``students001`` and ``students003``, alternating by
episode), zara1 (``crowds_zara01``) and zara2 (``crowds_zara02``); the files and
their provenance are in ``envs/scenarios/recordings/eth_ucy/``.

Episode k (0..99) of a scene, drawn with ``np.random.default_rng(seed)``,
``seed = SEED_OFFSET + 1000 * scene_number + k``:

1. a window of the recording starting at a recorded sample where someone is in
   the scene (uniform over those samples that leave ``TRACK_SPAN`` = 60 s of
   recording after them); the window's pedestrians are everyone recorded in it,
   entering and leaving as in the file;
2. the robot start, uniform in the scene's walkable extent (the 0.5 m cells that
   some recorded pedestrian of the scene crossed, anywhere in its recordings),
   redrawn until it is at least 1 m (centre to centre) from every pedestrian in
   the scene during the first second;
3. the goal, uniform in the walkable extent, redrawn until it is 8-12 m from the
   start; the robot starts at rest facing its goal.

A window without an admissible start or goal is replaced by the next draw.  No
static map: the recordings hold no obstacle geometry, and a map derived from where
nobody walked would wall off free space at the edge of the camera's view.

The pedestrians (radius 0.25 m) replay their tracks (``mode="replay"``) or are
ORCA agents seeded from them (``mode="orca_seeded"``): :mod:`envs.replay`.
``SUITES`` maps each suite name to (scene or None for all five, mode).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from envs.replay import replay_states
from envs.scenarios.common import check_index
from envs.types import DEFAULT_RADIUS, PedestrianTracks, Scene

DATA_DIR = Path(__file__).resolve().parent / "recordings" / "eth_ucy"
#: scene -> recording files (an episode of a scene with two files uses file ``k % 2``)
SCENES = {
    "eth": ("biwi_eth",),
    "hotel": ("biwi_hotel",),
    "univ": ("students001", "students003"),
    "zara1": ("crowds_zara01",),
    "zara2": ("crowds_zara02",),
}
SCENE_SIZE = 100  #: episodes per scene
SUITE = "eth_ucy"
SIZE = SCENE_SIZE * len(SCENES)
SEED_OFFSET = 24_000
FRAMES_PER_SAMPLE = 10  #: frames between consecutive samples of every file
SAMPLE_DT = 0.4  #: seconds per sample (10 frames at 25 frames/s), except where ``SAMPLE_DT_OF`` says otherwise
#: Recordings whose frame numbers run on another clock.  ETH's own annotation of ``biwi_eth`` samples every 6
#: frames and states 0.4 s per sample; the redistributed file is resampled to every 10 frames of that clock,
#: so one of its samples spans 10 / 6 x 0.4 s (docs/scenes.md: the people then walk at a median 1.5 m/s
#: rather than 2.4).
SAMPLE_DT_OF = {"biwi_eth": 0.4 * 10.0 / 6.0}
TRACK_SPAN = 60.0  #: seconds of recording stored with each episode (covers time limits up to 60 s)
WALK_CELL = 0.5  #: cell size of the walkable extent [m]
START_CLEARANCE = 1.0  #: robot start to any pedestrian during the first ``CLEARANCE_TIME`` [m]
CLEARANCE_TIME = 1.0  #: [s]
GOAL_DISTANCE = (8.0, 12.0)  #: start-goal distance range [m]
MODES = ("replay", "orca_seeded")
ORCA_SUFFIX = "_orca"  #: suite-name suffix of the orca_seeded variant
MAX_WINDOWS = 200
MAX_DRAWS = 500


def _suites() -> dict[str, tuple]:
    out = {}
    for mode, suffix in (("replay", ""), ("orca_seeded", ORCA_SUFFIX)):
        out[SUITE + suffix] = (None, mode)
        for name in SCENES:
            out[f"{SUITE}_{name}{suffix}"] = (name, mode)
    return out


#: suite name -> (scene name or None for the five-scene suite, mode)
SUITES = _suites()


def suite_name(base: str, mode: str) -> str:
    """The registered suite of ``base`` (a replay suite name, e.g. ``eth_ucy_hotel``) in ``mode``."""
    if base not in SUITES or SUITES[base][1] != "replay":
        replay = sorted(k for k, v in SUITES.items() if v[1] == "replay")
        raise ValueError(f"{base!r} is not a replay eth_ucy suite; those are {replay}")
    if mode not in MODES:
        raise ValueError(f"suite mode {mode!r}: must be one of {list(MODES)}")
    return base if mode == "replay" else base + ORCA_SUFFIX


@dataclass(frozen=True, eq=False)
class Recording:
    """One recording on its sample grid: ``positions (F, M, 2)`` (clamped outside each track), ``first``/``last``
    (M,) sample indices, ``ids`` (M,), ``frame0`` the frame of sample 0, ``counts (F,)`` pedestrians per sample."""

    name: str
    frame0: int
    sample_dt: float
    positions: np.ndarray
    first: np.ndarray
    last: np.ndarray
    ids: np.ndarray
    counts: np.ndarray


def read_recording_file(name: str) -> np.ndarray:
    """The rows ``(frame, id, x, y)`` of ``<name>.txt`` as a float array (R, 4)."""
    return np.loadtxt(DATA_DIR / f"{name}.txt", dtype=np.float64).reshape(-1, 4)


@functools.lru_cache(maxsize=None)
def load_recording(name: str) -> Recording:
    """Recording ``name`` (a file stem of ``SCENES``) on its sample grid (read once per process)."""
    rows = read_recording_file(name)
    frames = rows[:, 0].astype(np.int64)
    frame0 = int(frames.min())
    s = (frames - frame0) // FRAMES_PER_SAMPLE
    if np.any((frames - frame0) % FRAMES_PER_SAMPLE):
        raise ValueError(f"{name}: frames not on a {FRAMES_PER_SAMPLE}-frame grid")
    F = int(s.max()) + 1
    ids, col = np.unique(rows[:, 1].astype(np.int64), return_inverse=True)
    M = ids.size
    first = np.full(M, F, dtype=np.int64)
    last = np.full(M, -1, dtype=np.int64)
    np.minimum.at(first, col, s)
    np.maximum.at(last, col, s)
    pos = np.zeros((F, M, 2))
    pos[s, col] = rows[:, 2:4]
    seen = np.zeros((F, M), dtype=bool)
    seen[s, col] = True
    k = np.arange(F)[:, None]
    inside = (k >= first) & (k <= last)
    if not np.array_equal(seen, inside):
        raise ValueError(f"{name}: a pedestrian's samples are not one unbroken run")
    cols = np.arange(M)
    pos = np.where((k < first)[..., None], pos[first, cols][None], pos)
    pos = np.where((k > last)[..., None], pos[last, cols][None], pos)
    counts = inside.sum(axis=1)
    for arr in (pos, first, last, ids, counts):
        arr.setflags(write=False)
    return Recording(name, frame0, SAMPLE_DT_OF.get(name, SAMPLE_DT), pos, first, last, ids, counts)


@functools.lru_cache(maxsize=None)
def walkable_cells(scene: str) -> np.ndarray:
    """Lower-left corners ``(C, 2)`` of the ``WALK_CELL`` cells that a recorded pedestrian of ``scene`` crossed
    (its samples and the straight segments between consecutive ones, in every recording of the scene)."""
    points = []
    for name in SCENES[scene]:
        rec = load_recording(name)
        P = rec.positions
        for j in range(P.shape[1]):
            track = P[rec.first[j]:rec.last[j] + 1, j]
            points.append(track)
            for a, b in zip(track[:-1], track[1:]):
                n = int(math.ceil(np.linalg.norm(b - a) / (WALK_CELL / 2)))
                if n > 1:
                    w = np.linspace(0.0, 1.0, n + 1)[1:-1, None]
                    points.append(a + w * (b - a))
    cells = np.unique(np.floor(np.vstack(points) / WALK_CELL).astype(np.int64), axis=0) * WALK_CELL
    cells.setflags(write=False)
    return cells


def window_tracks(rec: Recording, s0: int, num_samples: int) -> PedestrianTracks:
    """The tracks of everyone recorded in samples ``s0 .. s0 + num_samples - 1`` of ``rec``, re-timed to start at 0."""
    s1 = s0 + num_samples - 1
    sel = np.flatnonzero((rec.first <= s1) & (rec.last >= s0))
    return PedestrianTracks(sample_dt=rec.sample_dt, positions=rec.positions[s0:s1 + 1, sel],
                            first=np.maximum(rec.first[sel] - s0, 0), last=np.minimum(rec.last[sel] - s0, s1 - s0),
                            ids=rec.ids[sel])


def _track_arrays(rec: Recording, s0: int, tracks: PedestrianTracks) -> dict:
    """Scene pedestrian arrays of a window: state at t = 0, recorded goal (the track's end) and mean speed."""
    cols = np.flatnonzero(np.isin(rec.ids, tracks.ids))  # rec.ids is sorted, so are the window's ids
    n = cols.size
    P = tracks.positions
    present0 = tracks.first == 0
    vel = np.zeros((n, 2))
    if P.shape[0] > 1:
        moving = present0 & (tracks.last > 0)
        vel[moving] = (P[1, moving] - P[0, moving]) / rec.sample_dt
    goals = rec.positions[rec.last[cols], cols]
    speeds = np.zeros(n)
    for i, j in enumerate(cols):
        a, b = rec.first[j], rec.last[j]
        if b > a:
            steps = np.diff(rec.positions[a:b + 1, j], axis=0)
            speeds[i] = float(np.sum(np.hypot(steps[:, 0], steps[:, 1]))) / ((b - a) * rec.sample_dt)
    return dict(ped_positions=P[0].copy(), ped_velocities=vel, ped_goals=goals, ped_pref_speeds=speeds,
                ped_radii=np.full(n, DEFAULT_RADIUS), ped_group_ids=np.full(n, -1, dtype=np.int64))


def _early_positions(tracks: PedestrianTracks) -> np.ndarray:
    """Positions ``(M, 2)`` of every pedestrian present at a sample within the first ``CLEARANCE_TIME`` (and at
    the interpolated quarter-second steps between them)."""
    pos, _, active = replay_states(tracks, 0.25, int(round(CLEARANCE_TIME / 0.25)) + 1)
    k = int(math.ceil(CLEARANCE_TIME / tracks.sample_dt - 1e-9)) + 1
    rec_present = tracks.present()[:k]
    return np.vstack([pos[active], tracks.positions[:k][rec_present]])


def _point_in_cells(rng: np.random.Generator, cells: np.ndarray) -> np.ndarray:
    c = cells[int(rng.integers(cells.shape[0]))]
    return c + rng.uniform(0.0, WALK_CELL, size=2)


def generate_scene(scene: str, k: int, mode: str = "replay", suite: str = "", index: int = -1) -> Scene:
    """Episode ``k`` (0..99) of ``scene`` (a key of ``SCENES``) in ``mode`` (module docstring for the draws)."""
    if scene not in SCENES:
        raise ValueError(f"unknown eth_ucy scene {scene!r}; known: {list(SCENES)}")
    k = check_index(f"{SUITE}_{scene}", k, SCENE_SIZE)
    if mode not in MODES:
        raise ValueError(f"mode {mode!r}: must be one of {list(MODES)}")
    number = list(SCENES).index(scene)
    seed = SEED_OFFSET + 1000 * number + k
    files = SCENES[scene]
    rec = load_recording(files[k % len(files)])
    rng = np.random.default_rng(seed)
    cells = walkable_cells(scene)
    K = int(round(TRACK_SPAN / rec.sample_dt)) + 1
    F = rec.positions.shape[0]
    candidates = np.flatnonzero(rec.counts[:F - K + 1] > 0)
    lo, hi = GOAL_DISTANCE
    for _ in range(MAX_WINDOWS):
        s0 = int(candidates[int(rng.integers(candidates.size))])
        tracks = window_tracks(rec, s0, K)
        early = _early_positions(tracks)
        start = None
        for _ in range(MAX_DRAWS):
            p = _point_in_cells(rng, cells)
            if early.shape[0] == 0 or np.min(np.hypot(*(early - p).T)) >= START_CLEARANCE:
                start = p
                break
        if start is None:
            continue
        goal = None
        for _ in range(MAX_DRAWS):
            g = _point_in_cells(rng, cells)
            if lo <= float(np.hypot(*(g - start))) <= hi:
                goal = g
                break
        if goal is None:
            continue
        heading = math.atan2(goal[1] - start[1], goal[0] - start[0])
        return Scene(robot_start=(start[0], start[1], heading), goal=goal, **_track_arrays(rec, s0, tracks),
                     robot_radius=DEFAULT_RADIUS, category=scene, suite=suite or f"{SUITE}_{scene}",
                     index=k if index < 0 else index, seed=seed, tracks=tracks.with_mode(mode),
                     meta={"recording": rec.name, "frame0": rec.frame0 + FRAMES_PER_SAMPLE * s0, "mode": mode})
    raise RuntimeError(f"eth_ucy {scene} episode {k}: no admissible window after {MAX_WINDOWS} draws")


def make_generator(name: str):
    """The ``index -> Scene`` function of suite ``name`` (a key of ``SUITES``)."""
    scene, mode = SUITES[name]
    if scene is None:
        def generate(index: int) -> Scene:
            index = check_index(name, index, SIZE)
            return generate_scene(list(SCENES)[index // SCENE_SIZE], index % SCENE_SIZE, mode, name, index)
        return SIZE, generate

    def generate_one(index: int) -> Scene:
        return generate_scene(scene, check_index(name, index, SCENE_SIZE), mode, name, index)
    return SCENE_SIZE, generate_one

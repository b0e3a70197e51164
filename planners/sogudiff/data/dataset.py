"""Demonstration data set loader and normalisation statistics.

A data set is one directory, or a list of them (e.g. the ``training`` demonstrations plus the
pass-axis supplement from ``training_encounters``).  A directory holds ``manifest.json``
(``{"shards": [file names], "counts": {...}, "generator": {...}}``) and shard files
``shard_XXXXX.npz``.  Each shard has K demonstrations from S unique scenes:

==================  =================  ==========================================================
field               shape, dtype       meaning
==================  =================  ==========================================================
``traj_xy``         [K,32,2] float32   robot ego frame at planning time (origin at the robot, +x
                                       along its heading), index 0 = (0, 0), 0.05 s spacing
``start``           [K,2] float32      (v0, omega0)
``goal``            [K,2] float32      goal in the ego frame
``obstacles``       [K,10,4] float32   pedestrians (x, y, vx, vy), ego frame, nearest first, zero padded
``obstacle_mask``   [K,10] bool        True for real pedestrian rows
``scene_map_index`` [K] int32          row into ``maps``
``maps``            [S,50,50] uint8    ego crop: row <-> y, col <-> x, cell centres at
                                       (idx - 25 + 0.5) * 0.2 m, 1 = occupied
``has_map``         [K] bool           False: the model sees the null map
``style``           [K,4] float32      (prox, pass, yield, group) label
``arm``             [K] int8           0 neutral, 1 axis, 2 joint, 3 corner
``cost``            [K] float32        expert objective J of the demonstration
``stopping``        [K] bool           the braking sequence was optimal
``scene_id``        [K] int64          scene identifier (the train/validation split is by scene)
``mode``            [K] int8           index of the mode among the scene x style's modes
==================  =================  ==========================================================

Normalisation: per-channel z-score (mean and std over all waypoints, std + 1e-8) for
the trajectory, start, goal and the pedestrian rows (real rows only; padded rows stay 0 and are
masked).  Style values and the map are not normalised.  The statistics travel in the checkpoint.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Optional, Sequence

import numpy as np
import torch

from planners.sogudiff.conditioning import ARMS, HORIZON, NUM_OBSTACLES, NUM_STYLE_AXES

FIELDS = {
    "traj_xy": ((HORIZON, 2), np.float32), "start": ((2,), np.float32), "goal": ((2,), np.float32),
    "obstacles": ((NUM_OBSTACLES, 4), np.float32), "obstacle_mask": ((NUM_OBSTACLES,), np.bool_),
    "scene_map_index": ((), np.int32), "has_map": ((), np.bool_), "style": ((NUM_STYLE_AXES,), np.float32),
    "arm": ((), np.int8), "cost": ((), np.float32), "stopping": ((), np.bool_), "scene_id": ((), np.int64),
    "mode": ((), np.int8),
}
STD_EPS = 1e-8


@dataclass
class NormStats:
    """Per-channel z-score statistics."""

    traj_mean: np.ndarray
    traj_std: np.ndarray
    start_mean: np.ndarray
    start_std: np.ndarray
    goal_mean: np.ndarray
    goal_std: np.ndarray
    obstacles_mean: np.ndarray
    obstacles_std: np.ndarray

    NAMES = ("traj", "start", "goal", "obstacles")

    @classmethod
    def from_arrays(cls, traj_xy, start, goal, obstacles, obstacle_mask, max_samples: int = 100_000,
                    seed: int = 0) -> "NormStats":
        """Statistics over at most ``max_samples`` random demonstrations."""
        k = traj_xy.shape[0]
        if k == 0:
            raise ValueError("NormStats: no demonstrations to compute statistics from")
        idx = np.random.default_rng(seed).permutation(k)[:max_samples]
        traj = traj_xy[idx].reshape(-1, 2).astype(np.float64)
        rows = obstacles[idx][obstacle_mask[idx]].astype(np.float64)
        if rows.shape[0] == 0:
            rows_mean, rows_std = np.zeros(4), np.ones(4)
        else:
            rows_mean, rows_std = rows.mean(0), rows.std(0) + STD_EPS
        st, go = start[idx].astype(np.float64), goal[idx].astype(np.float64)
        return cls(traj.mean(0), traj.std(0) + STD_EPS, st.mean(0), st.std(0) + STD_EPS, go.mean(0),
                   go.std(0) + STD_EPS, rows_mean, rows_std)

    @classmethod
    def identity(cls) -> "NormStats":
        z2, o2 = np.zeros(2), np.ones(2)
        return cls(z2, o2, z2, o2, z2, o2, np.zeros(4), np.ones(4))

    def to_dict(self) -> dict:
        return {f"{n}_{s}": [float(v) for v in getattr(self, f"{n}_{s}")] for n in self.NAMES for s in ("mean", "std")}

    @classmethod
    def from_dict(cls, d: dict) -> "NormStats":
        want = {f"{n}_{s}": (4 if n == "obstacles" else 2) for n in cls.NAMES for s in ("mean", "std")}
        missing = sorted(set(want) - set(d))
        if missing:
            raise ValueError(f"norm_stats: missing key(s) {missing}")
        out = {}
        for key, n in want.items():
            arr = np.asarray(d[key], dtype=np.float64)
            if arr.shape != (n,) or not np.all(np.isfinite(arr)) or (key.endswith("std") and np.any(arr <= 0)):
                raise ValueError(f"norm_stats.{key} = {d[key]!r}; expected {n} finite values (std > 0)")
            out[key] = arr
        return cls(**out)

    # -- application ------------------------------------------------------------------------------
    def normalize_cond(self, cond: dict) -> dict:
        """Numpy conditioning arrays (batched) -> normalised float32 arrays (padded pedestrian rows 0)."""
        mask = np.asarray(cond["obstacle_mask"], dtype=bool)
        obs = (np.asarray(cond["obstacles"], np.float64) - self.obstacles_mean) / self.obstacles_std
        obs = np.where(mask[..., None], obs, 0.0)
        return {
            "start": ((np.asarray(cond["start"], np.float64) - self.start_mean) / self.start_std).astype(np.float32),
            "goal": ((np.asarray(cond["goal"], np.float64) - self.goal_mean) / self.goal_std).astype(np.float32),
            "obstacles": obs.astype(np.float32),
            "obstacle_mask": mask,
            "map": np.asarray(cond["map"], dtype=np.float32),
            "has_map": np.asarray(cond["has_map"], dtype=bool),
        }

    def normalize_traj(self, traj_xy: np.ndarray) -> np.ndarray:
        """``[..., 32, 2]`` metres -> normalised ``[..., 2, 32]`` (the model's layout)."""
        z = (np.asarray(traj_xy, np.float64) - self.traj_mean) / self.traj_std
        return np.swapaxes(z, -1, -2).astype(np.float32)

    def denormalize_traj(self, x: np.ndarray) -> np.ndarray:
        """Normalised ``[..., 2, 32]`` -> metres ``[..., 32, 2]``."""
        return (np.swapaxes(np.asarray(x, np.float64), -1, -2) * self.traj_std + self.traj_mean).astype(np.float32)


#: Scene ids of the i-th directory of a multi-directory data set are offset by ``i * SCENE_ID_STRIDE`` so that
#: scenes of different sources (each numbered from 0) never share an id in the by-scene split.
SCENE_ID_STRIDE = 1 << 40


class DemoDataset:
    """All shards of one data-set directory, or of several (a list), concatenated in memory (maps stored
    once per scene).  With several directories, ``scene_id`` of directory ``i`` is offset by
    ``i * SCENE_ID_STRIDE``, so the train / validation split stays by scene."""

    def __init__(self, data_dir, arms: Optional[Sequence[str]] = None):
        dirs = [data_dir] if isinstance(data_dir, (str, Path)) else list(data_dir)
        if not dirs:
            raise ValueError("data_dir: an empty list; give a folder made by `python -m planners.sogudiff.data.demos` "
                             "or a list of them")
        self.data_dirs = [Path(d) for d in dirs]
        for d in self.data_dirs:
            if not d.is_dir():
                raise ValueError(f"data_dir = {str(d)!r} is not a directory; point data_dir at a folder made by "
                                 f"`python -m planners.sogudiff.data.demos` (or a list of them)")
        if len(set(self.data_dirs)) != len(self.data_dirs):
            raise ValueError(f"data_dir lists a folder twice: {[str(d) for d in self.data_dirs]}")
        if arms is not None:
            unknown = [a for a in arms if a not in ARMS]
            if unknown:
                raise ValueError(f"arms: unknown arm(s) {unknown}; allowed: {list(ARMS)}")
        keep_codes = None if arms is None else np.array([ARMS[a] for a in arms], dtype=np.int8)
        parts = {k: [] for k in FIELDS}
        maps, map_offset, n_shards = [], 0, 0
        self.manifests = []
        for dir_index, directory in enumerate(self.data_dirs):
            shards, manifest = self._shard_files(directory)
            self.manifests.append(manifest)
            n_shards += len(shards)
            for path in shards:
                data = self._read_shard(path)
                sel = np.ones(data["arm"].shape[0], bool) if keep_codes is None else np.isin(data["arm"], keep_codes)
                for k in FIELDS:
                    v = data[k][sel]
                    if k == "scene_map_index":
                        v = v.astype(np.int64) + map_offset
                    elif k == "scene_id":
                        v = v + np.int64(dir_index) * SCENE_ID_STRIDE
                    parts[k].append(v)
                maps.append(data["maps"])
                map_offset += data["maps"].shape[0]
        self.arrays = {k: np.concatenate(v) for k, v in parts.items()}
        self.maps = np.concatenate(maps) if maps else np.zeros((0, 50, 50), np.uint8)
        self.arms = tuple(arms) if arms is not None else tuple(ARMS)
        if len(self) == 0:
            raise ValueError(f"{[str(d) for d in self.data_dirs]}: no demonstrations of arms {list(self.arms)} in "
                             f"{n_shards} shard(s)")

    @staticmethod
    def _shard_files(data_dir: Path) -> tuple[list[Path], dict]:
        manifest = data_dir / "manifest.json"
        if manifest.exists():
            try:
                meta = json.loads(manifest.read_text())
                names = meta["shards"]
            except (json.JSONDecodeError, KeyError, TypeError) as err:
                raise ValueError(f"{manifest}: expected JSON with a 'shards' list of file names ({err})") from err
        else:
            names = sorted(p.name for p in data_dir.glob("shard_*.npz"))
            meta = {"shards": names, "counts": {}, "generator": {}}
        if not names:
            raise ValueError(f"{data_dir}: no shards (manifest.json 'shards' is empty and no shard_*.npz)")
        paths = [data_dir / n for n in names]
        missing = [str(p) for p in paths if not p.exists()]
        if missing:
            raise ValueError(f"{data_dir}: shard file(s) listed in the manifest are missing: {missing[:5]}")
        return paths, meta

    @staticmethod
    def _read_shard(path: Path) -> dict:
        with np.load(path) as z:
            data = {k: z[k] for k in z.files}
        missing = [k for k in (*FIELDS, "maps") if k not in data]
        if missing:
            raise ValueError(f"{path}: missing array(s) {missing}")
        k = data["traj_xy"].shape[0]
        for key, (tail, dtype) in FIELDS.items():
            arr = data[key]
            if arr.shape != (k, *tail):
                raise ValueError(f"{path}: {key} has shape {arr.shape}, expected {(k, *tail)}")
            data[key] = arr.astype(dtype, copy=False)
        if data["maps"].ndim != 3 or data["maps"].shape[1:] != (50, 50):
            raise ValueError(f"{path}: maps has shape {data['maps'].shape}, expected [S, 50, 50]")
        idx = data["scene_map_index"]
        if k and (idx.min() < 0 or idx.max() >= data["maps"].shape[0]):
            raise ValueError(f"{path}: scene_map_index outside [0, {data['maps'].shape[0]})")
        if not np.all(np.isfinite(data["traj_xy"])):
            raise ValueError(f"{path}: traj_xy has non-finite values")
        return data

    def __len__(self) -> int:
        return int(self.arrays["traj_xy"].shape[0])

    def split(self, val_fraction: float = 0.2, max_val: int = 10_000, seed: int = 42) -> tuple[np.ndarray, np.ndarray]:
        """Train / validation indices, split by scene (no scene in both), seeded."""
        if not 0.0 <= val_fraction < 1.0:
            raise ValueError(f"val_fraction = {val_fraction!r}; allowed: [0, 1)")
        scenes, inverse, counts = np.unique(self.arrays["scene_id"], return_inverse=True, return_counts=True)
        order = np.random.default_rng(seed).permutation(scenes.shape[0])
        target = min(int(round(val_fraction * len(self))), int(max_val))
        cum = np.cumsum(counts[order])
        n_val_scenes = int(np.searchsorted(cum, target, side="left")) + (1 if target > 0 else 0)
        n_val_scenes = min(n_val_scenes, scenes.shape[0] - 1)
        val_scene = np.zeros(scenes.shape[0], bool)
        val_scene[order[:max(n_val_scenes, 0)]] = True
        is_val = val_scene[inverse]
        return np.flatnonzero(~is_val), np.flatnonzero(is_val)

    def style_sensitive_scenes(self, threshold: float = 0.2) -> np.ndarray:
        """Per demonstration: whether its scene is *style-sensitive* (bool [K]).

        A scene is style-sensitive when some styled (non-neutral) demonstration of it
        is farther than ``threshold`` metres (largest waypoint distance) from every
        neutral demonstration of the same scene, i.e. a style label changed what the
        expert did there.  The flag is a property of the scene and its drawn styles
        (the seeded expert is deterministic), never of one trajectory alone, so
        weighting whole scenes by it leaves every conditional p(trajectory | scene,
        style) of the data as it is and only shifts how often the model sees scenes
        where the style axes matter.  Scenes without neutral demonstrations are not
        flagged.
        """
        if not threshold > 0:
            raise ValueError(f"threshold = {threshold!r}; allowed: > 0 (metres)")
        a = self.arrays
        sid, arm, traj = a["scene_id"], a["arm"], a["traj_xy"]
        order = np.argsort(sid, kind="stable")
        bounds = np.flatnonzero(np.diff(sid[order])) + 1
        sensitive_scene = {}
        for group in np.split(order, bounds):
            neutral = group[arm[group] == ARMS["neutral"]]
            styled = group[arm[group] != ARMS["neutral"]]
            if len(neutral) == 0 or len(styled) == 0:
                sensitive_scene[int(sid[group[0]])] = False
                continue
            # [S, N] largest waypoint distance between each styled and each neutral demonstration
            d = np.linalg.norm(traj[styled][:, None] - traj[neutral][None], axis=-1).max(axis=-1)
            sensitive_scene[int(sid[group[0]])] = bool((d.min(axis=1) > threshold).any())
        return np.array([sensitive_scene[int(i)] for i in sid], dtype=bool)

    def norm_stats(self, indices: np.ndarray, max_samples: int = 100_000, seed: int = 0) -> NormStats:
        a = self.arrays
        return NormStats.from_arrays(a["traj_xy"][indices], a["start"][indices], a["goal"][indices],
                                     a["obstacles"][indices], a["obstacle_mask"][indices], max_samples, seed)

    def batch(self, indices: np.ndarray, stats: NormStats, device="cpu") -> dict:
        """Normalised torch tensors for the demonstrations ``indices``: ``x0 [B, 2, 32]``, ``style [B, 4]``
        and ``cond`` (``start, goal, obstacles, obstacle_mask, map, has_map``)."""
        a = self.arrays
        raw = {"start": a["start"][indices], "goal": a["goal"][indices], "obstacles": a["obstacles"][indices],
               "obstacle_mask": a["obstacle_mask"][indices], "map": self.maps[a["scene_map_index"][indices]],
               "has_map": a["has_map"][indices]}
        cond = {k: torch.from_numpy(np.ascontiguousarray(v)).to(device) for k, v in stats.normalize_cond(raw).items()}
        return {"x0": torch.from_numpy(stats.normalize_traj(a["traj_xy"][indices])).to(device),
                "style": torch.from_numpy(a["style"][indices].astype(np.float32)).to(device), "cond": cond}


class EpochSampler:
    """Shuffled mini-batches over ``indices`` (drop_last), reproducible and resumable from (epoch, position)."""

    def __init__(self, indices: np.ndarray, batch_size: int, seed: int, epoch: int = 0, position: int = 0):
        if batch_size < 1:
            raise ValueError(f"batch_size = {batch_size!r}; allowed: >= 1")
        if len(indices) < batch_size:
            raise ValueError(f"batch_size = {batch_size} exceeds the {len(indices)} training demonstrations")
        self.indices, self.batch_size, self.seed = np.asarray(indices), int(batch_size), int(seed)
        self.epoch, self.position = int(epoch), int(position)
        self._perm = self._permutation(self.epoch)

    def _permutation(self, epoch: int) -> np.ndarray:
        return self.indices[np.random.default_rng([self.seed, epoch]).permutation(len(self.indices))]

    def next(self) -> np.ndarray:
        if self.position + self.batch_size > len(self._perm):
            self.epoch += 1
            self.position = 0
            self._perm = self._permutation(self.epoch)
        out = self._perm[self.position:self.position + self.batch_size]
        self.position += self.batch_size
        return out

    def state(self) -> dict:
        return {"epoch": self.epoch, "position": self.position}

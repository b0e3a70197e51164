"""Stable pedestrian slots for networks with one recurrent state per pedestrian.

The environment lists the observed pedestrians nearest first, so a row's pedestrian changes
whenever two of them swap distance order.  DS-RNN's spatial edge RNN (Liu et al. 2021) and
NaviSTAR's per-agent temporal transformer keep one history per pedestrian and need the same
pedestrian in the same slot at every step.  The simulator moves a pedestrian by
``p_t = p_{t-1} + v_t dt`` with the velocity ``v_t`` it reports at ``t``, so the back-projected
position ``p_t - v_t dt`` identifies the pedestrian observed at ``t - 1``: each row is matched to the
slot whose last position is nearest to its back-projection (greedy over the sorted pair distances,
within ``gate`` metres); unmatched rows take free slots; slots of pedestrians that left the view are
freed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class SlotState:
    """Per-episode slot memory: last positions ``[K, 2]`` and occupancy ``[K]``."""

    positions: np.ndarray
    occupied: np.ndarray

    @classmethod
    def empty(cls, slots: int) -> "SlotState":
        return cls(np.zeros((slots, 2)), np.zeros(slots, dtype=bool))


def assign_slots(state: SlotState, pedestrians: np.ndarray, mask: np.ndarray, dt: float,
                 gate: float = 0.5) -> tuple[np.ndarray, SlotState]:
    """``(slot_of_row [P], new_state)``: the slot (``-1`` for padding) of every observed row.

    ``pedestrians [P, 4]`` are (x, y, vx, vy) rows, ``mask [P]`` marks real ones.  The first call of
    an episode (no occupied slot) keeps the observation's order.
    """
    K = state.positions.shape[0]
    rows = np.flatnonzero(np.asarray(mask, dtype=bool))
    if rows.shape[0] > K:
        raise ValueError(f"{rows.shape[0]} pedestrians observed but only {K} slots")
    slot_of_row = np.full(np.asarray(mask).shape[0], -1, dtype=np.int64)
    peds = np.asarray(pedestrians, dtype=np.float64)
    taken = np.zeros(K, dtype=bool)
    matched = np.zeros(rows.shape[0], dtype=bool)
    if state.occupied.any() and rows.shape[0]:
        back = peds[rows, :2] - dt * peds[rows, 2:4]
        cand = np.flatnonzero(state.occupied)
        d = np.linalg.norm(back[:, None, :] - state.positions[cand][None, :, :], axis=2)
        for flat in np.argsort(d, axis=None, kind="stable"):
            i, j = divmod(int(flat), cand.shape[0])
            if d[i, j] > gate:
                break
            if matched[i] or taken[cand[j]]:
                continue
            matched[i] = True
            taken[cand[j]] = True
            slot_of_row[rows[i]] = cand[j]
    # rows without a match take the free slots, preferring slots nobody held
    free = [k for k in np.argsort(state.occupied, kind="stable") if not taken[k]]
    for i in np.flatnonzero(~matched):
        k = free.pop(0)
        taken[k] = True
        slot_of_row[rows[i]] = k
    positions = np.zeros_like(state.positions)
    occupied = np.zeros(K, dtype=bool)
    for r in rows:
        positions[slot_of_row[r]] = peds[r, :2]
        occupied[slot_of_row[r]] = True
    return slot_of_row, SlotState(positions, occupied)


def to_slots(rows: np.ndarray, slot_of_row: np.ndarray, slots: int) -> tuple[np.ndarray, np.ndarray]:
    """Scatter observation rows ``[P, D]`` into ``[K, D]`` slots; returns (slotted rows, slot mask ``[K]``)."""
    out = np.zeros((slots, rows.shape[1]), dtype=rows.dtype)
    mask = np.zeros(slots, dtype=bool)
    real = slot_of_row >= 0
    out[slot_of_row[real]] = rows[real]
    mask[slot_of_row[real]] = True
    return out, mask

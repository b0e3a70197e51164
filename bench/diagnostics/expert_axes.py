"""How strongly does a style label move the expert's plan?  A data check for the yield and group axes.

    python -m bench.diagnostics.expert_axes --axis yield --suite geometric_100
    python -m bench.diagnostics.expert_axes --axis yield --suite training --start 200000 --stop 200150
    python -m bench.diagnostics.expert_axes --axis group --suite group_encounters --stop 40

For every matching scene the sampling expert plans at the axis' -1, 0 and +1 (other
axes 0) and the best mode of each is measured open-loop with
:func:`bench.diagnostics.openloop.scene_measures`: forward progress in the 1.55 s
plan for yield (yielding = less), the smallest gap to a group's member segment for
group (deferring = more), the planned clearance for prox.  A scene *responds* when
the -1 and +1 plans differ by more than 0.2 m at some waypoint.  A model can only
learn an axis from scenes where the expert responds.  (The pass axis has its own
check, :mod:`bench.diagnostics.expert_side`.)
"""

from __future__ import annotations

import argparse
from typing import Optional, Sequence

import numpy as np

from planners.base import STYLE_AXES

#: The measure of each axis: (key of ``scene_measures``, the category ``scene_measures`` computes it for,
#: +1 if the +1 style should raise it else -1).
MEASURES = {"prox": ("clearance", "prox", +1), "yield": ("progress", "yield", -1), "group": ("group_gap", "group", +1)}
#: Categories per (suite, axis) used when ``categories`` is not given.
CATEGORIES = {
    ("geometric", "yield"): ("yield",), ("geometric_100", "yield"): ("yield",),
    ("geometric", "group"): ("group",), ("geometric_100", "group"): ("group",),
    ("training", "yield"): ("side", "frontal", "pincer", "mixed"),
    ("training", "group"): ("group", "standing_group"),
    ("crossing_encounters", "yield"): ("crossing",), ("group_encounters", "group"): ("group",),
}
RESPONSE_M = 0.2


def axis_response(axis: str, suite: str, start: int = 0, stop: Optional[int] = None,
                  categories: Optional[Sequence[str]] = None, budget: str = "default") -> dict:
    """The expert's plans at ``axis`` = -1 / 0 / +1 on the matching scenes of ``suite[start:stop]``."""
    from envs.scenarios import get_scene, suite_size
    from envs.simulator import CrowdSim, SimConfig
    from planners.sogudiff.conditioning import ego_conditioning
    from planners.sogudiff.expert.sampling import SamplingExpert
    from bench.diagnostics.openloop import scene_measures

    if axis not in MEASURES:
        raise ValueError(f"axis = {axis!r}; allowed: {sorted(MEASURES)} (pass: bench.diagnostics.expert_side)")
    size = suite_size(suite)
    stop = size if stop is None else int(stop)
    if stop is None:
        raise ValueError(f"suite {suite!r} is unbounded; give stop")
    cats = tuple(categories) if categories else CATEGORIES.get((suite, axis))
    if not cats:
        raise ValueError(f"no categories known for suite {suite!r} and axis {axis!r}; give categories "
                         f"(known: {sorted(CATEGORIES)})")
    key, measure_cat, _ = MEASURES[axis]
    j = STYLE_AXES.index(axis)
    styles = []
    for v in (-1.0, 0.0, 1.0):
        s = np.zeros(len(STYLE_AXES))
        s[j] = v
        styles.append(s)
    expert = SamplingExpert(budget=budget, seed=0)
    values, deviation, indices = [], [], []
    for i in range(int(start), stop):
        scene = get_scene(suite, i)
        if scene.category not in cats:
            continue
        start_state, goal, obst, mask, occ, has_map = ego_conditioning(scene)
        results = expert.plan_styles(float(start_state[0]), float(start_state[1]), goal, obst[mask],
                                     occ if has_map else None, styles, rng_seed=i)
        gids = CrowdSim(scene, SimConfig()).observation().pedestrian_group_ids
        plans = [r.modes[0].traj_full[:, :2] for r in results]
        row = [scene_measures(p[None], obst, mask, measure_cat, gids).get(key) for p in plans]
        if any(v is None for v in row):
            continue
        values.append(row)
        deviation.append(float(np.linalg.norm(plans[0] - plans[2], axis=-1).max()))
        indices.append(i)
    return {"axis": axis, "suite": suite, "measure": key, "indices": indices,
            "values": np.asarray(values, dtype=float).reshape(-1, 3), "deviation": np.asarray(deviation)}


def summary(result: dict) -> str:
    v, dev = result["values"], result["deviation"]
    n = len(v)
    if n == 0:
        return f"{result['suite']} {result['axis']}: no matching scenes"
    sign = MEASURES[result["axis"]][2]
    right_way = float(np.mean(sign * (v[:, 2] - v[:, 0]) > 0.1))
    return (f"{result['suite']}, axis {result['axis']}, {n} scenes: {result['measure']} at -1 / 0 / +1 = "
            f"{v[:, 0].mean():.3f} / {v[:, 1].mean():.3f} / {v[:, 2].mean():.3f}; plans -1 vs +1 differ by "
            f"> {RESPONSE_M} m in {np.mean(dev > RESPONSE_M):.0%} of the scenes (median {np.median(dev):.2f} m); "
            f"the measure moves > 0.1 the right way in {right_way:.0%}")


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--axis", required=True, choices=sorted(MEASURES))
    ap.add_argument("--suite", default="geometric_100")
    ap.add_argument("--start", type=int, default=0)
    ap.add_argument("--stop", type=int, default=None)
    ap.add_argument("--categories", nargs="*", default=None)
    ap.add_argument("--budget", default="default")
    a = ap.parse_args(argv)
    print(summary(axis_response(a.axis, a.suite, a.start, a.stop, a.categories, a.budget)))


if __name__ == "__main__":
    main()

"""Does the pass label decide the expert's passing side?  A data check for the pass axis.

    python -m bench.diagnostics.expert_side --suite geometric_100               # 21 / 22 head-on scenes
    python -m bench.diagnostics.expert_side --suite training --start 200000 --stop 206000 --goal-ahead 45
    python -m bench.diagnostics.expert_side --suite training_encounters --stop 80
    python -m bench.diagnostics.expert_side --suite geometric_100 --encounter ahead    # overtaking: 1 / 11

For every scene with an oncoming pedestrian (ego ``vx < -0.05``; with ``--encounter
ahead``, a pedestrian ahead walking the robot's way, an overtaking) the sampling
expert plans the scene at pass = +1 and at pass = -1 (other axes 0); the passing
side of each best plan is the sign of ``(p - q) . l`` at the closest approach to
the nearest such pedestrian (``l`` its left normal, +1 = the right-hand
convention; :func:`bench.diagnostics.openloop.passing_side`).  A scene *flips*
when the side is > 0 at +1 and < 0 at -1.  A model can only learn the axis from
scenes where the expert's plan flips.

Scene filters: ``--categories`` (default: the head-on, or overtaking, categories of
each suite) and ``--goal-ahead DEG`` (keep scenes whose goal bearing is within DEG
of the robot's heading).
"""

from __future__ import annotations

import argparse
import math
from typing import Optional, Sequence

import numpy as np

from bench.diagnostics.openloop import ENCOUNTERS

#: Head-on categories per suite (used when ``categories`` is not given).
HEAD_ON = {"geometric": ("passing",), "geometric_100": ("passing",), "training": ("oncoming", "overtake"),
           "training_encounters": ("head_on",)}
#: Overtaking categories per suite (``encounter="ahead"``).
OVERTAKING = {"geometric": ("overtaking",), "geometric_100": ("overtaking",), "training": ("overtake",),
              "training_encounters": ("overtake",)}


def side_flips(suite: str, start: int = 0, stop: Optional[int] = None, categories: Optional[Sequence[str]] = None,
               goal_ahead_deg: Optional[float] = None, budget: str = "default", encounter: str = "oncoming") -> dict:
    """Expert passing sides at pass = +1 and -1 on the matching scenes of ``suite[start:stop]``, against the
    nearest oncoming pedestrian (``encounter="oncoming"``) or the nearest one ahead walking the robot's way
    (``"ahead"``)."""
    from envs.scenarios import get_scene, suite_size
    from planners.sogudiff.conditioning import ego_conditioning
    from planners.sogudiff.expert.sampling import SamplingExpert
    from bench.diagnostics.openloop import passing_side

    size = suite_size(suite)
    stop = size if stop is None else int(stop)
    if stop is None:
        raise ValueError(f"suite {suite!r} is unbounded; give stop")
    if encounter not in ENCOUNTERS:
        raise ValueError(f"encounter = {encounter!r}; allowed: {list(ENCOUNTERS)}")
    known = HEAD_ON if encounter == "oncoming" else OVERTAKING
    cats = tuple(categories) if categories else known.get(suite)
    if not cats:
        raise ValueError(f"no {encounter} categories known for suite {suite!r}; give categories (known: {known})")
    expert = SamplingExpert(budget=budget, seed=0)
    styles = [np.array([0.0, 1.0, 0.0, 0.0]), np.array([0.0, -1.0, 0.0, 0.0])]
    plus, minus = [], []
    for i in range(int(start), stop):
        scene = get_scene(suite, i)
        if scene.category not in cats:
            continue
        if goal_ahead_deg is not None and abs(math.atan2(scene.goal[1], scene.goal[0])) > math.radians(goal_ahead_deg):
            continue
        start_state, goal, obst, mask, occ, has_map = ego_conditioning(scene)
        results = expert.plan_styles(float(start_state[0]), float(start_state[1]), goal, obst[mask],
                                     occ if has_map else None, styles, rng_seed=i)
        sides = [passing_side(r.modes[0].traj_full[None, :, :2], obst, mask, encounter) for r in results]
        if sides[0] is None or sides[1] is None:
            continue  # no such pedestrian in the ego frame
        plus.append(sides[0])
        minus.append(sides[1])
    plus, minus = np.asarray(plus), np.asarray(minus)
    flips = int(np.sum((plus > 0) & (minus < 0)))
    return {"suite": suite, "scenes": int(plus.size), "flips": flips,
            "mean_side_plus": float(plus.mean()) if plus.size else float("nan"),
            "mean_side_minus": float(minus.mean()) if minus.size else float("nan")}


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--suite", default="geometric_100")
    p.add_argument("--start", type=int, default=0)
    p.add_argument("--stop", type=int, default=None)
    p.add_argument("--categories", nargs="*", default=None)
    p.add_argument("--goal-ahead", type=float, default=None, help="degrees")
    p.add_argument("--encounter", default="oncoming", choices=ENCOUNTERS,
                   help="oncoming: head-on passing; ahead: overtaking a pedestrian walking the robot's way")
    args = p.parse_args(argv)
    r = side_flips(args.suite, args.start, args.stop, args.categories, args.goal_ahead, encounter=args.encounter)
    kind = "head-on" if args.encounter == "oncoming" else "overtaking"
    print(f"{r['suite']}: the expert's side flips between pass +1 and -1 in {r['flips']} / {r['scenes']} {kind} "
          f"scenes (mean side {r['mean_side_plus']:+.3f} at +1, {r['mean_side_minus']:+.3f} at -1)")


if __name__ == "__main__":
    main()

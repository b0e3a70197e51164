"""Render one episode of a planner on one scene as a GIF.

    python -m bench.gif --suite geometric --index 0 --planner straight --out results/gifs/geometric_0.gif
    python -m bench.gif --suite geometric_100 --index 44 --planner sogudiff_expert --set style.pass=-1

``--planner`` names a file of ``conf/planner``; ``--set key=value`` overrides its keys.
"""

from __future__ import annotations

import argparse
from pathlib import Path


def load_planner(name: str, overrides: list[str]):
    from hydra import compose, initialize_config_module
    from hydra.utils import instantiate

    with initialize_config_module(config_module="conf", version_base="1.3"):
        cfg = compose(config_name="evaluate", overrides=[f"planner={name}"] + [f"planner.{o}" for o in overrides])
    return instantiate(cfg.planner, _convert_="all")


def main(argv=None) -> Path:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--suite", default="geometric")
    p.add_argument("--index", type=int, default=0)
    p.add_argument("--planner", default="straight")
    p.add_argument("--set", dest="overrides", action="append", default=[], help="planner override key=value")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--fps", type=int, default=8)
    p.add_argument("--out", default=None)
    args = p.parse_args(argv)

    from bench.runner import run_episodes
    from envs.render import render_episode_gif
    from envs.scenarios import get_scene

    scene = get_scene(args.suite, args.index)
    planner = load_planner(args.planner, args.overrides)
    plans = []
    original_act = planner.act

    def act(obs):  # record the planner's plan at every step when it exposes one
        out = original_act(obs)
        plans.append(planner.last_plan())
        return out

    planner.act = act
    planner.supports_batch = False
    (log, metrics), = run_episodes(planner, [scene], base_seed=args.seed)
    out = Path(args.out or f"results/gifs/{args.suite}_{args.index}_{args.planner}.gif")
    out.parent.mkdir(parents=True, exist_ok=True)
    render_episode_gif(log, out, scene=scene, fps=args.fps, plans=plans if any(x is not None for x in plans) else None)
    print(f"{args.planner} on {args.suite}[{args.index}]: {log.outcome.value} after {log.global_time:.2f} s "
          f"(MeanD {metrics['mean_d']:.2f} m) -> {out}")
    return out


if __name__ == "__main__":
    main()

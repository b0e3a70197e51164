"""Speed benchmarks, printed as tables of medians (never asserted in unit tests).

    python -m bench.perf env          # ORCA step, env step + observation, env steps/s
    python -m bench.perf vecenv       # SyncVectorEnv vs the vectorised CrowdNavVectorEnv at 1-64 scenes
    python -m bench.perf rl           # DS-RNN / HEIGHT / NaviSTAR: parameters, forward, PPO update
    python -m bench.perf overhead     # evaluator overhead only (ORCA baseline) and the 500-episode job
    python -m bench.perf joblib       # SFM + ORCA multirun: basic launcher vs joblib on 2 processes
    python -m bench.perf sogudiff     # one SoGuDiff planning step, per stage; act_batch vs act
    python -m bench.perf value        # CADRL / LSTM-RL / SARL / RGL: one lookahead step; act_batch vs act
    python -m bench.perf escape       # SoGuDiff escape fallback (8 escape projections) vs one projection
    python -m bench.perf scenes       # training-scene generation and the report's bootstrap aggregation
    python -m bench.perf refill       # SoGuDiff lockstep batches refilled as episodes end vs whole batches
    python -m bench.perf replay       # eth_ucy recorded crowds (replay, orca_seeded) vs ORCA crowds of their size
    python -m bench.perf all

Three more benchmarks are commands of their own, each with its ``--help``:

    python -m bench.perf.sampler      # latency of one guided sample (backends, widths, DDIM steps)
    python -m bench.perf.projection   # the feasibility projection on random 30-slot problems
    python -m bench.perf.sicnav       # one SICNav solve

Each figure is a median over repeats; ratios compare against a baseline measured
in the same process, because the machines are noisy.
"""

from __future__ import annotations

import argparse
import importlib

# section name -> (module of bench.perf, function): a section's module is imported only when it runs
SECTIONS = {
    "env": ("env", "bench_env"), "overhead": ("env", "bench_overhead"), "joblib": ("env", "bench_joblib"),
    "scenes": ("env", "bench_scenes"), "sogudiff": ("sogudiff", "bench_sogudiff"),
    "escape": ("sogudiff", "bench_escape"), "refill": ("sogudiff", "bench_refill"), "value": ("value", "bench_value"),
    "replay": ("replay", "bench_replay"), "vecenv": ("env", "bench_vector_env"), "rl": ("rl", "bench_rl"),
}


def section(name: str):
    """The function that runs speed section ``name``."""
    module, fn = SECTIONS[name]
    return getattr(importlib.import_module(f"bench.perf.{module}"), fn)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(prog="python -m bench.perf", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("section", choices=sorted(SECTIONS) + ["all"])
    args = parser.parse_args(argv)
    names = sorted(SECTIONS) if args.section == "all" else [args.section]
    for name in names:
        section(name)()


"""Is a SoGuDiff variant equivalent to the reference one, style point by style point?

    python -m bench.diagnostics.equivalence REFERENCE_DIR CANDIDATE_DIR [--out FILE.md] [--n-boot 10000]

Both directories hold the evaluator's job folders of the same style points on the same suite (same scenes,
same seeds), e.g. ``planner=sogudiff`` and ``planner=sogudiff_fast`` over neutral and each axis at +-1.
For every style vector found in both and every metric of Table II (SR, TR, CR, MeanD, PSB, TCR, PCR, GSR,
the goal-circling diagnostic Circ.), it prints the reference value with its 95 % scene-bootstrap interval
(:func:`bench.metrics.aggregate`), the candidate's value, and whether the candidate lies inside that
interval.  A second table checks each axis's direction: the sign of (metric at +1) - (metric at -1) for
the axis's own metric (prox: MeanD, pass: PSB, yield: TCR, group: GSR) in both.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pandas as pd

from bench.metrics import aggregate
from bench.report import load_results
from bench.store import STYLE_COLUMNS
from planners.base import STYLE_AXES

METRICS = ("sr", "tr", "cr", "mean_d", "psb", "tcr", "pcr", "gsr", "circ")
NAMES = {"sr": "SR", "tr": "TR", "cr": "CR", "mean_d": "MeanD", "psb": "PSB", "tcr": "TCR", "pcr": "PCR",
         "gsr": "GSR", "circ": "Circ."}
#: each axis's own metric (the one Table II reads its effect from)
AXIS_METRIC = {"prox": "mean_d", "pass": "psb", "yield": "tcr", "group": "gsr"}


def _style_name(style: tuple) -> str:
    active = [f"{a} {v:+g}" for a, v in zip(STYLE_AXES, style) if abs(v) > 1e-9]
    return ", ".join(active) or "neutral"


def _aggregate(df: pd.DataFrame, n_boot: int) -> pd.DataFrame:
    df = df.copy()
    df[STYLE_COLUMNS] = df[STYLE_COLUMNS].round(6)
    out = aggregate(df, STYLE_COLUMNS, n_boot=n_boot)
    return out.set_index(STYLE_COLUMNS)


def compare(reference: pd.DataFrame, candidate: pd.DataFrame, n_boot: int = 10000) -> tuple[list, list]:
    """``(rows, directions)``: per common style and metric ``(style, metric, ref, lo, hi, cand, inside)``;
    per axis ``(axis, metric, ref difference, candidate difference, same sign)``."""
    ref, cand = _aggregate(reference, n_boot), _aggregate(candidate, n_boot)
    common = [s for s in ref.index if s in cand.index]
    if not common:
        raise ValueError("no style vector is in both result sets; run the same style points on the same suite")
    rows = []
    for style in common:
        for m in METRICS:
            if m not in ref.columns:
                continue
            r, lo, hi, c = (float(ref.loc[style, m]), float(ref.loc[style, f"{m}_lo"]),
                            float(ref.loc[style, f"{m}_hi"]), float(cand.loc[style, m]))
            inside = bool(np.isnan(r) and np.isnan(c)) or bool(lo - 1e-9 <= c <= hi + 1e-9)
            rows.append((_style_name(style), NAMES[m], r, lo, hi, c, inside))
    directions = []
    for i, axis in enumerate(STYLE_AXES):
        plus, minus = [0.0] * 4, [0.0] * 4
        plus[i], minus[i] = 1.0, -1.0
        plus, minus = tuple(plus), tuple(minus)
        if all(s in common for s in (plus, minus)):
            m = AXIS_METRIC[axis]
            dr = float(ref.loc[plus, m] - ref.loc[minus, m])
            dc = float(cand.loc[plus, m] - cand.loc[minus, m])
            directions.append((axis, NAMES[m], dr, dc, bool(np.sign(dr) == np.sign(dc))))
    return rows, directions


def markdown(rows: list, directions: list, ref_name: str, cand_name: str) -> str:
    lines = [f"| style | metric | {ref_name} (95 % interval) | {cand_name} | inside |", "|---|---|---|---|---|"]
    for style, m, r, lo, hi, c, inside in rows:
        lines.append(f"| {style} | {m} | {r:.3f} [{lo:.3f}, {hi:.3f}] | {c:.3f} | {'yes' if inside else '**no**'} |")
    n_in = sum(r[-1] for r in rows)
    lines += ["", f"{n_in} of {len(rows)} (style, metric) cells of {cand_name} inside {ref_name}'s 95 % interval.",
              "", f"| axis | metric | {ref_name}: (+1) - (-1) | {cand_name}: (+1) - (-1) | same direction |",
              "|---|---|---|---|---|"]
    for axis, m, dr, dc, same in directions:
        lines.append(f"| {axis} | {m} | {dr:+.3f} | {dc:+.3f} | {'yes' if same else '**no**'} |")
    return "\n".join(lines)


def main(argv=None) -> None:
    p = argparse.ArgumentParser(prog="python -m bench.diagnostics.equivalence", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("reference")
    p.add_argument("candidate")
    p.add_argument("--n-boot", type=int, default=10000)
    p.add_argument("--out", default=None, help="also write the tables to this Markdown file")
    args = p.parse_args(argv)
    for d in (args.reference, args.candidate):
        if not Path(d).is_dir():
            raise SystemExit(f"results directory {d!r} does not exist")
    rows, directions = compare(load_results(args.reference), load_results(args.candidate), args.n_boot)
    text = markdown(rows, directions, Path(args.reference).name, Path(args.candidate).name)
    print(text)
    if args.out:
        Path(args.out).write_text(text + "\n")


if __name__ == "__main__":
    main()

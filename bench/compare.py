"""Paired comparisons of two planners on the scenes both ran.

Two rows of a results table (two ``planner_label`` values) are compared episode
by episode: an episode of A is paired with the episode of B on the same
(suite, index, seed), so scene difficulty cancels out of every difference.

* Each metric (:data:`COMPARE_METRICS`, scaled as in :func:`bench.metrics.aggregate`:
  rates in percent of all episodes, an error a failure; TTG and PL over successes,
  the other metrics over episodes without an error) gives the mean of the per-pair
  differences A - B over the pairs where both values are defined, with a 95 %
  **paired bootstrap percentile interval**: the common pairs are resampled with
  replacement and the mean difference recomputed, the interval is the 2.5th and
  97.5th percentile of those means.
* Success gives the **exact McNemar test**: among the discordant pairs, ``a_only``
  (A succeeded, B did not) and ``b_only`` (B succeeded, A did not), under the null
  of equal success probabilities ``a_only`` ~ Binomial(a_only + b_only, 1/2); the
  two-sided p-value is that of :func:`scipy.stats.binomtest`
  (``min(1, 2 P(X <= min(a_only, b_only)))``), 1 when no pair is discordant.

Used by the results page (every row against a reference row) and by
``python -m bench.report <dir> --compare A B``.
"""

from __future__ import annotations

from typing import Optional, Sequence

import numpy as np
import pandas as pd

from bench.metrics import AGGREGATE_METRICS, OUTCOME_METRICS

PAIR_KEY = ["suite", "index", "seed"]
COMPARE_METRICS = ["sr", "tr", "cr", "er", "ttg", "pl", "mean_d", "psi"]


def episode_values(df: pd.DataFrame, metrics: Sequence[str] = COMPARE_METRICS) -> pd.DataFrame:
    """Per-episode values of aggregated metrics, on the scale and with the exclusions of
    :func:`bench.metrics.aggregate` (NaN where a metric is not defined for the episode)."""
    success = df["success"].to_numpy(dtype=np.float64)
    is_error = np.nan_to_num(df["error"].to_numpy(dtype=np.float64), nan=0.0) != 0.0
    out = {}
    for m in metrics:
        if m not in AGGREGATE_METRICS:
            raise ValueError(f"{m!r} is not an aggregated metric; choose from {list(AGGREGATE_METRICS)}")
        col, scale, success_only = AGGREGATE_METRICS[m]
        v = df[col].to_numpy(dtype=np.float64) * scale
        if success_only:
            v = np.where(success == 1.0, v, np.nan)
        if m not in OUTCOME_METRICS:
            v = np.where(is_error, np.nan, v)
        out[m] = v
    return pd.DataFrame(out, index=df.index)


def _rows_of(df: pd.DataFrame, label: str, by: str) -> pd.DataFrame:
    rows = df[df[by].astype(str) == str(label)]
    if rows.empty:
        raise ValueError(f"no rows with {by} = {label!r}; available: {sorted(df[by].astype(str).unique())}")
    dup = rows.duplicated(PAIR_KEY)
    if dup.any():
        first = rows.loc[dup, PAIR_KEY].iloc[0].tolist()
        raise ValueError(f"{by} = {label!r} has several episodes on (suite, index, seed) = {first}; a paired "
                         f"comparison needs one episode per scene (are two configurations sharing a label?)")
    return rows


def mcnemar_exact(a_only: int, b_only: int) -> float:
    """Two-sided exact McNemar p-value from the discordant counts (binomial test of a_only of
    a_only + b_only at 1/2); 1.0 when there is no discordant pair."""
    from scipy.stats import binomtest

    n = int(a_only) + int(b_only)
    return 1.0 if n == 0 else float(binomtest(int(a_only), n, 0.5, alternative="two-sided").pvalue)


def paired_comparison(df: pd.DataFrame, a: str, b: str, by: str = "planner_label",
                      metrics: Sequence[str] = COMPARE_METRICS, n_boot: int = 10000, seed: int = 0) -> dict:
    """Compare rows ``a`` and ``b`` of column ``by`` on their common (suite, index, seed) episodes.

    Returns ``{"a", "b", "n_common", "a_only", "b_only", "mcnemar_p", "metrics": DataFrame}``; the frame
    has one row per metric: ``metric, n_pairs, mean_a, mean_b, diff, lo, hi`` (``diff`` = mean of A - B
    over the ``n_pairs`` pairs where both are defined; ``lo``/``hi`` its paired bootstrap 95 % percentile
    interval, resampling the common episodes with a generator seeded by ``seed``).  Raises ValueError
    when a label is missing or the two share no episode.
    """
    if int(n_boot) < 1:
        raise ValueError(f"n_boot must be >= 1, got {n_boot!r}")
    ra, rb = _rows_of(df, a, by), _rows_of(df, b, by)
    key = lambda r: pd.MultiIndex.from_frame(r[PAIR_KEY].astype(str))  # noqa: E731
    ka, kb = key(ra), key(rb)
    common = ka.intersection(kb).sort_values()
    if len(common) == 0:
        raise ValueError(f"{a!r} and {b!r} share no (suite, index, seed) episode")
    va = episode_values(ra, metrics).set_axis(ka).loc[common].to_numpy()
    vb = episode_values(rb, metrics).set_axis(kb).loc[common].to_numpy()
    success_a = ra["success"].to_numpy(dtype=np.float64)[ka.get_indexer(common)] == 1.0
    success_b = rb["success"].to_numpy(dtype=np.float64)[kb.get_indexer(common)] == 1.0
    a_only, b_only = int((success_a & ~success_b).sum()), int((success_b & ~success_a).sum())

    defined = np.isfinite(va) & np.isfinite(vb)
    diff = np.where(defined, va - vb, 0.0)
    n_pairs = defined.sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean_diff = diff.sum(axis=0) / n_pairs
        mean_a = np.where(defined, va, 0.0).sum(axis=0) / n_pairs
        mean_b = np.where(defined, vb, 0.0).sum(axis=0) / n_pairs
    lo, hi = paired_bootstrap_ci(diff, defined, int(n_boot), np.random.default_rng(int(seed)))
    table = pd.DataFrame({"metric": list(metrics), "n_pairs": n_pairs.astype(int), "mean_a": mean_a,
                          "mean_b": mean_b, "diff": mean_diff, "lo": lo, "hi": hi})
    return {"a": str(a), "b": str(b), "n_common": int(len(common)), "a_only": a_only, "b_only": b_only,
            "mcnemar_p": mcnemar_exact(a_only, b_only), "metrics": table}


def paired_bootstrap_ci(diff: np.ndarray, defined: np.ndarray, n_boot: int, rng: np.random.Generator,
                        level: float = 95.0, chunk: int = 2000) -> tuple[np.ndarray, np.ndarray]:
    """Percentile interval of the mean paired difference per column of ``diff`` (pairs x metrics).

    A resample draws the pairs with replacement (as counts per pair) and takes the mean of the defined
    differences in it; resamples without a defined pair are left out; NaN when none has one."""
    n, m = diff.shape
    stats = np.empty((n_boot, m))
    d = np.where(defined, diff, 0.0)
    c = defined.astype(np.float64)
    for start in range(0, n_boot, chunk):
        k = min(chunk, n_boot - start)
        draws = rng.integers(0, n, size=(k, n)) + (np.arange(k) * n)[:, None]
        w = np.bincount(draws.ravel(), minlength=k * n).reshape(k, n).astype(np.float64)
        with np.errstate(invalid="ignore", divide="ignore"):
            stats[start:start + k] = (w @ d) / (w @ c)
    tail = (100.0 - level) / 2.0
    out = np.full((2, m), np.nan)
    ok = np.isfinite(stats).any(axis=0)
    if ok.any():
        out[:, ok] = np.nanpercentile(stats[:, ok], [tail, 100.0 - tail], axis=0)
    return out[0], out[1]


def comparison_against(df: pd.DataFrame, reference: Optional[str] = None, by: str = "planner_label",
                       labels: Optional[Sequence[str]] = None, metrics: Sequence[str] = COMPARE_METRICS,
                       n_boot: int = 10000, seed: int = 0) -> pd.DataFrame:
    """Every label (default: all in the order of ``df``'s first appearance) against ``reference``
    (default: the first label): one row per other label with ``n_common``, ``a_only``, ``b_only``,
    ``mcnemar_p`` and ``<m>``, ``<m>_lo``, ``<m>_hi`` (the paired difference label - reference).
    A label that shares no episode with the reference gets a row of NaN with ``n_common`` 0."""
    labels = list(labels) if labels is not None else list(pd.unique(df[by].astype(str)))
    if not labels:
        raise ValueError("no labels to compare")
    reference = labels[0] if reference is None else str(reference)
    rows = []
    for label in labels:
        if label == reference:
            continue
        row = {"label": label, "reference": reference}
        try:
            res = paired_comparison(df, label, reference, by=by, metrics=metrics, n_boot=n_boot, seed=seed)
        except ValueError as exc:
            if "share no" not in str(exc):
                raise
            row.update(n_common=0, a_only=0, b_only=0, mcnemar_p=np.nan)
            row.update({f"{m}{s}": np.nan for m in metrics for s in ("", "_lo", "_hi")})
        else:
            row.update(n_common=res["n_common"], a_only=res["a_only"], b_only=res["b_only"],
                       mcnemar_p=res["mcnemar_p"])
            for r in res["metrics"].itertuples():
                row[r.metric], row[f"{r.metric}_lo"], row[f"{r.metric}_hi"] = r.diff, r.lo, r.hi
        rows.append(row)
    return pd.DataFrame(rows, columns=["label", "reference", "n_common", "a_only", "b_only", "mcnemar_p"]
                        + [f"{m}{s}" for m in metrics for s in ("", "_lo", "_hi")])


def format_comparison(result: dict, decimals: Optional[dict] = None) -> str:
    """The result of :func:`paired_comparison` as a plain-text table (one line per metric) and the McNemar line."""
    decimals = decimals or {}
    a, b = result["a"], result["b"]
    lines = [f"{a} vs {b}: {result['n_common']} common episodes (suite, index, seed); "
             f"difference = {a} - {b}, paired bootstrap 95 % percentile interval",
             f"{'metric':<8} {'pairs':>6} {'A':>10} {'B':>10} {'A - B':>10}  95 % interval"]

    def f(x, d):
        return "nan" if not np.isfinite(x) else f"{x:.{d}f}"

    for r in result["metrics"].itertuples():
        d = decimals.get(r.metric, 2)
        lines.append(f"{r.metric:<8} {r.n_pairs:>6d} {f(r.mean_a, d):>10} {f(r.mean_b, d):>10} {f(r.diff, d):>10}  "
                     f"[{f(r.lo, d)}, {f(r.hi, d)}]")
    lines.append(f"success, exact McNemar: {result['a_only']} episodes only {a} succeeded, {result['b_only']} only "
                 f"{b} succeeded; two-sided p = {result['mcnemar_p']:.4g}")
    return "\n".join(lines) + "\n"

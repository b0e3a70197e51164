"""Tables and figures from a results directory.

A results directory holds one or more job output directories, found
recursively, each with ``episodes.parquet`` (one row per episode, written by the
evaluator) and ``config.yaml``.  From them this module builds

* Table I (:func:`comparison_table`): SR/TR/CR, TTG, PL, MeanD, PSI per planner;
* Table II (:func:`style_table`): SR/TR/CR, MeanD, PSB, TCR, PCR, GSR per planner and style;
* a per-category breakdown (:func:`category_table`, the geometric suite's five categories);
* the TTG-vs-PSI Pareto plot (:func:`pareto_plot`) and trajectory-distribution
  figures from per-episode ``.npz`` logs (:func:`trajectory_distribution_plot`),

as Markdown, LaTeX (booktabs) and CSV.  Every number comes from
:func:`bench.metrics.aggregate` (means with 95 % scene-bootstrap CIs).  The results
page ``index.html`` (:mod:`bench.report_page`) shows them all with the episodes behind them.

Usage: ``python -m bench.report <results_dir> [--out DIR]``; ``--compare A B`` prints the paired
comparison of two planner labels (:mod:`bench.compare`) instead.
"""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path
from typing import Iterable, Optional, Sequence

import numpy as np
import pandas as pd

from bench.metrics import AGGREGATE_METRICS, DIAGNOSTIC_COLUMNS, METRIC_COLUMNS, SOCIAL_METRICS, aggregate
from bench.store import REQUIRED_COLUMNS, STYLE_COLUMNS, read_job  # noqa: F401 (REQUIRED_COLUMNS re-exported)
#: Columns a results file must have (the schema is bench.store's); the optional ones are filled in when missing:
#: OPTIONAL_COLUMNS maps each optional column of bench.store.EPISODE_COLUMNS to its default.
OPTIONAL_COLUMNS = {"category": "", **{c: np.nan for c in STYLE_COLUMNS}, **{c: np.nan for c in DIAGNOSTIC_COLUMNS},
                    "error_message": "", "git_commit": "",
                    "job_dir": "", "faults": 0, "fault_message": ""}
DUPLICATE_KEY = ["config_hash", "suite", "index", "seed"]

#: Display name, decimals and unit of every aggregated metric.
METRIC_DISPLAY = {
    "sr": ("SR (%)", 1), "tr": ("TR (%)", 1), "cr": ("CR (%)", 1), "er": ("ER (%)", 1),
    "cr_agent": ("CR agent (%)", 1), "cr_map": ("CR map (%)", 1),
    "ttg": ("TTG (s)", 2), "pl": ("PL (m)", 2), "mean_d": ("MeanD (m)", 2),
    "psi": ("PSI (%)", 2), "psb": ("PSB", 3), "tcr": ("TCR (%)", 2), "pcr": ("PCR (%)", 2), "gsr": ("GSR (%)", 2),
    "latency_median_ms": ("Latency med. (ms)", 1), "latency_p95_ms": ("Latency p95 (ms)", 1),
    "num_steps": ("Steps", 1),
    "circ": ("Circ. (%)", 1),
}
KEY_DISPLAY = {"planner_label": "Planner", "planner": "Planner", "suite": "Suite", "category": "Category",
               "style_prox": "prox", "style_pass": "pass", "style_yield": "yield", "style_group": "group"}
#: Which way is better, for the comparison and category tables.
BEST_DIRECTION = {"sr": "max", "tr": "min", "cr": "min", "er": "min", "ttg": "min", "pl": "min", "mean_d": "max",
                  "psi": "min"}

COMPARISON_METRICS = ["sr", "tr", "cr", "er", "ttg", "pl", "mean_d", "psi"]
STYLE_METRICS = ["sr", "tr", "cr", "er", "mean_d", "psb", "tcr", "pcr", "gsr", "circ"]
CATEGORY_METRICS = ["sr", "tr", "cr", "er", "ttg", "mean_d", "psi", "psb", "tcr", "pcr", "gsr"]


# --- loading ---------------------------------------------------------------------------------
def load_results(root) -> pd.DataFrame:
    """Concatenate the rows of every job directory under ``root`` (recursively): each directory holding an
    ``episodes.parquet`` or an ``episodes.journal`` (the rows of a job killed before its last rewrite).

    Each job is read as the store reads it on a rerun (:func:`bench.store.read_job`:
    every column of the schema of the kind it should have, :data:`REQUIRED_COLUMNS`
    present and, when a ``store.json`` is beside it, every row carrying its
    ``config_hash``); a file that cannot be read or fails raises ValueError naming
    the file and the first mismatch.
    Missing optional columns are filled (:data:`OPTIONAL_COLUMNS`: category "",
    style NaN, faults 0, ...); a ``source_dir`` column holds the directory each
    row was read from (where its ``logs/`` live even if the results were moved).
    Rows repeating (config_hash, suite, index, seed) are dropped, the first kept
    in path order: silently where the copies agree on the outcome, the step count
    and every metric (the same episode stored by two runs of one artefact, e.g.
    Fig. 3's and Fig. 5's neutral), with a warning where they disagree.
    """
    root = Path(root)
    if not root.is_dir():
        raise ValueError(f"results directory {str(root)!r} does not exist or is not a directory")
    job_dirs = sorted({p.parent for pattern in ("episodes.parquet", "episodes.journal") for p in root.rglob(pattern)})
    if not job_dirs:
        raise ValueError(f"no episodes.parquet found under {str(root)!r}")
    frames = []
    for job_dir in job_dirs:
        frame = read_job(job_dir).copy()
        for col, default in OPTIONAL_COLUMNS.items():
            if col not in frame.columns:
                frame[col] = default
        frame["source_dir"] = str(job_dir)
        if len(frame):
            frames.append(frame)
    if not frames:
        raise ValueError(f"every episodes.parquet under {str(root)!r} is empty")
    df = pd.concat(frames, ignore_index=True)
    for col in STYLE_COLUMNS + METRIC_COLUMNS + DIAGNOSTIC_COLUMNS + ["faults"]:
        df[col] = pd.to_numeric(df[col], errors="coerce").astype(np.float64)
    dup = df.duplicated(subset=DUPLICATE_KEY, keep="first")
    if dup.any():
        # timings (latency) differ between two computations of one episode; its outcome and metrics must not
        same = list(dict.fromkeys(["outcome", "num_steps"]
                                  + [c for c in METRIC_COLUMNS if not c.startswith("latency")]))
        copies = df[df.duplicated(subset=DUPLICATE_KEY, keep=False)]
        disagree = int((copies.astype({"outcome": str}).groupby(DUPLICATE_KEY)[same]
                        .nunique(dropna=False) > 1).any(axis=1).sum())
        if disagree:
            warnings.warn(f"load_results: dropped {int(dup.sum())} duplicate episode row(s) (same {DUPLICATE_KEY}) "
                          f"under {root}; the copies of {disagree} episode(s) disagree in outcome or metrics",
                          stacklevel=2)
        df = df[~dup].reset_index(drop=True)
    return df


# --- tables ----------------------------------------------------------------------------------
def _suite_filter(df: pd.DataFrame, suite: Optional[str]) -> tuple[pd.DataFrame, list[str]]:
    """Rows of ``suite`` (all when None) and the extra key ["suite"] when several suites remain."""
    if suite is not None:
        suites = sorted(df["suite"].astype(str).unique())
        if suite not in suites:
            raise ValueError(f"suite {suite!r} not in the results; available: {suites}")
        df = df[df["suite"] == suite]
    return df, (["suite"] if df["suite"].nunique() > 1 else [])


def _table(df: pd.DataFrame, keys: list[str], metrics: list[str], best: dict, title: str,
           n_boot: int, seed: int) -> pd.DataFrame:
    table = aggregate(df, keys, n_boot=n_boot, seed=seed)
    # best marks are ranked within each suite (several suites share one table)
    table.attrs.update(keys=list(keys), metrics=list(metrics), best=dict(best), title=title,
                       best_within=[k for k in keys if k == "suite"])
    return table


def comparison_table(df: pd.DataFrame, suite: Optional[str] = None, n_boot: int = 10000,
                     seed: int = 0) -> pd.DataFrame:
    """Table I (baseline comparison): SR/TR/CR/ER, TTG, PL, MeanD, PSI per ``planner_label``.

    ``suite`` selects one suite (the paper's is ``random_crowd``); with None and
    several suites present, rows are per (suite, planner_label).  The result is
    the :func:`bench.metrics.aggregate` frame; its ``attrs`` name the displayed
    keys, metrics and best directions for :func:`to_markdown` / :func:`to_latex`.
    """
    df, extra = _suite_filter(df, suite)
    best = {m: BEST_DIRECTION[m] for m in COMPARISON_METRICS if m in BEST_DIRECTION}
    return _table(df, extra + ["planner_label"], COMPARISON_METRICS, best,
                  "Comparison with baselines (Table I)", n_boot, seed)


def style_table(df: pd.DataFrame, suite: Optional[str] = None, n_boot: int = 10000, seed: int = 0) -> pd.DataFrame:
    """Table II (style control): SR/TR/CR/ER, MeanD, PSB, TCR, PCR, GSR per planner_label and style vector.

    No best marks: which value is "better" depends on the requested style.
    """
    df, extra = _suite_filter(df, suite)
    table = _table(df, extra + ["planner_label"] + STYLE_COLUMNS, STYLE_METRICS, {},
                   "Style control (Table II)", n_boot, seed)
    table.attrs["nonzero"] = True
    return table


def category_table(df: pd.DataFrame, suite: Optional[str] = None, n_boot: int = 10000,
                   seed: int = 0) -> pd.DataFrame:
    """Per-category breakdown (the geometric suite's group / yield / pass / overtake / corridor) per planner_label."""
    df, extra = _suite_filter(df, suite)
    best = {m: BEST_DIRECTION[m] for m in CATEGORY_METRICS if m in BEST_DIRECTION}
    table = _table(df, extra + ["category", "planner_label"], CATEGORY_METRICS, best,
                   "Per-category breakdown", n_boot, seed)
    table.attrs["best_within"] = extra + ["category"]
    return table


# --- formatting ------------------------------------------------------------------------------
def _layout(table: pd.DataFrame, keys, metrics) -> tuple[list[str], list[str]]:
    """Key and metric columns: given, else from ``table.attrs``, else inferred (m with m_lo and m_hi)."""
    if metrics is None:
        metrics = table.attrs.get("metrics") or [c for c in table.columns
                                                 if f"{c}_lo" in table.columns and f"{c}_hi" in table.columns]
    if keys is None:
        keys = table.attrs.get("keys")
        if keys is None:
            derived = {f"{m}{s}" for m in AGGREGATE_METRICS for s in ("", "_lo", "_hi")}
            keys = [c for c in table.columns if c not in derived and not c.startswith("n_")]
    for c in list(keys) + list(metrics):
        if c not in table.columns:
            raise ValueError(f"table has no column {c!r}; columns: {list(table.columns)}")
    return list(keys), list(metrics)


def _decimals(metric: str) -> int:
    return METRIC_DISPLAY.get(metric, (metric, 2))[1]


def _fmt(value, decimals: int) -> str:
    if value is None or not np.isfinite(value):
        return "–"
    out = f"{value:.{decimals}f}"
    return "0" + out[2:] if out.startswith("-0") and float(out) == 0.0 else out


def _fmt_key(col: str, value) -> str:
    if isinstance(value, (float, np.floating)):
        if np.isnan(value):
            return "–"
        if col in STYLE_COLUMNS:
            return f"{value:+g}" if value != 0 else "0"
        return f"{value:g}"
    return str(value)


def _ranks(table: pd.DataFrame, metric: str, direction: str, within: list[str]) -> np.ndarray:
    """0 for the best displayed value, 1 for the second best, -1 otherwise (ties share a rank)."""
    if direction not in ("max", "min"):
        raise ValueError(f"best[{metric!r}] must be 'max' or 'min', got {direction!r}")
    values = np.round(table[metric].to_numpy(dtype=np.float64), _decimals(metric))
    ranks = np.full(len(table), -1)
    groups = table.groupby(within, dropna=False, sort=False).indices.values() if within else [np.arange(len(table))]
    for idx in groups:
        idx = np.asarray(idx)
        vals = values[idx]
        distinct = np.unique(vals[np.isfinite(vals)])
        if distinct.size < 2:  # nothing to single out
            continue
        order = distinct[::-1] if direction == "max" else distinct
        for rank, v in enumerate(order[:2]):
            ranks[idx[vals == v]] = rank
    return ranks


def best_ranks(table: pd.DataFrame) -> dict[str, np.ndarray]:
    """Per metric of the table's ``attrs["best"]``: 0 for the best displayed value, 1 for the second best,
    -1 otherwise (the marks of :func:`to_markdown` and :func:`to_latex`)."""
    within = [k for k in table.attrs.get("best_within", []) if k in table.columns]
    return {m: _ranks(table, m, d, within) for m, d in table.attrs.get("best", {}).items()}


def _cells(table: pd.DataFrame, metric: str, ci: bool) -> list[str]:
    d = _decimals(metric)
    out = []
    for v, lo, hi in zip(table[metric], table[f"{metric}_lo"], table[f"{metric}_hi"]):
        cell = _fmt(v, d)
        if ci and np.isfinite(v) and np.isfinite(lo) and np.isfinite(hi):
            cell = (cell, f"[{_fmt(lo, d)}, {_fmt(hi, d)}]")
        out.append(cell)
    return out


def to_markdown(table: pd.DataFrame, keys: Optional[Sequence[str]] = None, metrics: Optional[Sequence[str]] = None,
                best: Optional[dict] = None, ci: bool = True, counts: bool = True) -> str:
    """A GitHub Markdown table; a cell reads ``95.2 [93.1, 97.0]`` (mean [95 % CI]), the best in bold.

    ``counts`` adds the numbers of episodes, of errors and of episodes in which the
    planner recovered from faults of its own (when the table has ``n_faults``), and, for a table whose
    ``attrs["nonzero"]`` is set (Table II), the numbers of scenes where each social
    metric is nonzero as one column ``a/b/c/d/e`` (PSI/PSB/TCR/PCR/GSR).
    """
    keys, metrics = _layout(table, keys, metrics)
    best = table.attrs.get("best", {}) if best is None else best
    within = [k for k in table.attrs.get("best_within", []) if k in table.columns]
    header = [KEY_DISPLAY.get(k, k) for k in keys] + [METRIC_DISPLAY.get(m, (m,))[0] for m in metrics]
    body = [[_fmt_key(k, v) for v in table[k]] for k in keys]
    for m in metrics:
        cells = [c if isinstance(c, str) else f"{c[0]} {c[1]}" for c in _cells(table, m, ci)]
        if m in best:
            ranks = _ranks(table, m, best[m], within)
            cells = [f"**{c}**" if r == 0 else c for c, r in zip(cells, ranks)]
        body.append(cells)
    if counts:
        header += ["N", "Errors"]
        body += [[str(int(v)) for v in table["n_episodes"]], [str(int(v)) for v in table["n_errors"]]]
        if "n_faults" in table.columns:
            header.append("Faults")
            body.append([str(int(v)) for v in table["n_faults"]])
        nz_cols = [f"n_nonzero_{m}" for m in SOCIAL_METRICS]
        if table.attrs.get("nonzero") and all(c in table.columns for c in nz_cols):
            header.append("Scenes ≠ 0 (" + "/".join(METRIC_DISPLAY[m][0].split(" (")[0] for m in SOCIAL_METRICS) + ")")
            body.append(["/".join(str(int(v)) for v in r) for r in table[nz_cols].to_numpy()])
    esc = lambda s: str(s).replace("|", "\\|")  # noqa: E731
    lines = ["| " + " | ".join(esc(h) for h in header) + " |",
             "|" + "|".join(":---" if i < len(keys) else "---:" for i in range(len(header))) + "|"]
    for r in range(len(table)):
        lines.append("| " + " | ".join(esc(col[r]) for col in body) + " |")
    return "\n".join(lines) + "\n"


_LATEX_SPECIAL = {"\\": r"\textbackslash{}", "&": r"\&", "%": r"\%", "$": r"\$", "#": r"\#", "_": r"\_",
                  "{": r"\{", "}": r"\}", "~": r"\textasciitilde{}", "^": r"\textasciicircum{}"}


def latex_escape(text: str) -> str:
    return "".join(_LATEX_SPECIAL.get(ch, ch) for ch in str(text))


def to_latex(table: pd.DataFrame, best: Optional[dict] = None, keys: Optional[Sequence[str]] = None,
             metrics: Optional[Sequence[str]] = None, ci: bool = True, caption: Optional[str] = None,
             label: Optional[str] = None) -> str:
    """A booktabs ``tabular`` (in a ``table`` float when ``caption`` is given).

    ``best`` maps a metric to "max" or "min" (default: the table's own); the best
    value of each such column is set in ``\\textbf``, the second best in
    ``\\underline`` (ties share the mark).  The CI follows in ``\\scriptsize``.
    Needs ``\\usepackage{booktabs}``.
    """
    keys, metrics = _layout(table, keys, metrics)
    best = table.attrs.get("best", {}) if best is None else dict(best)
    for m in best:
        if m not in metrics:
            raise ValueError(f"best names {m!r}, which is not a displayed metric of the table ({metrics})")
    within = [k for k in table.attrs.get("best_within", []) if k in table.columns]
    marks = {m: _ranks(table, m, best[m], within) for m in best}
    arrows = {"max": r"$\uparrow$", "min": r"$\downarrow$"}
    header = [latex_escape(KEY_DISPLAY.get(k, k)) for k in keys]
    header += [latex_escape(METRIC_DISPLAY.get(m, (m,))[0]) + (" " + arrows[best[m]] if m in best else "")
               for m in metrics]
    cols = {m: _cells(table, m, ci) for m in metrics}
    lines = []
    if caption is not None:
        lines += [r"\begin{table}[t]", r"\centering", r"\caption{" + latex_escape(caption) + "}"]
        if label:
            lines.append(r"\label{" + label + "}")
    lines += [r"\begin{tabular}{" + "l" * len(keys) + "r" * len(metrics) + "}", r"\toprule",
              " & ".join(header) + r" \\", r"\midrule"]
    for r in range(len(table)):
        row = [latex_escape(_fmt_key(k, table[k].iloc[r])) for k in keys]
        for m in metrics:
            cell = cols[m][r]
            mean, interval = (cell, None) if isinstance(cell, str) else cell
            if m in marks and marks[m][r] == 0:
                mean = r"\textbf{" + mean + "}"
            elif m in marks and marks[m][r] == 1:
                mean = r"\underline{" + mean + "}"
            row.append(mean if interval is None else mean + r" {\scriptsize " + interval + "}")
        lines.append(" & ".join(row) + r" \\")
    lines += [r"\bottomrule", r"\end{tabular}"]
    if caption is not None:
        lines.append(r"\end{table}")
    return "\n".join(lines) + "\n"


def to_csv(table: pd.DataFrame, path) -> Path:
    """Every column of the table (means, CIs, counts) as CSV."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    table.to_csv(path, index=False)
    return path


# --- figures ---------------------------------------------------------------------------------
def _new_figure(size=(6.0, 4.5)):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size)
    FigureCanvasAgg(fig)
    return fig


def save_figure(fig, path, dpi: int = 150) -> list[Path]:
    """Write ``fig`` as ``<path>.png`` and ``<path>.pdf``; the PDF without its creation date, so that
    rebuilding a page from the same rows rewrites byte-identical files (no spurious diffs in the
    committed results)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    out = []
    for ext, kw in ((".png", {"dpi": dpi}), (".pdf", {"metadata": {"CreationDate": None}})):
        target = path.with_suffix(ext)
        fig.savefig(target, bbox_inches="tight", **kw)
        out.append(target)
    return out


def sweep_label(planner: str, rows: pd.DataFrame, sweep_key: str) -> str:
    """Legend entry of one planner's points on the sweep axis: "<planner> (<axis> sweep)" for a curve of
    two or more style values, the row's own label for a single point (e.g. the neutral row of Table I)."""
    if rows[sweep_key].nunique() >= 2:
        return f"{planner} ({KEY_DISPLAY[sweep_key]} sweep)"
    return str(rows["planner_label"].iloc[0])


def _with_errors(label: str, er_values) -> str:
    """A legend entry with the highest ER of its points appended when any episode ended in an error."""
    er = np.asarray(list(er_values), dtype=np.float64)
    er = er[np.isfinite(er)]
    return f"{label} (ER {er.max():.1f}%)" if er.size and er.max() > 0 else label


def pareto_plot(df: pd.DataFrame, path, x: str = "ttg", y: str = "psi", sweep_key: str = "style_prox",
                suite: Optional[str] = None, n_boot: int = 10000, seed: int = 0) -> list[Path]:
    """Efficiency vs. social compliance (default TTG vs. PSI), written as ``path``.png and .pdf.

    Planners without a style (all style columns NaN) are points; for each styled
    planner the rows whose only non-zero style axis is ``sweep_key`` (neutral
    included) form a curve ordered by the style value, each point annotated with
    it.  Styled rows that use another axis are left out.  Whiskers are the 95 %
    CIs on both axes.  A planner whose episodes ended in errors shows its ER in
    the legend (the highest along a curve): errors are failures that neither axis
    sees, since TTG is over successes and PSI leaves the errors' logs out.
    """
    for name, m in (("x", x), ("y", y)):
        if m not in AGGREGATE_METRICS:
            raise ValueError(f"pareto_plot: {name} = {m!r} is not an aggregated metric; choose from "
                             f"{list(AGGREGATE_METRICS)}")
    if sweep_key not in STYLE_COLUMNS:
        raise ValueError(f"pareto_plot: sweep_key = {sweep_key!r} must be one of {STYLE_COLUMNS}")
    df, extra = _suite_filter(df, suite)
    if extra:
        raise ValueError(f"pareto_plot: the results hold several suites {sorted(df['suite'].unique())}; pass suite=")
    agg = aggregate(df, ["planner", "planner_label"] + STYLE_COLUMNS, n_boot=n_boot, seed=seed)
    styles = agg[STYLE_COLUMNS]
    fixed = styles.isna().all(axis=1)
    others = [c for c in STYLE_COLUMNS if c != sweep_key]
    on_sweep = ~fixed & agg[sweep_key].notna() & agg[others].fillna(0.0).eq(0.0).all(axis=1)

    fig = _new_figure()
    ax = fig.add_subplot(1, 1, 1)
    cmap = [f"C{i}" for i in range(10)]
    markers = ("o", "^", "D", "v")  # the 11th fixed planner on reuses a colour with another marker
    sweep_colors = ("k", "0.45", "C3", "C0")  # curves in black / grey first, apart from the points
    k = 0

    def whiskers(rows):
        xe = np.abs(np.stack([rows[x] - rows[f"{x}_lo"], rows[f"{x}_hi"] - rows[x]]).astype(float))
        ye = np.abs(np.stack([rows[y] - rows[f"{y}_lo"], rows[f"{y}_hi"] - rows[y]]).astype(float))
        return np.nan_to_num(xe), np.nan_to_num(ye)

    for _, row in agg[fixed].iterrows():
        if not (np.isfinite(row[x]) and np.isfinite(row[y])):
            continue
        xe, ye = whiskers(agg.loc[[row.name]])
        ax.errorbar([row[x]], [row[y]], xerr=xe, yerr=ye, fmt=markers[(k // 10) % len(markers)],
                    color=cmap[k % 10], capsize=3, label=_with_errors(str(row["planner_label"]), [row["er"]]))
        k += 1
    n_sweeps = 0
    for planner, rows in agg[on_sweep].groupby("planner", sort=True):
        rows = rows.sort_values(sweep_key)
        rows = rows[np.isfinite(rows[x]) & np.isfinite(rows[y])]
        if rows.empty:
            continue
        xe, ye = whiskers(rows)
        color = sweep_colors[n_sweeps % len(sweep_colors)]
        n_sweeps += 1
        ax.errorbar(rows[x], rows[y], xerr=xe, yerr=ye, fmt="-s", color=color, capsize=3,
                    label=_with_errors(sweep_label(planner, rows, sweep_key), rows["er"]))
        for _, r in rows.iterrows():
            ax.annotate(_fmt_key(sweep_key, r[sweep_key]), (r[x], r[y]), textcoords="offset points",
                        xytext=(4, 4), fontsize=7, color=color)
        k += 1
    arrow = {"max": " ↑", "min": " ↓"}
    ax.set_xlabel(METRIC_DISPLAY[x][0] + arrow.get(BEST_DIRECTION.get(x), ""))
    ax.set_ylabel(METRIC_DISPLAY[y][0] + arrow.get(BEST_DIRECTION.get(y), ""))
    suites = sorted(df["suite"].astype(str).unique())
    ax.set_title(f"{METRIC_DISPLAY[x][0]} vs {METRIC_DISPLAY[y][0]} ({', '.join(suites)})", fontsize=9)
    ax.grid(True, alpha=0.3)
    if k:
        ax.legend(fontsize=7, loc="best")
    return save_figure(fig, path)


def episode_log_path(row) -> Path:
    """Where the evaluator stores a row's log: ``<job dir>/logs/<suite>_<index>_<seed>.npz``.

    The job dir is the row's ``source_dir`` (where its parquet was found) when
    present, else its ``job_dir``.
    """
    base = row.get("source_dir") or row.get("job_dir") or ""
    return Path(str(base)) / "logs" / f"{row['suite']}_{int(row['index'])}_{int(row['seed'])}.npz"


def _scene_or_none(suite: str, index: int):
    """The suite's Scene (for its map), or None when the suite cannot rebuild it here (with a warning)."""
    try:
        from envs.scenarios import get_scene

        return get_scene(suite, int(index))
    except Exception as exc:  # an optional underlay: never fail the figure for it
        warnings.warn(f"trajectory plot of {suite} #{index}: scene not rebuilt ({exc}); drawing without map",
                      stacklevel=3)
        return None


def trajectory_distribution_plot(df: pd.DataFrame, path, suite: str, index: int, by: str = "planner_label",
                                 labels: Optional[Iterable[str]] = None) -> list[Path]:
    """Robot paths of one scene (``suite``, ``index``) overlaid across the values of ``by`` (styles, planners).

    Reads the per-episode ``EpisodeLog.save_npz`` files (:func:`episode_log_path`)
    of every matching row (all seeds); rows without a log are skipped.  Returns
    the written PNG and PDF, or [] when no log exists.  Drawing goes through
    ``envs.render.draw_trajectory_distribution(ax, logs, colors=, labels=, scene=)``
    (one colour per ``by`` value; pedestrians drawn only while they are in the scene; the scene
    rebuilt with ``envs.scenarios.get_scene(suite, index)`` for its map, when possible).
    """
    from envs.types import EpisodeLog

    if by not in df.columns:
        raise ValueError(f"trajectory_distribution_plot: by = {by!r} is not a column; columns: {list(df.columns)}")
    rows = df[(df["suite"] == suite) & (df["index"] == index)]
    if labels is not None:
        rows = rows[rows[by].isin(list(labels))]
    logs_by_label: dict[str, list] = {}
    for _, row in rows.sort_values([by, "seed"]).iterrows():
        p = episode_log_path(row)
        if p.is_file():
            logs_by_label.setdefault(str(row[by]), []).append(EpisodeLog.load_npz(p))
    if not logs_by_label:
        return []
    fig = _new_figure((6.0, 5.0))
    ax = fig.add_subplot(1, 1, 1)
    from envs.render import draw_trajectory_distribution

    logs, colors, names = [], [], []
    for k, (label, group) in enumerate(logs_by_label.items()):
        logs += group
        colors += [f"C{k % 10}"] * len(group)
        names += [label] * len(group)
    draw_trajectory_distribution(ax, logs, colors=colors, labels=names, scene=_scene_or_none(suite, index))
    category = str(rows["category"].iloc[0]) if "category" in rows and len(rows) else ""
    ax.set_title(f"{suite} #{index}" + (f" ({category})" if category else ""), fontsize=9)
    return save_figure(fig, path)


def _trajectory_scenes(df: pd.DataFrame, per_suite: int = 5) -> list[tuple[str, int]]:
    """A few scenes with logs to draw: per suite, the lowest index with a log in each category (at most per_suite)."""
    base = df["source_dir"] if "source_dir" in df.columns else df["job_dir"]
    existing = set()
    for d in base.dropna().astype(str).unique():
        logs = Path(d) / "logs"
        if logs.is_dir():
            existing.update(str(p) for p in logs.glob("*.npz"))
    if not existing:
        return []
    has_log = np.array([str(episode_log_path(r)) in existing for _, r in df.iterrows()], dtype=bool)
    chosen = []
    for suite, sdf in df[has_log].groupby("suite", sort=True):
        firsts = sdf.groupby("category", sort=True, dropna=False)["index"].min()
        chosen += [(str(suite), int(i)) for i in firsts.to_numpy()[:per_suite]]
    return chosen


# --- the whole report ------------------------------------------------------------------------
def write_report(root, out_dir=None, n_boot: int = 10000, seed: int = 0, page: bool = True,
                 reference: Optional[str] = None, max_episodes: int = 24,
                 scenes: Sequence[tuple[str, int]] = (), replay_logs: bool = False) -> dict[str, Path]:
    """Every table (Markdown, LaTeX, CSV) and figure for the results under ``root``.

    Writes into ``out_dir`` (default ``<root>/report``): ``tables/{comparison,style,
    category}.{md,tex,csv}``, ``figures/pareto_ttg_psi_<suite>.{png,pdf}`` per
    suite, ``figures/trajectories_<suite>_<index>.{png,pdf}`` for a few scenes with
    logs, ``report.md`` linking them all and, with ``page``, the results page
    ``index.html`` (:func:`bench.report_page.write_page`: ``reference`` row of the
    paired comparisons, at most ``max_episodes`` episodes per row, side-by-side
    ``scenes``).  With ``replay_logs``, the page's episodes that have no stored log are replayed first
    (:mod:`bench.replay_logs`: a log is kept only where the replay reproduces the stored row).
    Returns name -> path.
    """
    df = load_results(root)
    out = Path(out_dir) if out_dir is not None else Path(root) / "report"
    (out / "tables").mkdir(parents=True, exist_ok=True)
    (out / "figures").mkdir(parents=True, exist_ok=True)
    paths: dict[str, Path] = {}
    sections = []
    tables = {"comparison": comparison_table(df, n_boot=n_boot, seed=seed),
              "style": style_table(df, n_boot=n_boot, seed=seed),
              "category": category_table(df, n_boot=n_boot, seed=seed)}
    for name, table in tables.items():
        md = to_markdown(table)
        (out / "tables" / f"{name}.md").write_text(md)
        (out / "tables" / f"{name}.tex").write_text(to_latex(table, caption=table.attrs["title"],
                                                             label=f"tab:{name}"))
        to_csv(table, out / "tables" / f"{name}.csv")
        for ext in ("md", "tex", "csv"):
            paths[f"{name}_{ext}"] = out / "tables" / f"{name}.{ext}"
        sections.append(f"## {table.attrs['title']}\n\n{md}")
    for suite in sorted(df["suite"].astype(str).unique()):
        png, pdf = pareto_plot(df, out / "figures" / f"pareto_ttg_psi_{suite}", suite=suite, n_boot=n_boot,
                               seed=seed)
        paths[f"pareto_{suite}_png"], paths[f"pareto_{suite}_pdf"] = png, pdf
        sections.append(f"## TTG vs PSI ({suite})\n\n![pareto {suite}](figures/{png.name})\n")
    for suite, index in _trajectory_scenes(df):
        written = trajectory_distribution_plot(df, out / "figures" / f"trajectories_{suite}_{index}", suite, index)
        if written:
            paths[f"trajectories_{suite}_{index}_png"], paths[f"trajectories_{suite}_{index}_pdf"] = written
            sections.append(f"## Trajectories: {suite} #{index}\n\n![{suite} {index}](figures/{written[0].name})\n")
    n_err = int((df["error"].fillna(0) != 0).sum())
    head = (f"# Benchmark report\n\nResults: `{Path(root)}`, {len(df)} episodes "
            f"({n_err} errors), {df['config_hash'].nunique()} configurations. "
            "Cells: mean [95 % scene-bootstrap CI]; SR/TR/CR/ER in percent of all episodes (an episode whose "
            "planner raised is a failure, ER); TTG and PL over successful episodes; the other metrics over the "
            "episodes without an error.\n")
    faults = fault_summary(df)
    if faults:
        sections.append(faults)
    (out / "report.md").write_text(head + "\n" + "\n".join(sections))
    paths["report_md"] = out / "report.md"
    if page and replay_logs:
        replay_shown(df, max_episodes, seed, scenes)
    if page:
        from bench.report_page import write_page

        paths["page_html"], _ = write_page(df, tables, paths, out, root, reference=reference,
                                           max_episodes=max_episodes, n_boot=n_boot, seed=seed, scenes=scenes)
    return paths


def replay_shown(df: pd.DataFrame, max_episodes: int, seed: int = 0,
                 scenes: Sequence[tuple[str, int]] = ()) -> dict:
    """Replay what the page draws and has no log for: the episodes it shows
    (:func:`bench.report_page.choose_episodes` per label) and, for the side-by-side figure of each of their
    scenes and of ``scenes``, every label's first episode (lowest seed) on that scene.  Prints how many
    replayed and which did not reproduce their row.  Returns what :func:`bench.replay_logs.replay_rows`
    returns."""
    from bench.replay_logs import replay_rows
    from bench.report_page import choose_episodes

    shown = [choose_episodes(g, max_episodes, seed) for _, g in df.groupby(df["planner_label"].astype(str))]
    shown = pd.concat(shown) if shown else df.iloc[:0]
    keys = set(zip(shown["suite"].astype(str), shown["index"].astype(int))) | {(str(a), int(b)) for a, b in scenes}
    on_scenes = df[[k in keys for k in zip(df["suite"].astype(str), df["index"].astype(int))]]
    first = on_scenes.sort_values("seed", kind="stable").groupby(["planner_label", "suite", "index"]).head(1)
    wanted = pd.concat([shown, first]).drop_duplicates(["source_dir", "suite", "index", "seed"])
    missing = wanted[[not episode_log_path(r).is_file() for r in wanted.to_dict("records")]]
    result = replay_rows(missing) if len(missing) else {}
    bad = {k: why for k, why in result.items() if why}
    print(f"replayed {len(result)} episode(s) without a log; {len(bad)} did not reproduce their row"
          + "".join(f"\n  {job} #{index}: {why}" for (job, index), why in sorted(bad.items())))
    return result


def fault_summary(df: pd.DataFrame) -> str:
    """A Markdown section listing, per planner label, the episodes that ended in an error or in which the
    planner recovered from faults of its own, with the first message of each kind; "" when there are none.
    ``df`` is a :func:`load_results` frame (its optional columns filled)."""
    err = df["error"].fillna(0) != 0
    faulty = pd.to_numeric(df["faults"], errors="coerce").fillna(0) > 0
    if not (err.any() or faulty.any()):
        return ""
    lines = ["## Errors and planner faults\n", "| Planner | Suite | Errors | First error | Episodes with faults | "
             "Fault steps | First fault |", "|:---|:---|---:|:---|---:|---:|:---|"]

    def first_line(messages: pd.Series) -> str:
        for m in messages.astype(str):
            text = m.strip().splitlines()
            if text:
                return text[-1][:160].replace("|", "\\|")
        return ""

    for (label, suite), g in df[err | faulty].groupby(["planner_label", "suite"], sort=True):
        e, f = g["error"].fillna(0) != 0, pd.to_numeric(g["faults"], errors="coerce").fillna(0)
        lines.append(f"| {label} | {suite} | {int(e.sum())} | {first_line(g.loc[e, 'error_message'])} | "
                     f"{int((f > 0).sum())} | {int(f.sum())} | {first_line(g.loc[f > 0, 'fault_message'])} |")
    return "\n".join(lines) + "\n"


def _scene_arg(text: str) -> tuple[str, int]:
    suite, _, index = text.rpartition(":")
    if not suite or not index.isdigit():
        raise ValueError(f"--scene {text!r}: expected SUITE:INDEX, e.g. random_crowd:12")
    return suite, int(index)


def main(argv: Optional[Sequence[str]] = None) -> int:
    """``python -m bench.report <results_dir> [--out DIR]``: write the report, print where everything went."""
    parser = argparse.ArgumentParser(prog="python -m bench.report", description=__doc__.split("\n")[0])
    parser.add_argument("results_dir", help="directory holding job output dirs with episodes.parquet")
    parser.add_argument("--out", default=None, help="output directory (default: <results_dir>/report)")
    parser.add_argument("--n-boot", type=int, default=10000, help="bootstrap resamples (default 10000)")
    parser.add_argument("--seed", type=int, default=0, help="bootstrap seed (default 0)")
    parser.add_argument("--compare", nargs=2, metavar=("A", "B"), default=None,
                        help="print the paired comparison of planner labels A and B (A - B) and write nothing")
    parser.add_argument("--reference", default=None, help="page: the label every row is compared with "
                        "(default: the first row of the comparison table)")
    parser.add_argument("--max-episodes", type=int, default=24, help="page: episodes shown per row (default 24)")
    parser.add_argument("--scene", action="append", default=[], metavar="SUITE:INDEX",
                        help="page: a scene whose side-by-side figure is shown (repeatable)")
    parser.add_argument("--no-page", action="store_true", help="do not write index.html")
    parser.add_argument("--replay-logs", action="store_true",
                        help="page: replay the shown episodes that have no stored log (bench.replay_logs)")
    args = parser.parse_args(argv)
    try:
        if args.compare:
            from bench.compare import format_comparison, paired_comparison

            result = paired_comparison(load_results(args.results_dir), *args.compare, n_boot=args.n_boot,
                                       seed=args.seed)
            print(format_comparison(result, {m: d for m, (_, d) in METRIC_DISPLAY.items()}), end="")
            return 0
        scenes = [_scene_arg(s) for s in args.scene]
        paths = write_report(args.results_dir, args.out, n_boot=args.n_boot, seed=args.seed, page=not args.no_page,
                             reference=args.reference, max_episodes=args.max_episodes, scenes=scenes,
                             replay_logs=args.replay_logs)
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    width = max(len(k) for k in paths)
    for name, p in paths.items():
        print(f"{name:<{width}}  {p}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

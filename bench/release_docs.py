"""``docs/results.md``: the results page of the canonical set, generated from its stored rows, never edited.

For each artefact of ``conf/release.yaml`` the page gives its status against the plan (episodes stored in its
folder against the expanded plan), the machines and wall time its ``MANIFEST.yaml`` records, and the tables
its ``tables:`` names as :mod:`bench.report` computes them (means with 95 % scene-bootstrap intervals).  An
artefact that is still partial is shown with its partial numbers and says so.  Also draws the figures that
pool two artefacts (Fig. 4: SoGuDiff's prox sweep with Table I's rows).
"""

from __future__ import annotations

import os
from pathlib import Path

import pandas as pd

from bench import report
from bench.release import MANIFEST, Artefact, progress, read_manifest

def pooled_frame(artefact: Artefact, root: Path) -> pd.DataFrame:
    """The artefact's rows and those of the artefacts it pools with (rows of one config counted once)."""
    frames = [report.load_results(root / name) for name in [artefact.name, *artefact.pool_with]
              if any((root / name).rglob("episodes.parquet"))]
    df = pd.concat(frames, ignore_index=True)
    return df.drop_duplicates(subset=report.DUPLICATE_KEY, keep="first").reset_index(drop=True)


def pooled_pareto(artefact: Artefact, root: Path) -> list[Path]:
    """TTG vs PSI of the artefact pooled with ``pool_with`` (Fig. 4), per suite, in ``<artefact>/report/figures``."""
    df = pooled_frame(artefact, root)
    out = root / artefact.name / "report" / "figures"
    paths = []
    for suite in sorted(df["suite"].astype(str).unique()):
        paths += report.pareto_plot(df, out / f"pareto_pooled_{suite}", suite=suite)
    return paths


def _rel(path: Path, start: Path) -> str:
    return Path(os.path.relpath(path, start)).as_posix()


def _machines(manifest: dict) -> str:
    seen = []
    for s in manifest.get("sessions", []):
        m = s.get("machine") or {}
        text = f"{m.get('cpu', '?')} ({m.get('cores', '?')} cores, {'/'.join(m.get('isa', [])) or 'no AVX2'})"
        if text not in seen:
            seen.append(text)
    return "; ".join(seen) or "not recorded"


def _minutes(seconds) -> str:
    return f"{float(seconds) / 60:.0f} min" if seconds else "not recorded"


def release_time(manifest: dict) -> str:
    """The release time a manifest records, as "at least" where its sessions do not account for every stored
    episode (sessions from before each one recorded the episodes it added, or releases killed before they kept
    any record): the recorded time is then a lower bound."""
    text = _minutes(manifest.get("wall_time_s"))
    added = [s.get("episodes_added") for s in manifest.get("sessions", [])]
    covered = all(a is not None for a in added) and sum(added) >= int(manifest.get("episodes") or 0)
    return text if covered or text == "not recorded" else f"at least {text}"


def status_text(stored: int, planned: int) -> str:
    return "complete" if planned and stored >= planned else ("partial" if stored else "not started")


def artefact_section(artefact: Artefact, root: Path, docs_dir: Path, counts: tuple[int, int],
                     n_boot: int = 10000) -> str:
    folder = root / artefact.name
    manifest = read_manifest(folder) or {}
    stored, planned = counts
    lines = [f"## {artefact.name}: {artefact.title}", ""]
    if not stored:
        lines += [f"Not started ({planned:,} episode{'s' if planned != 1 else ''} planned): "
                  f"`python -m bench.release --only {artefact.name}`.", ""]
        return "\n".join(lines)
    status = status_text(stored, planned)
    where = (f"; [manifest]({_rel(folder / MANIFEST, docs_dir)}) (commands, commits, checkpoint hashes, rows per "
             f"job)" if manifest else "")
    spent = (f"{release_time(manifest)} of release time on {_machines(manifest)}" if manifest
             else "no release session has finished this artefact yet")
    lines.append(f"{stored:,} of {planned:,} planned episodes stored (**{status}**); {spent}{where}.")
    if status != "complete":
        lines.append("The numbers below are over the episodes stored so far and will move as the rest is run.")
    lines.append("")
    df = pooled_frame(artefact, root) if artefact.pool_with else report.load_results(folder)
    for kind in artefact.tables:
        builder = {"comparison": report.comparison_table, "style": report.style_table,
                   "category": report.category_table}[kind]
        lines += [report.to_markdown(builder(df, n_boot=n_boot)), ""]
    figures = sorted(folder.rglob("report/figures/*.png"))
    wanted = [p for p in figures if p.stem.startswith(("fig_sweep", "fig_compose", "pareto_pooled"))]
    if artefact.name == "table1":
        wanted = [p for p in figures if p.stem.startswith("pareto_ttg_psi")]
    for p in wanted:
        lines += [f"![{artefact.name} {p.stem}]({_rel(p, docs_dir)})", ""]
    return "\n".join(lines)


def readme_block(artefact: Artefact, root: Path, base: Path) -> str:
    """The README's table of an artefact with a ``readme_table``: SR/TR/CR/ER, TTG, PL, MeanD, PSI per listed
    planner label (means over the stored rows), beside the paper's row; a label without stored rows is
    left out and named in a line under the table.  A style artefact's table is :func:`style_readme_block`."""
    if "style" in artefact.tables:
        return style_readme_block(artefact, root, base)
    from bench.metrics import aggregate

    df = report.load_results(root / artefact.name)
    agg = aggregate(df, ["planner_label"], n_boot=1).set_index("planner_label")  # means; intervals: results page
    lines = ["| planner | SR/TR/CR/ER (%) | TTG (s) | PL (m) | MeanD (m) | PSI (%) | paper SR/TR/CR, TTG, PL, MeanD, "
             "PSI |", "|---|---|---|---|---|---|---|"]
    missing = []
    for row in artefact.readme_table:
        if row["label"] not in agg.index:
            missing.append(row["name"])
            continue
        a = agg.loc[row["label"]]
        rates = "/".join(f"{a[m]:.1f}" for m in ("sr", "tr", "cr", "er"))
        lines.append(f"| {row['name']} | {rates} | {a['ttg']:.2f} | {a['pl']:.2f} | {a['mean_d']:.2f} | "
                     f"{a['psi']:.2f} | {row.get('paper', '-')} |")
    manifest = read_manifest(root / artefact.name) or {}
    lines += ["", f"{len(df):,} episodes, {manifest.get('status', 'not generated')} "
              f"([manifest]({_rel(root / artefact.name / MANIFEST, base)}))."]
    if missing:
        lines.append(f"No stored rows yet: {', '.join(missing)}.")
    return "\n".join(lines)


def _style_cell(a) -> str:
    rates = "/".join(f"{a[m]:.1f}" for m in ("sr", "tr", "cr"))
    return f"{rates}, {a['mean_d']:.2f}, {a['psb']:+.3f}, {a['tcr']:.2f}, {a['pcr']:.2f}, {a['gsr']:.2f}"


def style_readme_block(artefact: Artefact, root: Path, base: Path) -> str:
    """The README's table of a style artefact (Table II): per listed label, SR/TR/CR, MeanD, PSB, TCR, PCR, GSR
    (means over the stored rows) of each artefact of ``readme_columns`` (default: its own rows), one column
    each, beside the paper's row.  A label without stored rows in a column's artefact shows "-" there."""
    from bench.metrics import aggregate

    columns = artefact.readme_columns or [{"artefact": artefact.name, "heading": "ours"}]
    aggs, counts = [], []
    for col in columns:
        folder = root / col["artefact"]
        df = report.load_results(folder) if any(folder.rglob("episodes.parquet")) else None
        aggs.append(None if df is None else aggregate(df, ["planner_label"], n_boot=1).set_index("planner_label"))
        manifest = read_manifest(folder) or {}
        counts.append(f"{col['artefact']}: {0 if df is None else len(df):,} episodes, "
                      f"{manifest.get('status', 'not generated')} ([manifest]({_rel(folder / MANIFEST, base)}))")
    lines = ["Each cell: SR/TR/CR (%), MeanD (m), PSB, TCR (%), PCR (%), GSR (%); in bold, the paper's metric of the "
             "axis.", "",
             "| style | " + " | ".join(c["heading"] for c in columns) + " | paper |",
             "|---|" + "---|" * len(columns) + "---|"]
    for row in artefact.readme_table:
        cells = [_style_cell(a.loc[row["label"]]) if a is not None and row["label"] in a.index else "-"
                 for a in aggs]
        lines.append(f"| {row['name']} | " + " | ".join(cells) + f" | {row.get('paper', '-')} |")
    lines += ["", "; ".join(counts) + "."]
    return "\n".join(lines)


README_BEGIN = "<!-- bench.release {name}: generated from the canonical set, do not edit -->"
README_END = "<!-- end bench.release {name} -->"


def update_readme(artefacts: list[Artefact], root: Path, readme: Path) -> Path:
    """Replace each generated block of the README (between its two marker lines) with the artefact's table; a
    README without the markers of an artefact is left as it is for that artefact."""
    text = Path(readme).read_text()
    for a in artefacts:
        begin, end = README_BEGIN.format(name=a.name), README_END.format(name=a.name)
        if not a.readme_table or begin not in text or end not in text or not read_manifest(root / a.name):
            continue
        head, rest = text.split(begin, 1)
        _, tail = rest.split(end, 1)
        text = f"{head}{begin}\n{readme_block(a, root, Path(readme).resolve().parent)}\n{end}{tail}"
    Path(readme).write_text(text)
    return Path(readme)


def write_results_page(artefacts: list[Artefact], root: Path, path: Path, n_boot: int = 10000) -> Path:
    """Write the page for every artefact of the plan (those not started yet are listed with their plan)."""
    path = Path(path).resolve()
    docs_dir = path.parent
    head = ["# Results: the canonical set", "",
            "Generated by `python -m bench.release` (or `python -m bench.release --docs-only`) from the rows "
            f"under `{_rel(root, Path.cwd())}/`; do not edit by hand. Cells: mean [95 % scene-bootstrap CI]; "
            "SR/TR/CR/ER in percent of all episodes (an episode whose planner raised is a failure), TTG and PL "
            "over successes, the other metrics over the episodes without an error. Metric definitions: "
            "[metrics.md](metrics.md); how to read the tables: [results-notes.md](results-notes.md). Release time: "
            "the wall time of the release sessions each manifest records; \"at least\" where those sessions do not "
            "account for every stored episode (sessions that kept no record of the episodes they added).", "",
            "| artefact | status | episodes | release time |", "|:---|:---|---:|---:|"]
    sections = []
    for a in artefacts:
        manifest = read_manifest(root / a.name) or {}
        counts = progress(a, root)
        head.append(f"| {a.name} | {status_text(*counts)} | {counts[0]:,} / {counts[1]:,} | "
                    f"{release_time(manifest)} |")
        sections.append(artefact_section(a, root, docs_dir, counts, n_boot=n_boot))
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(head) + "\n\n" + "\n".join(sections))
    return path

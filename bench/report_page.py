"""The results page of a sweep: ``report/index.html``, one static HTML file with its images beside it.

Built by :func:`bench.report.write_report` from the same table frames it writes as CSV, so every cell
of the page is a cell of ``tables/*.csv``.  The page needs no server and loads nothing from outside
``report/`` (no CDN, no web font, no external URL); sorting a table by clicking a column header is a
few lines of inline JavaScript.  Sections:

* the comparison, style and per-category tables: each cell the mean over the episodes with its 95 %
  scene-bootstrap interval on a second line (and on hover), ER beside SR/TR/CR;
* the Pareto plot(s) and the trajectory figures that :mod:`bench.report` drew;
* paired comparisons of every row against a reference row (:mod:`bench.compare`: mean difference with a
  paired bootstrap 95 % interval over the common episodes, exact McNemar test for success);
* per planner label, the episodes behind the numbers: its failures first (errors, collisions,
  timeouts), then a seeded sample of successes, at most ``max_episodes`` in all; each a thumbnail of the
  trajectory that opens the episode's GIF, both drawn from the stored episode log
  (``run.save_logs=true``) and only for the episodes shown (:mod:`bench.episode_media`; an image newer
  than its log is reused), and a link to the side-by-side figure of its scene (every label's path on that
  scene); an error shows its traceback.  ``episodes/failures.csv`` lists every failure, shown or not;
* the provenance of every job (:mod:`bench.provenance`).
"""

from __future__ import annotations

import hashlib
import html
import re
import time
from pathlib import Path
from typing import Optional, Sequence

import numpy as np
import pandas as pd

from bench.compare import COMPARE_METRICS, comparison_against
from bench.provenance import job_provenance, sweep_command
from bench.report import KEY_DISPLAY, METRIC_DISPLAY, best_ranks, episode_log_path

#: Order in which a planner's failures are shown (an error first: it says most about the planner's code).
FAILURE_ORDER = {"error": 0, "collision": 1, "collision_map": 2, "timeout": 3}
PAGE_NAME = "index.html"

SORT_JS = """
document.querySelectorAll('table.sortable th').forEach(function (th) {
  th.addEventListener('click', function () {
    var table = th.closest('table'), body = table.tBodies[0], col = th.cellIndex;
    var dir = th.dataset.dir === 'asc' ? -1 : 1;
    table.querySelectorAll('th').forEach(function (h) { delete h.dataset.dir; });
    th.dataset.dir = dir === 1 ? 'asc' : 'desc';
    var key = function (row) {
      var c = row.cells[col], v = c.dataset.v;
      return v !== undefined && v !== '' && !isNaN(parseFloat(v)) ? parseFloat(v) : c.textContent.trim();
    };
    Array.from(body.rows).sort(function (a, b) {
      var x = key(a), y = key(b);
      if (typeof x === 'number' && typeof y === 'number') { return dir * (x - y); }
      return dir * String(x).localeCompare(String(y));
    }).forEach(function (row) { body.appendChild(row); });
  });
});
"""

CSS = """
body { font-family: sans-serif; margin: 1.5em; color: #222; max-width: 1500px; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; margin-top: 2em; border-bottom: 1px solid #ccc; }
h3 { font-size: 1.05em; }
table { border-collapse: collapse; font-size: 0.85em; margin: 0.5em 0; }
th, td { border: 1px solid #ddd; padding: 2px 6px; text-align: right; vertical-align: top; }
th { background: #f3f3f3; cursor: pointer; } th.key, td.key { text-align: left; }
th[data-dir=asc]::after { content: " \\25B2"; } th[data-dir=desc]::after { content: " \\25BC"; }
.ci { color: #777; font-size: 0.85em; } .sig { font-weight: bold; } .note { color: #555; font-size: 0.9em; }
.best { font-weight: bold; } .second { text-decoration: underline; }
.gallery { display: flex; flex-wrap: wrap; gap: 8px; }
.card { border: 1px solid #ddd; padding: 4px; width: 170px; font-size: 0.75em; }
.card img { width: 160px; height: 160px; display: block; }
.outcome-success { color: #1f77b4; } .outcome-collision, .outcome-collision_map { color: #d62728; }
.outcome-timeout { color: #9467bd; } .outcome-error { color: #8c564b; }
pre { white-space: pre-wrap; font-size: 0.9em; background: #f7f7f7; padding: 4px; max-height: 20em; overflow: auto; }
nav a { margin-right: 1em; }
figure { display: inline-block; margin: 0.5em; } figure img { max-width: 640px; }
"""


# --- formatting ------------------------------------------------------------------------------
def _esc(text) -> str:
    return html.escape(str(text), quote=True)


def fmt_number(value, decimals: int) -> str:
    """``value`` with ``decimals`` decimals, "–" when missing or not finite, "-0.0" written "0.0"."""
    try:
        value = float(value)
    except (TypeError, ValueError):
        return "–"
    if not np.isfinite(value):
        return "–"
    out = f"{value:.{decimals}f}"
    return out[1:] if out.startswith("-") and float(out) == 0.0 else out


def fmt_key(col: str, value) -> str:
    """A key cell: a style value as ``+1``/``-0.5``/``0``, a missing one "–", anything else as text."""
    if isinstance(value, (float, np.floating)):
        if np.isnan(value):
            return "–"
        if col.startswith("style_"):
            return f"{value:+g}" if value != 0 else "0"
        return f"{value:g}"
    return str(value)


def slug(text: str) -> str:
    """A file- and anchor-safe name for a label: its safe characters and a short hash (labels may differ
    only in characters that are dropped)."""
    base = re.sub(r"[^A-Za-z0-9]+", "_", str(text)).strip("_")[:40] or "x"
    return f"{base}_{hashlib.sha1(str(text).encode()).hexdigest()[:6]}"


def safe_name(text: str) -> str:
    """``text`` with every character but letters, digits, ``.``, ``-`` and ``_`` replaced by ``_`` (a
    ``yaml:<path>`` suite name holds a colon and slashes)."""
    return re.sub(r"[^A-Za-z0-9._-]+", "_", str(text))


def figure_caption(name: str) -> str:
    """A caption for a figure of :func:`bench.report.write_report` from its name (``pareto_<suite>_png``,
    ``trajectories_<suite>_<index>_png``); other names as they are."""
    m = re.fullmatch(r"pareto_(.+)_png", name)
    if m:
        return f"TTG vs PSI, {m.group(1)} (95 % intervals as whiskers)"
    m = re.fullmatch(r"trajectories_(.+)_(\d+)_png", name)
    if m:
        return f"{m.group(1)} #{m.group(2)}: every row's robot paths, all seeds"
    return name


def _rel(path: Path, out: Path) -> str:
    return Path(path).resolve().relative_to(out.resolve()).as_posix()


# --- tables ------------------------------------------------------------------------------------
def table_html(table: pd.DataFrame, name: str, label_links: Optional[dict] = None) -> str:
    """A sortable HTML table of a :mod:`bench.report` table frame: its key columns, each displayed metric
    (mean, and its 95 % interval on a second line and in the cell's title; the best value in bold, the
    second best underlined, as in the Markdown and LaTeX tables) and the counts.  Every cell has ``data-v``
    (the CSV value, for sorting and for checks) and every header ``data-col`` (the CSV column)."""
    keys, metrics = list(table.attrs["keys"]), list(table.attrs["metrics"])
    counts = [c for c in ("n_episodes", "n_errors", "n_faults") if c in table.columns]
    count_names = {"n_episodes": "N", "n_errors": "Errors", "n_faults": "Faults"}
    head = "".join(f'<th class="key" data-col="{_esc(k)}">{_esc(KEY_DISPLAY.get(k, k))}</th>' for k in keys)
    head += "".join(f'<th data-col="{_esc(m)}">{_esc(METRIC_DISPLAY.get(m, (m,))[0])}</th>' for m in metrics)
    head += "".join(f'<th data-col="{c}">{count_names[c]}</th>' for c in counts)
    ranks = best_ranks(table)
    mark = {0: ' class="best"', 1: ' class="second"'}
    rows = []
    for i, (_, r) in enumerate(table.iterrows()):
        cells = []
        for k in keys:
            text = _esc(fmt_key(k, r[k]))
            if k == "planner_label" and label_links and str(r[k]) in label_links:
                text = f'<a href="#{label_links[str(r[k])]}">{text}</a>'
            v = r[k]
            data = repr(float(v)) if isinstance(v, (float, np.floating)) else _esc(v)
            cells.append(f'<td class="key" data-v="{data}">{text}</td>')
        for m in metrics:
            d = METRIC_DISPLAY.get(m, (m, 2))[1]
            v, lo, hi = r[m], r[f"{m}_lo"], r[f"{m}_hi"]
            interval = f"[{fmt_number(lo, d)}, {fmt_number(hi, d)}]" if np.isfinite(lo) and np.isfinite(hi) else ""
            title = f' title="95 % CI {interval}"' if interval else ""
            ci = f'<br><span class="ci">{interval}</span>' if interval else ""
            cls = mark.get(int(ranks[m][i]), "") if m in ranks else ""
            cells.append(f'<td data-v="{float(v)!r}"{cls}{title}>{fmt_number(v, d)}{ci}</td>')
        for c in counts:
            cells.append(f'<td data-v="{int(r[c])}">{int(r[c])}</td>')
        rows.append("<tr>" + "".join(cells) + "</tr>")
    return (f'<table class="sortable" id="table-{_esc(name)}"><thead><tr>{head}</tr></thead>'
            f'<tbody>{"".join(rows)}</tbody></table>')


def comparison_html(comp: pd.DataFrame, label_links: dict) -> str:
    """The paired comparisons against the reference as a sortable table: per metric the difference
    (row - reference) and its paired bootstrap 95 % interval, bold when the interval excludes 0; the
    McNemar columns give the discordant episodes and the exact p-value."""
    metrics = [m for m in COMPARE_METRICS if m in comp.columns]
    head = ('<th class="key">Planner</th><th>Common episodes</th>'
            + "".join(f"<th>Δ {_esc(METRIC_DISPLAY.get(m, (m,))[0])}</th>" for m in metrics)
            + "<th>Only this succeeded</th><th>Only reference succeeded</th><th>McNemar p (exact)</th>")
    rows = []
    for _, r in comp.iterrows():
        label = _esc(r["label"])
        if str(r["label"]) in label_links:
            label = f'<a href="#{label_links[str(r["label"])]}">{label}</a>'
        cells = [f'<td class="key">{label}</td>', f'<td data-v="{int(r["n_common"])}">{int(r["n_common"])}</td>']
        for m in metrics:
            d = METRIC_DISPLAY.get(m, (m, 2))[1]
            v, lo, hi = r[m], r[f"{m}_lo"], r[f"{m}_hi"]
            sig = np.isfinite(lo) and np.isfinite(hi) and (lo > 0 or hi < 0)
            text = fmt_number(v, d) if not np.isfinite(v) or v <= 0 else "+" + fmt_number(v, d)
            cells.append(f'<td data-v="{float(v)!r}"{" class=sig" if sig else ""}>{text}<br>'
                         f'<span class="ci">[{fmt_number(lo, d)}, {fmt_number(hi, d)}]</span></td>')
        p = r["mcnemar_p"]
        cells += [f'<td data-v="{int(r["a_only"])}">{int(r["a_only"])}</td>',
                  f'<td data-v="{int(r["b_only"])}">{int(r["b_only"])}</td>',
                  f'<td data-v="{float(p)!r}"{" class=sig" if np.isfinite(p) and p < 0.05 else ""}>'
                  f'{"–" if not np.isfinite(p) else f"{p:.3g}"}</td>']
        rows.append("<tr>" + "".join(cells) + "</tr>")
    return (f'<table class="sortable" id="table-paired"><thead><tr>{head}</tr></thead>'
            f'<tbody>{"".join(rows)}</tbody></table>')


# --- episodes ----------------------------------------------------------------------------------
def choose_episodes(rows: pd.DataFrame, max_episodes: int, seed: int = 0) -> pd.DataFrame:
    """The episodes shown for one label: failures first (errors, collisions, map collisions, timeouts, each
    by scene), then a sample of successes drawn with a generator seeded by ``seed``, ``max_episodes`` in all."""
    outcome = rows["outcome"].astype(str)
    failed = rows[outcome != "success"].copy()
    failed["_order"] = failed["outcome"].map(FAILURE_ORDER).fillna(len(FAILURE_ORDER))
    failed = failed.sort_values(["_order", "suite", "index", "seed"], kind="stable").drop(columns="_order")
    shown = failed.head(int(max_episodes))
    room = int(max_episodes) - len(shown)
    success = rows[outcome == "success"].sort_values(["suite", "index", "seed"], kind="stable")
    if room > 0 and len(success):
        rng = np.random.default_rng(int(seed))
        pick = np.sort(rng.choice(len(success), size=min(room, len(success)), replace=False))
        shown = pd.concat([shown, success.iloc[pick]])
    return shown


def _fresh(target: Path, source: Path) -> bool:
    return target.is_file() and target.stat().st_mtime >= source.stat().st_mtime


class _Media:
    """Draws (or reuses) the images of the shown episodes and the side-by-side figures of their scenes."""

    def __init__(self, out: Path):
        self.out = out
        self.maps: dict = {}
        self.drawn = 0
        self.reused = 0

    def occupancy(self, log):
        from bench.episode_media import scene_map

        if not log.has_map:
            return None
        key = (log.suite, int(log.index))
        if key not in self.maps:
            self.maps[key] = scene_map(*key)
        return self.maps[key]

    def episode(self, row, label_slug: str) -> Optional[tuple[str, str]]:
        """(thumbnail, GIF) paths relative to the page for one row, or None when it has no log."""
        from bench import episode_media
        from envs.types import EpisodeLog

        log_path = episode_log_path(row)
        if not log_path.is_file():
            return None
        stem = safe_name(f"{row['suite']}_{int(row['index'])}_{int(row['seed'])}")
        png = self.out / "episodes" / label_slug / f"{stem}.png"
        gif = self.out / "episodes" / label_slug / f"{stem}.gif"
        if _fresh(png, log_path) and _fresh(gif, log_path):
            self.reused += 1
        else:
            log = EpisodeLog.load_npz(log_path)
            occ = self.occupancy(log)
            episode_media.thumbnail(log, png, occ)
            episode_media.episode_gif(log, gif, occ, title=f"{row['planner_label']} {row['suite']} #{row['index']}")
            self.drawn += 1
        return _rel(png, self.out), _rel(gif, self.out)

    def scene(self, rows: pd.DataFrame, suite: str, index: int) -> Optional[str]:
        """The side-by-side figure of scene (suite, index): the first stored episode (lowest seed) of every
        label."""
        from bench import episode_media

        logs, labels = [], []
        cols = [c for c in ("planner_label", "suite", "index", "seed", "source_dir", "job_dir") if c in rows.columns]
        for row in rows[cols].sort_values("seed", kind="stable").to_dict("records"):
            if str(row["planner_label"]) in labels:
                continue
            p = episode_log_path(row)
            if p.is_file():
                logs.append(p)
                labels.append(str(row["planner_label"]))
        if not logs:
            return None
        target = self.out / "scenes" / f"{safe_name(suite)}_{int(index)}.png"
        if not (target.is_file() and all(_fresh(target, p) for p in logs)):
            loaded = [episode_media.read_path_log(p) for p in logs]
            episode_media.side_by_side(loaded, labels, target, self.occupancy(loaded[0]), title=f"{suite} #{index}")
            self.drawn += 1
        return _rel(target, self.out)


def _card(row, media: Optional[tuple[str, str]], scene_link: Optional[str]) -> str:
    outcome = str(row["outcome"])
    where = f"{_esc(row['suite'])} #{int(row['index'])}, seed {int(row['seed'])}"
    img = (f'<a href="{_esc(media[1])}" title="open the GIF"><img loading="lazy" src="{_esc(media[0])}" '
           f'alt="{where}"></a>' if media else "")
    facts = [f'<span class="outcome-{_esc(outcome)}">{_esc(outcome)}</span>']
    for m, col in (("ttg", "ttg"), ("mean_d", "mean_d")):
        v = row.get(col)
        if v is not None and np.isfinite(v):
            facts.append(f"{METRIC_DISPLAY[m][0].split(' ')[0]} {fmt_number(v, 2)}")
    body = f"{img}<div>{where}</div><div>{', '.join(facts)}</div>"
    if scene_link:
        body += f'<div><a href="{_esc(scene_link)}">scene, every planner</a></div>'
    if outcome == "error" and str(row.get("error_message", "")).strip():
        body += f'<details><summary>traceback</summary><pre>{_esc(row["error_message"])}</pre></details>'
    faults = row.get("faults")
    if faults is not None and np.isfinite(faults) and faults > 0:
        body += (f'<details><summary>{int(faults)} fault step(s)</summary>'
                 f'<pre>{_esc(row.get("fault_message", ""))}</pre></details>')
    return f'<div class="card">{body}</div>'


def episodes_html(df: pd.DataFrame, labels: Sequence[str], label_links: dict, out: Path, max_episodes: int,
                  seed: int) -> tuple[str, dict, list]:
    """The episodes section, the counts of drawn / reused images and the (suite, index) of the scenes with a
    side-by-side figure; writes ``episodes/failures.csv``."""
    media = _Media(out)
    scene_rows = {k: g for k, g in df.groupby(["suite", "index"], sort=False)}
    scene_links: dict = {}
    parts = []
    failures = df[df["outcome"].astype(str) != "success"]
    fail_csv = out / "episodes" / "failures.csv"
    fail_csv.parent.mkdir(parents=True, exist_ok=True)
    cols = ["planner_label", "suite", "index", "seed", "category", "outcome", "error_message", "source_dir"]
    failures[[c for c in cols if c in failures.columns]].to_csv(fail_csv, index=False)
    any_log = False
    for label in labels:
        rows = df[df["planner_label"].astype(str) == label]
        counts = rows["outcome"].astype(str).value_counts()
        summary = ", ".join(f"{int(n)} {_esc(k)}" for k, n in counts.items())
        shown = choose_episodes(rows, max_episodes, seed)
        cards, with_log = [], 0
        for row in shown.to_dict("records"):
            m = media.episode(row, slug(label))
            with_log += m is not None
            key = (row["suite"], row["index"])
            if key not in scene_links:
                scene_links[key] = media.scene(scene_rows[key], str(key[0]), int(key[1])) if m else None
            cards.append(_card(row, m, scene_links.get(key)))
        hidden = int((rows["outcome"].astype(str) != "success").sum() - (shown["outcome"] != "success").sum())
        more = (f' <span class="note">({hidden} more failures in <a href="{_rel(fail_csv, out)}">'
                f'episodes/failures.csv</a>)</span>' if hidden else "")
        any_log = any_log or with_log > 0
        missing = f' <span class="note">({len(shown) - with_log} shown without a stored episode log)</span>' \
            if with_log < len(shown) else ""
        parts.append(f'<h3 id="{label_links[label]}">{_esc(label)}</h3><p>{len(rows)} episodes: {summary}; '
                     f'shown: {len(shown)}{more}{missing}</p><div class="gallery">{"".join(cards)}</div>')
    note = ("" if any_log else '<p class="note">No episode logs are stored for this sweep, so the episodes are '
            'listed without trajectories; rerun it with <code>run.save_logs=true</code> to see them.</p>')
    drawn_scenes = [k for k, v in scene_links.items() if v]
    return note + "".join(parts), {"drawn": media.drawn, "reused": media.reused}, drawn_scenes


def most_disputed(df: pd.DataFrame, candidates: Sequence[tuple], k: int = 3) -> list[tuple[str, int]]:
    """Up to ``k`` of the ``candidates`` (suite, index) on which the labels' outcomes differ most (the number
    of distinct outcomes, then the number of failures; ties by scene)."""
    if not candidates:
        return []
    cand = pd.DataFrame(list(candidates), columns=["suite", "index"])
    rows = df.merge(cand, on=["suite", "index"])
    stats = rows.groupby(["suite", "index"], sort=True)["outcome"].agg(
        distinct="nunique", failed=lambda o: int((o.astype(str) != "success").sum())).reset_index()
    stats = stats.sort_values(["distinct", "failed", "suite", "index"], ascending=[False, False, True, True],
                              kind="stable")
    return [(str(s), int(i)) for s, i in zip(stats["suite"].head(k), stats["index"].head(k))]


# --- provenance --------------------------------------------------------------------------------
def provenance_html(df: pd.DataFrame, root: Path) -> str:
    """One row per job directory: labels, episodes, config hash, commits, checkpoint, command, machine,
    wall time; "not recorded" where the directory does not hold it."""
    nr = '<span class="note">not recorded</span>'
    command = sweep_command(root)
    head = (f"<p>Sweep command: <code>{_esc(command)}</code></p>" if command else
            f"<p>Sweep command: {nr} (no multirun.yaml)</p>")
    rows = []
    total_wall, n_wall = 0.0, 0
    for job_dir, g in df.groupby("source_dir", sort=True):
        p = job_provenance(job_dir, commits=g["git_commit"].astype(str).unique())
        m = p["machine"]
        machine = _esc(f"{m.get('cpu')}, {m.get('cpus')} CPUs, {m.get('platform')}, Python {m.get('python')}") \
            if isinstance(m, dict) else nr
        if p["wall_s"] is not None:
            total_wall += p["wall_s"]
            n_wall += 1
        ckpt = _esc(p["checkpoint"]) if p["checkpoint"] else "default"
        if p["checkpoint_fingerprint"]:
            ckpt += f" (sha256 {_esc(p['checkpoint_fingerprint'])})"
        try:
            rel = Path(job_dir).resolve().relative_to(root.resolve()).as_posix()
        except ValueError:
            rel = str(job_dir)
        cells = [_esc(rel), _esc(", ".join(sorted(g["planner_label"].astype(str).unique()))), str(len(g)),
                 _esc(p["config_hash"]) if p["config_hash"] else nr, _esc(", ".join(p["commits"])) or nr,
                 ckpt, f"<code>{_esc(p['command'])}</code>" if p["command"] else nr, machine,
                 f"{p['wall_s']:.1f} s ({p['runs']} run(s))" if p["wall_s"] is not None else nr]
        rows.append("<tr>" + "".join(f'<td class="key">{c}</td>' for c in cells) + "</tr>")
    heads = ["Job", "Labels", "Episodes", "Config hash", "Commit", "Checkpoint", "Command", "Machine", "Wall time"]
    wall = (f"<p>Wall time recorded for {n_wall} of {df['source_dir'].nunique()} jobs: {total_wall:.1f} s in all "
            f"(jobs may have run in parallel).</p>" if n_wall else "")
    return (head + wall + '<table class="sortable" id="table-provenance"><thead><tr>'
            + "".join(f'<th class="key">{h}</th>' for h in heads) + "</tr></thead><tbody>" + "".join(rows)
            + "</tbody></table>")


# --- the page ----------------------------------------------------------------------------------
def write_page(df: pd.DataFrame, tables: dict, figures: dict, out, root, reference: Optional[str] = None,
               max_episodes: int = 24, n_boot: int = 10000, seed: int = 0,
               scenes: Sequence[tuple[str, int]] = ()) -> tuple[Path, dict]:
    """Write ``out/index.html`` (and its images under ``out/episodes/`` and ``out/scenes/``).

    ``df``: the :func:`bench.report.load_results` rows; ``tables``: name -> table frame (as written to
    ``out/tables/<name>.csv``); ``figures``: name -> written figure path (PNGs are shown); ``reference``:
    the label every row is compared with (default: the first row of the comparison table); ``scenes``:
    (suite, index) whose side-by-side figure is shown on the page (default: up to three scenes of the
    gallery on which the labels' outcomes differ most; each shown episode links its own).  Returns the
    page's path and a dict with the seconds each part took (``"timings"``) and the numbers of images
    drawn and reused (``"images"``).
    """
    if int(max_episodes) < 0:
        raise ValueError(f"max_episodes must be >= 0, got {max_episodes!r}")
    t0 = time.perf_counter()
    out, root = Path(out), Path(root)
    out.mkdir(parents=True, exist_ok=True)
    comparison = tables["comparison"]
    labels = [str(x) for x in pd.unique(comparison["planner_label"].astype(str))]
    labels += [x for x in pd.unique(df["planner_label"].astype(str)) if x not in labels]
    label_links = {lab: "ep-" + slug(lab) for lab in labels}
    timings = {}
    sections = []

    # tables
    parts = [f"<h2 id=\"tables\">{_esc(comparison.attrs['title'])}</h2>",
             table_html(comparison, "comparison", label_links)]
    style = tables.get("style")
    if style is not None and style[[c for c in style.columns if c.startswith("style_")]].notna().any().any():
        parts += [f"<h2>{_esc(style.attrs['title'])}</h2>",
                  table_html(style, "style", label_links)]
    category = tables.get("category")
    if category is not None and category["category"].astype(str).nunique() > 1:
        parts += [f"<h2 id=\"categories\">{_esc(category.attrs['title'])}</h2>",
                  table_html(category, "category", label_links)]
    sections.append("".join(parts))

    # figures
    figs = [(figure_caption(name), p) for name, p in figures.items() if str(p).endswith(".png")]
    if figs:
        sections.append('<h2 id="figures">Figures</h2>' + "".join(
            f'<figure><a href="{_esc(_rel(p, out))}"><img src="{_esc(_rel(p, out))}" alt="{_esc(cap)}"></a>'
            f'<figcaption>{_esc(cap)}</figcaption></figure>' for cap, p in figs))
    timings["tables_figures_s"] = time.perf_counter() - t0

    # paired comparisons, per suite
    t1 = time.perf_counter()
    ref = str(comparison["planner_label"].iloc[0]) if reference is None else str(reference)
    if ref not in labels:
        raise ValueError(f"reference {ref!r} is not a planner label of the results; available: {labels}")
    parts = [f'<h2 id="paired">Paired comparisons against {_esc(ref)}</h2><p class="note">Each row against '
             f'the reference on the episodes both ran (same suite, index and seed): Δ = row - reference, mean '
             f'over the pairs where both are defined, with its paired bootstrap 95 % percentile interval '
             f'({int(n_boot)} resamples of the common episodes); bold where the interval excludes 0. Success: '
             f'exact McNemar test on the discordant episodes (two-sided binomial test at 1/2). The same table '
             f'for two rows: <code>python -m bench.report {_esc(root)} --compare A B</code>.</p>']
    for suite, sdf in df.groupby("suite", sort=True):
        present = [lab for lab in labels if (sdf["planner_label"].astype(str) == lab).any()]
        if ref not in present or len(present) < 2:
            continue
        comp = comparison_against(sdf, ref, labels=present, n_boot=n_boot, seed=seed)
        parts += [f"<h3>{_esc(suite)}</h3>", comparison_html(comp, label_links)]
    sections.append("".join(parts) if len(parts) > 1 else parts[0] + '<p class="note">No other row shares '
                    'episodes with the reference.</p>')
    timings["paired_s"] = time.perf_counter() - t1

    # episodes and scenes
    t2 = time.perf_counter()
    body, counts, drawn_scenes = episodes_html(df, labels, label_links, out, max_episodes, seed)
    sections.append(f'<h2 id="episodes">Episodes behind the numbers</h2><p class="note">Per row: its failures '
                    f'first, then a sample of successes, at most {int(max_episodes)}. A thumbnail opens the '
                    f'episode\'s GIF; "scene, every planner" shows every row\'s path on that scene.</p>' + body)
    media = _Media(out)
    chosen, missing = [], []
    for suite, index in (scenes or most_disputed(df, drawn_scenes)):
        rows = df[(df["suite"].astype(str) == str(suite)) & (df["index"] == int(index))]
        link = media.scene(rows, str(suite), int(index)) if len(rows) else None
        if link:
            chosen.append(f'<figure><img src="{_esc(link)}" alt="{_esc(suite)} {int(index)}">'
                          f'<figcaption>{_esc(suite)} #{int(index)}</figcaption></figure>')
        else:
            missing.append(f"{_esc(suite)} #{int(index)}")
    if chosen or missing:
        note = (f'<p class="note">No stored episode log for {", ".join(missing)}.</p>' if missing else "")
        sections.append('<h2 id="scenes">Side by side</h2>' + "".join(chosen) + note)
    timings["episodes_s"] = time.perf_counter() - t2
    counts["drawn"] += media.drawn

    # provenance
    t3 = time.perf_counter()
    sections.append('<h2 id="provenance">Provenance</h2>' + provenance_html(df, root))
    timings["provenance_s"] = time.perf_counter() - t3

    n_err = int((df["outcome"].astype(str) == "error").sum())
    body = "".join(sections)
    nav = "".join(f'<a href="#{a}">{t}</a>' for a, t in (
        ("tables", "Tables"), ("categories", "Categories"), ("figures", "Figures"), ("paired", "Paired comparisons"),
        ("episodes", "Episodes"), ("scenes", "Side by side"), ("provenance", "Provenance")) if f'id="{a}"' in body)
    page = (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8"><title>Report: {_esc(root.name)}</title>'
            f'<style>{CSS}</style></head><body><h1>Benchmark report: {_esc(root.name)}</h1>'
            f'<p>{len(df)} episodes ({n_err} errors), {df["config_hash"].nunique()} configurations, '
            f'{df["suite"].nunique()} suite(s). Cells: mean, with the 95 % scene-bootstrap interval below; SR/TR/CR/ER '
            f'in percent of all episodes (an episode whose planner raised is a failure, ER), TTG and PL over '
            f'successes, the other metrics over the episodes without an error. Click a column header to sort. '
            f'Tables as CSV, Markdown and LaTeX in <a href="tables/comparison.csv">tables/</a>.</p>'
            f'<nav>{nav}</nav>' + body
            + f'<script>{SORT_JS}</script></body></html>\n')
    path = out / PAGE_NAME
    path.write_text(page, encoding="utf-8")
    counts["pruned"] = prune_media(out, page)
    timings["total_s"] = time.perf_counter() - t0
    return path, {"timings": timings, "images": counts}


def prune_media(out: Path, page: str) -> int:
    """Delete the images under ``out/episodes`` and ``out/scenes`` that ``page`` does not show; returns their
    number.  Which episodes a page shows depends on its rows, so a page rebuilt after rows were added would
    otherwise leave the images of the episodes it no longer shows beside it (and in a committed results set)."""
    shown = set(re.findall(r'(?:src|href)="([^"]+)"', page))
    pruned = 0
    for folder in (out / "episodes", out / "scenes"):
        if not folder.is_dir():
            continue
        for f in sorted(folder.rglob("*")):
            if f.suffix in (".png", ".gif") and html.escape(_rel(f, out), quote=True) not in shown:
                f.unlink()
                pruned += 1
        for d in sorted((d for d in folder.rglob("*") if d.is_dir()), reverse=True):
            if not any(d.iterdir()):
                d.rmdir()
    return pruned


# --- looking at it -----------------------------------------------------------------------------
BROWSERS = ("chromium", "chromium-browser", "chromium-headless-shell", "google-chrome", "google-chrome-stable")


def find_browser() -> Optional[str]:
    """The first headless-capable Chromium of the system on PATH, or None."""
    import shutil

    return next((shutil.which(b) for b in BROWSERS if shutil.which(b)), None)


def screenshot(page, png, width: int = 1400, height: int = 3000, browser: Optional[str] = None) -> Path:
    """Render ``page`` with headless Chromium (from the file system, as a reader opens it) into ``png``.

    Raises RuntimeError when no browser is found (install the system package, e.g. ``apt-get install
    chromium``) or the browser fails."""
    import subprocess

    browser = browser or find_browser()
    if browser is None:
        raise RuntimeError(f"no headless Chromium on PATH (looked for {', '.join(BROWSERS)}); install the system "
                           f"package (e.g. apt-get install chromium) or open {page} in any browser")
    png = Path(png).resolve()
    png.parent.mkdir(parents=True, exist_ok=True)
    cmd = [browser, "--headless", "--disable-gpu", "--no-sandbox", "--hide-scrollbars",
           f"--window-size={int(width)},{int(height)}", f"--screenshot={png}", Path(page).resolve().as_uri()]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    if done.returncode != 0 or not png.is_file():
        raise RuntimeError(f"{' '.join(cmd)} failed ({done.returncode}): {done.stderr[-2000:]}")
    return png


def main(argv=None) -> int:
    """``python -m bench.report_page <index.html> <out.png> [--width W] [--height H]``: a screenshot."""
    import argparse
    import sys

    parser = argparse.ArgumentParser(prog="python -m bench.report_page",
                                     description="Screenshot a results page with headless Chromium.")
    parser.add_argument("page")
    parser.add_argument("png")
    parser.add_argument("--width", type=int, default=1400)
    parser.add_argument("--height", type=int, default=3000)
    args = parser.parse_args(argv)
    try:
        print(screenshot(args.page, args.png, args.width, args.height))
    except RuntimeError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

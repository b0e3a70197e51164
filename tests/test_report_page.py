"""The results page (bench.report_page) of a tiny sweep: every table cell is the CSV's, every link and
image is a file beside the page, nothing is loaded from outside, the episodes behind the numbers are
there (failures first, tracebacks of errors, GIFs drawn from the logs, capped)."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from PIL import Image

from bench import report as R
from bench.report_page import choose_episodes, find_browser, fmt_key, fmt_number, screenshot
from tests.test_report import fake_rows, tiny_log, write_job

N_BOOT = 200
TRACEBACK = "Traceback (most recent call last):\n  File \"planner.py\", line 3\nRuntimeError: <boom & bust>"


class Page(HTMLParser):
    """The tables (id -> header data-col list, rows of (data-v, text, class) cells), every href/src, the <pre>
    texts."""

    def __init__(self):
        super().__init__()
        self.tables, self.links, self.pres = {}, [], []
        self._table = self._row = self._cell = None
        self._pre = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        for k in ("href", "src"):
            if k in a:
                self.links.append(a[k])
        if tag == "table":
            self._table = self.tables.setdefault(a.get("id"), {"cols": [], "rows": []})
        elif tag == "th" and self._table is not None:
            self._table["cols"].append(a.get("data-col"))
        elif tag == "tr" and self._table is not None:
            self._row = []
        elif tag == "td" and self._row is not None:
            self._cell = [a.get("data-v"), "", a.get("class")]
        elif tag == "br" and self._cell is not None:
            self._cell[1] += "\n"
        elif tag == "pre":
            self._pre = ""

    def handle_endtag(self, tag):
        if tag == "td" and self._cell is not None:
            self._row.append(tuple(self._cell))
            self._cell = None
        elif tag == "tr" and self._row:
            self._table["rows"].append(self._row)
            self._row = None
        elif tag == "table":
            self._table = None
        elif tag == "pre" and self._pre is not None:
            self.pres.append(self._pre)
            self._pre = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell[1] += data
        if self._pre is not None:
            self._pre += data


def with_outcomes(rows, failed: dict):
    """``rows`` with the scenes of ``failed`` (index -> outcome) turned into that outcome."""
    rows = rows.copy()
    for i, outcome in failed.items():
        sel = rows["index"] == i
        rows.loc[sel, ["success", "timeout", "collision", "error"]] = 0.0
        rows.loc[sel, {"timeout": "timeout", "collision": "collision", "error": "error"}[outcome]] = 1.0
        rows.loc[sel, "outcome"] = outcome
        rows.loc[sel, ["ttg", "pl"]] = np.nan
        if outcome == "error":
            rows.loc[sel, "error_message"] = TRACEBACK
    return rows


def make_sweep(root):
    """Three planners on 12 geometric scenes (two categories), one with a style, logs for every episode of
    orca and sfm, errors and collisions among sfm's episodes; a provenance record for orca."""
    orca = write_job(root, "orca", fake_rows("orca", "orca", None, "geometric", 12, 1.0, 0.3))
    sfm = write_job(root, "sfm", with_outcomes(fake_rows("sfm", "sfm", None, "geometric", 12, 1.0, 0.2, seed=1),
                                               {3: "timeout", 5: "error", 8: "collision"}))
    write_job(root, "sogudiff", fake_rows("sogudiff", "sogudiff (prox=-1)", [-1, 0, 0, 0], "geometric", 12, 0.75,
                                          0.1, seed=2))
    for job, dy in ((orca, 0.0), (sfm, 0.4)):
        (job / "logs").mkdir()
        for i in range(12):
            log = tiny_log(dy)
            log.index = i
            log.save_npz(job / "logs" / f"geometric_{i}_0.npz")
    (orca / "store.json").write_text(json.dumps({"config_hash": "orca-geometric", "version": 1}))
    (orca / "runs.jsonl").write_text(json.dumps(
        {"overrides": ["planner=orca", "suite=geometric"], "started": 0.0, "wall_s": 12.5, "episodes_new": 12,
         "commit": "abc123", "checkpoint": None, "checkpoint_fingerprint": None,
         "machine": {"cpu": "Test CPU 9000", "cpus": 2, "platform": "Linux", "python": "3.11"}}) + "\n")
    return root


def build(root, **kw):
    kw = {"max_episodes": 5, "reference": "sfm", **kw}
    paths = R.write_report(root, n_boot=N_BOOT, **kw)
    page = paths["page_html"]
    parser = Page()
    parser.feed(page.read_text(encoding="utf-8"))
    return page, parser


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """The page of :func:`make_sweep`, built once (5 episodes per row, sfm the reference)."""
    root = make_sweep(tmp_path_factory.mktemp("page") / "sweep")
    page, parsed = build(root)
    return root, page, parsed


@pytest.fixture
def sweep(tmp_path):
    return make_sweep(tmp_path / "sweep")


def test_every_table_cell_is_the_csv_cell(built):
    sweep, page, parsed = built
    assert page == sweep / "report" / "index.html"
    checked = 0
    for name in ("comparison", "style", "category"):
        csv = pd.read_csv(sweep / "report" / "tables" / f"{name}.csv")
        table = parsed.tables[f"table-{name}"]
        assert len(table["rows"]) == len(csv) > 0, name
        for r, cells in enumerate(table["rows"]):
            assert len(cells) == len(table["cols"])
            for col, (data_v, text, _) in zip(table["cols"], cells):
                value = csv[col].iloc[r]
                if col in R.METRIC_DISPLAY:
                    d = R.METRIC_DISPLAY[col][1]
                    assert float(data_v) == pytest.approx(value, nan_ok=True, rel=1e-12), (name, r, col)
                    lines = text.split("\n")
                    assert lines[0] == fmt_number(value, d), (name, r, col)
                    lo, hi = csv[f"{col}_lo"].iloc[r], csv[f"{col}_hi"].iloc[r]
                    if np.isfinite(lo):
                        assert lines[1] == f"[{fmt_number(lo, d)}, {fmt_number(hi, d)}]"
                elif col.startswith("n_"):
                    assert int(text) == int(value)
                else:
                    assert text == fmt_key(col, value if not isinstance(value, (int, np.integer)) else str(value))
                checked += 1
    assert checked > 100
    sr = dict(zip(pd.read_csv(sweep / "report" / "tables" / "comparison.csv")["planner_label"],
                  pd.read_csv(sweep / "report" / "tables" / "comparison.csv")["er"]))
    assert sr["sfm"] == pytest.approx(100.0 / 12)  # ER beside SR/TR/CR: one error in 12
    assert "er" in parsed.tables["table-comparison"]["cols"]
    table = parsed.tables["table-comparison"]
    sr = table["cols"].index("sr")
    marks = {row[0][1]: row[sr][2] for row in table["rows"]}  # best bold, second underlined, ties share
    assert marks == {"orca": "best", "sfm": "second", "sogudiff (prox=-1)": "second"}


def test_every_link_resolves_and_nothing_is_external(built):
    sweep, page, parsed = built
    text = page.read_text(encoding="utf-8")
    assert not re.search(r"(?i)(https?|ftp):|//[a-z0-9]", re.sub(r"<pre>.*?</pre>", "", text, flags=re.S))
    anchors = set(re.findall(r'id="([^"]+)"', text))
    files = [link for link in parsed.links if not link.startswith("#")]
    assert len(files) > 30
    for link in parsed.links:
        if link.startswith("#"):
            assert link[1:] in anchors, link
        else:
            assert not Path(link).is_absolute() and ".." not in Path(link).parts, link
            assert (page.parent / link).is_file(), link


def test_episodes_failures_first_tracebacks_and_gifs(built):
    sweep, page, parsed = built
    text = page.read_text(encoding="utf-8")
    sfm = text[text.index('<h3 id="ep-sfm'):]
    sfm = sfm[:sfm.index("<h3", 4)] if "<h3" in sfm[4:] else sfm
    shown = re.findall(r'class="outcome-([a-z_]+)"', sfm)
    assert shown == ["error", "collision", "timeout", "success", "success"]
    assert any("RuntimeError: <boom & bust>" in p for p in parsed.pres)  # escaped in the HTML, intact as text
    assert "&lt;boom &amp; bust&gt;" in text
    gifs = sorted((sweep / "report" / "episodes").rglob("*.gif"))
    assert len(gifs) == 10  # 5 shown for each of the two planners with logs; none for the third
    with Image.open(gifs[0]) as im:
        assert im.n_frames > 5
    assert "(5 shown without a stored episode log)" in text  # sogudiff's episodes are listed without images
    failures = pd.read_csv(sweep / "report" / "episodes" / "failures.csv")
    assert set(failures["outcome"]) == {"error", "collision", "timeout"}
    assert len(failures) == 3 + 3  # sfm's three and sogudiff's three timeouts (9 of 12 succeed)
    scene = sweep / "report" / "scenes" / "geometric_3.png"
    assert scene.is_file() and 'href="scenes/geometric_3.png"' in text


def test_a_rebuild_reuses_the_images_of_unchanged_logs(sweep):
    build(sweep)
    gifs = sorted((sweep / "report" / "episodes").rglob("*.gif"))
    before = {p: p.stat().st_mtime_ns for p in gifs}
    shown = next(p for p in gifs if p.parent.name.startswith("orca_"))
    log = sweep / "orca" / "logs" / f"{shown.stem}.npz"
    build(sweep)
    assert {p: p.stat().st_mtime_ns for p in gifs} == before
    log.touch()  # a newer log is drawn again
    build(sweep)
    changed = [p for p in gifs if p.stat().st_mtime_ns != before[p]]
    assert changed == [shown]


def test_a_rebuild_removes_the_images_it_no_longer_shows(sweep):
    build(sweep)
    episodes = sweep / "report" / "episodes"
    shown = sorted(p for p in episodes.rglob("*") if p.suffix in (".png", ".gif"))
    stale = [episodes / "orca_000000" / "geometric_99_0.gif", episodes / shown[0].parent.name / "old_1_0.png"]
    for p in stale:
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_bytes(b"GIF89a")
    build(sweep)
    assert sorted(p for p in episodes.rglob("*") if p.suffix in (".png", ".gif")) == shown
    assert not (episodes / "orca_000000").exists() and (episodes / "failures.csv").is_file()


def test_paired_comparisons_and_provenance_on_the_page(built):
    sweep, page, parsed = built
    paired = parsed.tables["table-paired"]
    labels = [row[0][1] for row in paired["rows"]]
    assert labels == ["orca", "sogudiff (prox=-1)"]
    orca = paired["rows"][0]
    assert orca[1][1] == "12"  # common episodes
    assert orca[-3][1] == "3" and orca[-2][1] == "0"  # orca alone succeeded on sfm's three failures
    assert float(orca[-1][0]) == pytest.approx(0.25)  # exact McNemar, 3 discordant pairs
    prov = parsed.tables["table-provenance"]
    rows = {r[0][1]: [c[1] for c in r] for r in prov["rows"]}
    assert "Test CPU 9000" in rows["orca"][7] and rows["orca"][8].startswith("12.5 s")
    assert rows["orca"][3] == "orca-geometric" and "planner=orca suite=geometric" in rows["orca"][6]
    assert rows["sfm"][7] == "not recorded" and rows["sfm"][4] == "abc123"
    with pytest.raises(ValueError, match="reference 'nope'"):
        R.write_report(sweep, n_boot=N_BOOT, reference="nope", out_dir=sweep.parent / "other")


def test_choose_episodes_caps_and_samples_with_a_seed():
    rows = with_outcomes(fake_rows("p", "p", None, "random_crowd", 40, 1.0, 0.2), {7: "timeout", 2: "collision"})
    shown = choose_episodes(rows, 6, seed=1)
    assert list(shown["outcome"]) == ["collision", "timeout"] + ["success"] * 4
    assert shown["index"].tolist() == choose_episodes(rows, 6, seed=1)["index"].tolist()
    assert len(choose_episodes(rows, 1)) == 1 and choose_episodes(rows, 1)["outcome"].iloc[0] == "collision"


@pytest.mark.slow
@pytest.mark.skipif(find_browser() is None, reason="no headless Chromium on this system (chromium, "
                                                   "chromium-browser or google-chrome)")
def test_the_page_renders_in_headless_chromium(built, tmp_path):
    _, page, _ = built
    shot = screenshot(page, tmp_path / "page.png", 1400, 2400)
    with Image.open(shot) as im:
        assert im.size == (1400, 2400) and len(set(im.convert("L").getdata())) > 10


def test_screenshot_without_a_browser_says_what_to_do(built, tmp_path, monkeypatch):
    monkeypatch.setenv("PATH", str(tmp_path))
    _, page, _ = built
    with pytest.raises(RuntimeError, match="no headless Chromium"):
        screenshot(page, tmp_path / "x.png")


def test_side_by_side_scenes_chosen_and_given(sweep):
    page, parsed = build(sweep)
    text = page.read_text(encoding="utf-8")
    side = text[text.index('<h2 id="scenes">'):text.index('<h2 id="provenance">')]
    # by default the shown scenes where the outcomes differ most: sfm's error, collision and timeout scenes
    assert re.findall(r'src="scenes/(geometric_\d+)\.png"', side) == ["geometric_3", "geometric_5", "geometric_8"]
    assert "TTG vs PSI, geometric" in text
    R.main([str(sweep), "--n-boot", "50", "--scene", "geometric:11", "--max-episodes", "2"])
    text = page.read_text(encoding="utf-8")
    side = text[text.index('<h2 id="scenes">'):text.index('<h2 id="provenance">')]
    assert re.findall(r'src="scenes/(geometric_\d+)\.png"', side) == ["geometric_11"]
    assert R.main([str(sweep), "--scene", "geometric-11"]) == 2


SORT_HARNESS = """
function cell(text, v) { return {textContent: text, dataset: v === undefined ? {} : {v: v}}; }
var rows = [["b", "2.5"], ["a", "10"], ["c", "nan"], ["d", "-1"]].map(function (r) {
  return {name: r[0], cells: [cell(r[0], r[0]), cell(r[1], r[1])]};
});
var body = {rows: rows.slice(), appendChild: function (r) {
  this.rows.splice(this.rows.indexOf(r), 1); this.rows.push(r); }};
var ths = [0, 1].map(function (i) { return {cellIndex: i, dataset: {}, on: {},
  addEventListener: function (e, f) { this.on[e] = f; }, closest: function () { return table; }}; });
var table = {tBodies: [body], querySelectorAll: function () { return ths; }};
var document = {querySelectorAll: function () { return ths; }};
SCRIPT
var order = function () { return body.rows.map(function (r) { return r.name; }).join(""); };
ths[1].on.click(); var up = order(); ths[1].on.click(); var down = order(); ths[0].on.click();
console.log(up + " " + down + " " + order() + " " + ths[0].dataset.dir);
"""


@pytest.mark.skipif(shutil.which("node") is None, reason="no node to run the page's script")
def test_the_sort_script_orders_numbers_and_text():
    from bench.report_page import SORT_JS

    out = subprocess.run(["node", "-e", SORT_HARNESS.replace("SCRIPT", SORT_JS)], capture_output=True, text=True,
                         timeout=60)
    assert out.returncode == 0, out.stderr
    # by value ascending (the NaN cell sorts by its text, after the numbers), then descending; by name
    assert out.stdout.split() == ["dbac", "cabd", "abcd", "asc"]


def test_a_sweep_without_logs_lists_its_episodes(tmp_path):
    root = tmp_path / "sweep"
    write_job(root, "a", with_outcomes(fake_rows("a", "a", None, "random_crowd", 6, 1.0, 0.2), {2: "collision"}))
    write_job(root, "b", fake_rows("b", "b", None, "random_crowd", 6, 1.0, 0.2, seed=1))
    page = R.write_report(root, n_boot=50, scenes=[("random_crowd", 2)])["page_html"]
    text = page.read_text(encoding="utf-8")
    assert "No episode logs are stored for this sweep" in text and "<img loading" not in text
    assert "No stored episode log for random_crowd #2." in text
    assert 'href="#figures"' in text and 'href="#categories"' not in text  # one category: no breakdown table
    assert not list((page.parent / "episodes").rglob("*.gif"))


def test_the_page_of_a_real_sweep_with_logs(tmp_path):
    """Two evaluator jobs with run.save_logs=true: the page draws every shown episode from the logs the
    evaluator wrote and reads the provenance the evaluator recorded."""
    from bench.evaluate import evaluate
    from tests.helpers import job_cfg

    root = tmp_path / "sweep"
    for label, speed in (("slow", 0.6), ("fast", 1.2)):
        cfg = job_cfg(suite="geometric", stop=3, speed=speed)
        cfg.run.save_logs = True
        cfg.label = label
        evaluate(cfg, root / label, overrides=[f"planner.speed={speed}", "suite=geometric"])
    page, parsed = build(root, reference=None)
    gifs = sorted(p.relative_to(page.parent).as_posix() for p in (page.parent / "episodes").rglob("*.gif"))
    assert len(gifs) == 6 and all(g in parsed.links for g in gifs)
    assert len(list((page.parent / "scenes").glob("geometric_*.png"))) == 3
    prov = {r[0][1]: [c[1] for c in r] for r in parsed.tables["table-provenance"]["rows"]}
    assert prov["fast"][6] == "python -m bench.evaluate planner.speed=1.2 suite=geometric"
    assert prov["fast"][7] != "not recorded" and prov["fast"][8].endswith("(1 run(s))")

"""bench.report on a tiny synthetic results directory."""

from __future__ import annotations

import re

import numpy as np
import pandas as pd
import pytest

from bench import report as R
from bench.metrics import METRIC_COLUMNS
from envs.types import EpisodeLog, Outcome

N_BOOT = 200


def fake_rows(planner, label, style, suite, n, success_rate, psi, seed=0, config_hash=None, ttg=12.0):
    """n episode rows as the evaluator writes them."""
    rng = np.random.default_rng(seed)
    success = (np.arange(n) < round(success_rate * n)).astype(float)
    rows = pd.DataFrame({
        "suite": suite, "index": np.arange(n), "seed": 0,
        "category": np.where(np.arange(n) % 2 == 0, "passing", "group") if suite == "geometric" else "random",
        "planner": planner, "planner_label": label, "config_hash": config_hash or f"{label}-{suite}",
    })
    for axis, value in zip(R.STYLE_COLUMNS, style if style is not None else [np.nan] * 4):
        rows[axis] = float(value)
    rows["outcome"] = np.where(success == 1.0, "success", "timeout")
    metrics = {c: np.zeros(n) for c in METRIC_COLUMNS}
    metrics.update(success=success, timeout=1.0 - success, ttg=np.where(success == 1, ttg + rng.random(n), np.nan),
                   pl=np.where(success == 1, 10.0 + rng.random(n), np.nan), mean_d=2.0 + rng.random(n),
                   psi=np.clip(psi + 0.05 * rng.standard_normal(n), 0, 1), psb=rng.choice([-1.0, 1.0, np.nan], n),
                   tcr=rng.random(n) * 0.1, pcr=rng.random(n) * 0.05, gsr=np.where(np.arange(n) % 2, 0.2, np.nan),
                   latency_median_ms=np.full(n, 3.0), latency_p95_ms=np.full(n, 5.0), num_steps=np.full(n, 50.0))
    for c in METRIC_COLUMNS:
        rows[c] = metrics[c]
    rows["error_message"] = ""
    rows["git_commit"] = "abc123"
    rows["job_dir"] = ""
    return rows


def write_job(root, name, rows):
    job = root / name
    job.mkdir(parents=True)
    rows = rows.assign(job_dir=str(job))
    rows.to_parquet(job / "episodes.parquet")
    (job / "config.yaml").write_text(f"planner: {rows['planner'].iloc[0]}\n")
    return job


def tiny_log(offset_y: float) -> EpisodeLog:
    T = 10
    t = np.arange(T + 1) * 0.25
    states = np.column_stack([t, np.full(T + 1, offset_y), np.zeros(T + 1), np.ones(T + 1), np.zeros(T + 1)])
    ped = np.stack([np.column_stack([4.0 - 0.5 * t, np.zeros(T + 1)])], axis=1)
    vel = np.tile([[-0.5, 0.0]], (T + 1, 1, 1))
    return EpisodeLog(dt=0.25, robot_states=states, ped_positions=ped, ped_velocities=vel, ped_radii=np.full(1, 0.25),
                      ped_group_ids=np.full(1, -1), goal=np.array([2.5, 0.0]), robot_radius=0.25,
                      actions=np.ones((T, 2)), applied_actions=np.ones((T, 2)), outcome=Outcome.SUCCESS,
                      planner_latency=np.full(T, 0.003), suite="geometric", index=0, seed=0)


@pytest.fixture
def results(tmp_path):
    root = tmp_path / "results"
    write_job(root / "sweep", "orca", fake_rows("orca", "orca", None, "random_crowd", 20, 1.0, 0.3))
    write_job(root / "sweep", "sfm", fake_rows("sfm", "sfm", None, "random_crowd", 20, 0.8, 0.2, seed=1, ttg=14.0))
    for k, prox in enumerate([-1.0, 0.0, 1.0]):
        label = "sogudiff" if prox == 0 else f"sogudiff (prox={prox:+g})"
        write_job(root / "sweep", f"sogudiff_{k}",
                  fake_rows("sogudiff", label, [prox, 0, 0, 0], "random_crowd", 20, 0.9, 0.2 - 0.1 * prox, seed=k))
        job = write_job(root / "styles", f"sogudiff_geo_{k}",
                        fake_rows("sogudiff", label, [prox, 0, 0, 0], "geometric", 10, 0.9, 0.1, seed=10 + k))
        (job / "logs").mkdir()
        tiny_log(0.3 * prox).save_npz(job / "logs" / "geometric_0_0.npz")
    return root


def test_load_results_concatenates_every_job(results):
    df = R.load_results(results)
    assert len(df) == 20 * 5 + 10 * 3
    assert set(df["planner_label"]) == {"orca", "sfm", "sogudiff", "sogudiff (prox=-1)", "sogudiff (prox=+1)"}
    assert df["source_dir"].str.contains("sogudiff_geo_0").any()


def test_corrupt_parquet_raises_naming_the_file(results):
    bad = results / "broken" / "episodes.parquet"
    bad.parent.mkdir()
    bad.write_bytes(b"PAR1 this is not a parquet file")
    with pytest.raises(ValueError, match=re.escape(str(bad))):
        R.load_results(results)


def test_foreign_parquet_raises_naming_the_file_and_column(results):
    foreign = results / "foreign" / "episodes.parquet"
    foreign.parent.mkdir()
    pd.DataFrame({"a": [1, 2]}).to_parquet(foreign)
    with pytest.raises(ValueError, match=re.escape(str(foreign)) + ".*planner_label"):
        R.load_results(results)


def test_duplicates_are_dropped_with_a_warning(results):
    write_job(results, "zz_orca_again", fake_rows("orca", "orca", None, "random_crowd", 5, 0.0, 0.9))
    with pytest.warns(UserWarning, match="5 duplicate"):
        df = R.load_results(results)
    orca = df[df.planner_label == "orca"]
    assert len(orca) == 20 and orca["success"].all()  # the first copy (path order) is kept


def test_duplicates_that_agree_are_dropped_without_a_warning(results, recwarn):
    """The same episode stored by two runs of one artefact (equal outcome and metrics, different timings)."""
    again = R.load_results(results)
    again = again[again.planner_label == "orca"].drop(columns=["source_dir"]).copy()
    again["latency_median_ms"] = again["latency_median_ms"] + 1.0
    write_job(results, "zz_orca_again", again)
    df = R.load_results(results)
    assert len(df[df.planner_label == "orca"]) == len(again)
    assert not [w for w in recwarn if "duplicate" in str(w.message)]


def test_empty_or_missing_root(tmp_path):
    with pytest.raises(ValueError, match="no episodes.parquet"):
        R.load_results(tmp_path)
    with pytest.raises(ValueError, match="does not exist"):
        R.load_results(tmp_path / "nope")


def test_latex_bolds_the_best_and_underlines_the_second(results):
    df = R.load_results(results)
    table = R.comparison_table(df, suite="random_crowd", n_boot=N_BOOT)
    tex = R.to_latex(table)
    assert r"\toprule" in tex and r"\midrule" in tex and r"\bottomrule" in tex
    lines = {line.split(" & ")[0]: line.split(" & ") for line in tex.splitlines() if " & " in line}
    sr = R.COMPARISON_METRICS.index("sr") + 1
    assert lines["orca"][sr].startswith(r"\textbf{100.0}")  # SR 100 %: best
    assert lines["sogudiff"][sr].startswith(r"\underline{90.0}")  # 90 %, three-way tie for second
    assert lines["sogudiff (prox=+1)"][sr].startswith(r"\underline{90.0}")
    assert lines["sfm"][sr].startswith("80.0")
    ttg = R.COMPARISON_METRICS.index("ttg") + 1
    assert lines["sfm"][ttg].startswith("14.")  # slowest: no mark
    assert not lines["sfm"][ttg].startswith(r"\textbf")
    # an explicit best dict overrides the table's
    tex_min = R.to_latex(table, best={"sr": "min"})
    assert r"\textbf{80.0}" in tex_min and r"\textbf{100.0}" not in tex_min
    with pytest.raises(ValueError, match="psb"):
        R.to_latex(table, best={"psb": "max"})


def test_markdown_shows_mean_with_ci(results):
    df = R.load_results(results)
    table = R.comparison_table(df, suite="random_crowd", n_boot=N_BOOT)
    md = R.to_markdown(table)
    header, sep, *body = md.strip().splitlines()
    assert header.startswith("| Planner | SR (%) |")
    assert len(body) == 5
    assert "| **100.0 [100.0, 100.0]** |" in md  # orca's SR, the best
    assert re.search(r"\d+\.\d \[\d+\.\d, \d+\.\d\]", md)
    row = next(line for line in body if line.startswith("| sfm "))
    assert "80.0 [" in row


def test_tables_group_by_suite_style_and_category(results):
    df = R.load_results(results)
    comp = R.comparison_table(df, n_boot=N_BOOT)
    assert list(comp.columns[:2]) == ["suite", "planner_label"] and len(comp) == 8
    style = R.style_table(df, suite="geometric", n_boot=N_BOOT)
    assert len(style) == 3 and sorted(style["style_prox"]) == [-1.0, 0.0, 1.0]
    assert {"psb", "tcr", "pcr", "gsr", "n_nonzero_psb"} <= set(style.columns)
    cat = R.category_table(df, suite="geometric", n_boot=N_BOOT)
    assert set(cat["category"]) == {"passing", "group"} and len(cat) == 6
    np.testing.assert_allclose(cat["sr"] + cat["tr"] + cat["cr"] + cat["er"], 100.0)  # every outcome shown
    with pytest.raises(ValueError, match="circle_crossing"):
        R.comparison_table(df, suite="circle_crossing")


def test_write_report_produces_every_file(results, tmp_path, capsys):
    out = tmp_path / "report"
    paths = R.write_report(results, out, n_boot=N_BOOT)
    expected = {f"{t}_{e}" for t in ("comparison", "style", "category") for e in ("md", "tex", "csv")}
    expected |= {f"pareto_{s}_{e}" for s in ("random_crowd", "geometric") for e in ("png", "pdf")}
    expected |= {"trajectories_geometric_0_png", "trajectories_geometric_0_pdf", "report_md"}
    assert expected <= set(paths)
    for p in paths.values():
        assert p.is_file() and p.stat().st_size > 0, p
        assert out in p.parents
    assert paths["pareto_random_crowd_png"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert paths["pareto_random_crowd_pdf"].read_bytes()[:5] == b"%PDF-"
    csv = pd.read_csv(paths["comparison_csv"])
    assert {"sr", "sr_lo", "sr_hi", "n_episodes", "n_errors"} <= set(csv.columns)
    assert "figures/pareto_ttg_psi_random_crowd.png" in paths["report_md"].read_text()
    # the CLI prints every path
    assert R.main([str(results), "--out", str(tmp_path / "cli"), "--n-boot", "50"]) == 0
    printed = capsys.readouterr().out
    assert str(tmp_path / "cli" / "tables" / "style.tex") in printed
    assert R.main([str(tmp_path / "missing")]) == 2


def test_errors_are_failures_in_every_table_and_the_pareto_legend(tmp_path):
    rows = fake_rows("orca", "orca", None, "random_crowd", 4, 1.0, 0.1)
    rows.loc[3, ["success", "error"]] = [0.0, 1.0]
    rows.loc[3, "outcome"] = "error"
    rows.loc[3, "psi"] = 0.9  # the truncated log of an error stays out of the social means
    rows["faults"] = [0, 2, 0, 0]
    rows["fault_message"] = ["", "RuntimeError: solver failed", "", ""]
    write_job(tmp_path, "job", rows)
    df = R.load_results(tmp_path)
    table = R.comparison_table(df, n_boot=N_BOOT)
    r = table.iloc[0]
    assert r["sr"] == 75.0 and r["er"] == 25.0 and r["sr"] + r["tr"] + r["cr"] + r["er"] == 100.0
    assert r["n_errors"] == 1 and r["n_episodes"] == 4 and r["n_faults"] == 1
    assert r["psi"] == pytest.approx(100.0 * rows.loc[:2, "psi"].mean())
    md = R.to_markdown(table)
    assert "ER (%)" in md.splitlines()[0] and "25.0" in md and "Faults" in md.splitlines()[0]
    for t in (R.style_table(df, n_boot=N_BOOT), R.category_table(df, n_boot=N_BOOT)):
        assert "ER (%)" in R.to_markdown(t).splitlines()[0]
    assert R._with_errors("orca", [0.0, 25.0]) == "orca (ER 25.0%)" and R._with_errors("orca", [0.0]) == "orca"
    summary = R.fault_summary(df)
    assert "RuntimeError: solver failed" in summary and "| orca | random_crowd | 1 |" in summary


def test_pareto_plot_and_trajectory_plot(results, tmp_path):
    df = R.load_results(results)
    written = R.pareto_plot(df, tmp_path / "p", suite="random_crowd", n_boot=N_BOOT)
    assert [p.suffix for p in written] == [".png", ".pdf"] and all(p.stat().st_size > 0 for p in written)
    with pytest.raises(ValueError, match="several suites"):
        R.pareto_plot(df, tmp_path / "q")
    with pytest.raises(ValueError, match="nope"):
        R.pareto_plot(df, tmp_path / "q", x="nope", suite="random_crowd")
    traj = R.trajectory_distribution_plot(df, tmp_path / "t", "geometric", 0)
    assert len(traj) == 2 and all(p.is_file() for p in traj)
    assert R.trajectory_distribution_plot(df, tmp_path / "u", "geometric", 5) == []


def test_rebuilding_a_figure_rewrites_identical_files(results, tmp_path):
    """The committed pages are rebuilt often: the same rows must give the same bytes (no creation date)."""
    df = R.load_results(results)
    first = [p.read_bytes() for p in R.pareto_plot(df, tmp_path / "a", suite="random_crowd", n_boot=N_BOOT)]
    again = [p.read_bytes() for p in R.pareto_plot(df, tmp_path / "a", suite="random_crowd", n_boot=N_BOOT)]
    assert first == again and b"CreationDate" not in first[1]


def test_sweep_legend_names_a_curve_but_not_a_single_point():
    rows = pd.DataFrame({"planner_label": ["sogudiff (prox=-1)", "sogudiff"], "style_prox": [-1.0, 0.0]})
    assert R.sweep_label("sogudiff", rows, "style_prox") == "sogudiff (prox sweep)"
    assert R.sweep_label("sogudiff", rows.iloc[[1]], "style_prox") == "sogudiff"


def test_latex_escapes_labels():
    table = pd.DataFrame({"planner_label": ["a_b & c"], "sr": [50.0], "sr_lo": [40.0], "sr_hi": [60.0]})
    tex = R.to_latex(table, best={})
    assert r"a\_b \& c" in tex
    assert "50.0 {\\scriptsize [40.0, 60.0]}" in tex


def test_best_marks_are_ranked_within_each_suite(results):
    table = R.comparison_table(R.load_results(results), n_boot=N_BOOT)
    tex = R.to_latex(table)
    sr_cells = {tuple(line.split(" & ")[:2]): line.split(" & ")[2] for line in tex.splitlines()
                if line.count(" & ") > 3 and not line.startswith("Suite")}
    # geometric: every planner has SR 90 -> a single value, nothing singled out; random_crowd: orca best
    assert all(c.startswith("90.0") for k, c in sr_cells.items() if k[0] == "geometric")
    assert sr_cells[("random\\_crowd", "orca")].startswith(r"\textbf{100.0}")


def test_style_markdown_counts_nonzero_scenes(results):
    table = R.style_table(R.load_results(results), suite="geometric", n_boot=N_BOOT)
    md = R.to_markdown(table)
    assert "Scenes ≠ 0 (PSI/PSB/TCR/PCR/GSR)" in md.splitlines()[0]
    r = table.iloc[0]
    expect = "/".join(str(int(r[f"n_nonzero_{m}"])) for m in ("psi", "psb", "tcr", "pcr", "gsr"))
    assert md.splitlines()[2].rstrip(" |").endswith(expect)
    assert r["n_nonzero_gsr"] == 5  # gsr = 0.2 on the 5 odd-indexed of 10 scenes, NaN elsewhere


# --- validation of the results files (bench.store's schema) -----------------------------------
def test_a_file_merged_with_foreign_rows_is_one_line_error(results, tmp_path, capsys):
    """Key columns plus a stray column, merged with a real row (what a lax resume used to write): refused with
    one line instead of a TypeError deep in the tables."""
    real = fake_rows("orca", "orca", None, "random_crowd", 1, 1.0, 0.1, config_hash="merged")
    foreign = [{"suite": "random_crowd", "index": i, "seed": 0, "junk": 1.0} for i in range(1, 20)]
    merged = pd.DataFrame(foreign + real.to_dict("records"))
    path = results / "merged" / "episodes.parquet"
    path.parent.mkdir()
    merged.to_parquet(path, index=False)
    with pytest.raises(ValueError, match=re.escape(f"{path}: column 'junk' is not an episodes column")):
        R.load_results(results)
    merged.drop(columns=["junk"]).to_parquet(path, index=False)
    with pytest.raises(ValueError, match=re.escape(f"{path}: column 'planner' has a missing value in row 0")):
        R.load_results(results)
    assert R.main([str(results), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1 and str(path) in err


def test_rows_must_carry_the_hash_of_the_store_json_beside_them(results):
    job = results / "sweep" / "orca"
    (job / "store.json").write_text('{"config_hash": "orca-random_crowd", "version": 1}')
    assert len(R.load_results(results)) == 130  # the rows carry it
    (job / "store.json").write_text('{"config_hash": "something-else", "version": 1}')
    with pytest.raises(ValueError, match=re.escape(f"{job / 'episodes.parquet'}: row 0 has config_hash 'orca-"
                                                   f"random_crowd', but the config_hash in {job / 'store.json'}")):
        R.load_results(results)
    (job / "store.json").write_text('{"version": 1}')
    with pytest.raises(ValueError, match=re.escape(f"{job / 'store.json'} has no config_hash")):
        R.load_results(results)


def test_bad_dtype_is_refused_naming_the_column(results):
    rows = fake_rows("orca", "orca", None, "random_crowd", 3, 1.0, 0.1, config_hash="typed")
    rows["index"] = rows["index"].astype(str)
    write_job(results, "typed", rows)
    with pytest.raises(ValueError, match=r"typed.episodes\.parquet: column 'index' has dtype .*expected an integer"):
        R.load_results(results)


def test_empty_files_and_fault_columns(results):
    (results / "empty").mkdir()
    fake_rows("orca", "orca", None, "random_crowd", 0, 1.0, 0.1).to_parquet(results / "empty" / "episodes.parquet")
    df = R.load_results(results)
    assert len(df) == 130 and (df["faults"] == 0).all() and (df["fault_message"] == "").all()  # older files
    faulty = fake_rows("x", "x", None, "random_crowd", 2, 1.0, 0.1).assign(faults=[0, 4], fault_message=["", "boom"])
    write_job(results, "faulty", faulty)
    df = R.load_results(results)
    x = df[df.planner == "x"].sort_values("index")
    assert x["faults"].tolist() == [0.0, 4.0] and x["fault_message"].tolist() == ["", "boom"]
    assert df["faults"].dtype == np.float64

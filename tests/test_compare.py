"""bench.compare: paired differences with a paired bootstrap interval and the exact McNemar test, on
results whose answers are known."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from bench import compare as C
from bench import report as R
from tests.test_report import fake_rows, write_job

N_BOOT = 500


def rows_with_failures(label, n, failed, seed=0):
    """n random_crowd episodes of ``label``; the indices in ``failed`` time out, the others succeed."""
    rows = fake_rows(label, label, None, "random_crowd", n, 1.0, 0.2, seed=seed)
    fail = rows["index"].isin(list(failed)).to_numpy()
    rows.loc[fail, ["success", "timeout"]] = [0.0, 1.0]
    rows.loc[fail, "outcome"] = "timeout"
    rows.loc[fail, ["ttg", "pl"]] = np.nan
    return rows


def test_identical_planners_differ_by_exactly_zero():
    a = rows_with_failures("a", 30, [3, 7], seed=4)
    b = a.assign(planner="b", planner_label="b", config_hash="b")
    res = C.paired_comparison(pd.concat([a, b], ignore_index=True), "a", "b", n_boot=N_BOOT)
    m = res["metrics"].set_index("metric")
    assert res["n_common"] == 30 and res["a_only"] == 0 and res["b_only"] == 0 and res["mcnemar_p"] == 1.0
    for col in ("diff", "lo", "hi"):
        assert (m.loc[["sr", "tr", "cr", "er", "ttg", "pl", "mean_d", "psi"], col] == 0.0).all(), col
    assert m.loc["ttg", "n_pairs"] == 28  # TTG pairs: the scenes both succeeded on


@pytest.mark.parametrize("k", [1, 3, 6])
def test_k_more_failures_give_the_exact_mcnemar_p(k):
    a = rows_with_failures("a", 40, [0])
    b = rows_with_failures("b", 40, [0] + list(range(10, 10 + k)), seed=1)
    res = C.paired_comparison(pd.concat([a, b], ignore_index=True), "a", "b", n_boot=N_BOOT)
    assert (res["a_only"], res["b_only"]) == (k, 0)
    assert res["mcnemar_p"] == pytest.approx(min(1.0, 2 * 0.5 ** k), rel=1e-12)
    sr = res["metrics"].set_index("metric").loc["sr"]
    assert sr["diff"] == pytest.approx(100.0 * k / 40)
    assert sr["lo"] >= 0.0 and sr["hi"] <= 100.0 * k / 40 * 3


def test_mcnemar_counts_both_directions():
    # 2 scenes only a succeeds on, 5 only b: p of a two-sided binomial test of 2 in 7 at 1/2
    assert C.mcnemar_exact(2, 5) == pytest.approx(2 * sum([1, 7, 21]) / 2 ** 7)
    assert C.mcnemar_exact(0, 0) == 1.0


def test_pairs_only_the_common_scenes_and_the_interval_covers_the_shift():
    rng = np.random.default_rng(0)
    a = rows_with_failures("a", 60, [])
    b = a.assign(planner="b", planner_label="b", config_hash="b").iloc[10:].copy()  # b ran scenes 10..59
    b["mean_d"] = b["mean_d"] + 0.5 + 0.05 * rng.standard_normal(len(b))
    res = C.paired_comparison(pd.concat([a, b], ignore_index=True), "b", "a", n_boot=2000, seed=3)
    md = res["metrics"].set_index("metric").loc["mean_d"]
    assert res["n_common"] == 50 and md["n_pairs"] == 50
    assert md["lo"] < 0.5 < md["hi"] and md["hi"] - md["lo"] < 0.05
    again = C.paired_comparison(pd.concat([a, b], ignore_index=True), "b", "a", n_boot=2000, seed=3)
    assert again["metrics"].equals(res["metrics"])  # seeded


def test_errors_are_failures_and_leave_the_other_metrics():
    a = rows_with_failures("a", 10, [])
    b = a.assign(planner="b", planner_label="b", config_hash="b")
    b.loc[b["index"] == 4, ["success", "error"]] = [0.0, 1.0]
    b.loc[b["index"] == 4, "outcome"] = "error"
    res = C.paired_comparison(pd.concat([a, b], ignore_index=True), "a", "b", n_boot=N_BOOT)
    m = res["metrics"].set_index("metric")
    assert res["a_only"] == 1 and m.loc["er", "diff"] == pytest.approx(-10.0)
    assert m.loc["mean_d", "n_pairs"] == 9 and m.loc["mean_d", "diff"] == 0.0


def test_bad_input_is_refused():
    a = rows_with_failures("a", 5, [])
    with pytest.raises(ValueError, match="no rows with planner_label = 'zz'"):
        C.paired_comparison(a, "a", "zz")
    other = rows_with_failures("b", 5, []).assign(suite="geometric")
    with pytest.raises(ValueError, match="share no"):
        C.paired_comparison(pd.concat([a, other]), "a", "b")
    with pytest.raises(ValueError, match="several episodes"):
        C.paired_comparison(pd.concat([a, a, other]), "a", "b")


def test_comparison_against_the_first_row():
    a = rows_with_failures("a", 20, [])
    b = rows_with_failures("b", 20, [1, 2])
    c = rows_with_failures("c", 20, [1]).assign(suite="geometric")  # nothing in common with a
    comp = C.comparison_against(pd.concat([a, b, c], ignore_index=True), n_boot=N_BOOT)
    assert list(comp["label"]) == ["b", "c"] and (comp["reference"] == "a").all()
    assert comp.loc[0, "sr"] == pytest.approx(-10.0) and comp.loc[0, "b_only"] == 2
    assert comp.loc[1, "n_common"] == 0 and np.isnan(comp.loc[1, "sr"])


def test_cli_prints_the_table(tmp_path, capsys):
    root = tmp_path / "sweep"
    write_job(root, "a", rows_with_failures("a", 20, []))
    write_job(root, "b", rows_with_failures("b", 20, [5, 6, 7]))
    assert R.main([str(root), "--compare", "a", "b", "--n-boot", "300"]) == 0
    text = capsys.readouterr().out
    assert "a vs b: 20 common episodes" in text
    assert "3 episodes only a succeeded, 0 only b succeeded; two-sided p = 0.25" in text
    sr_line = next(line for line in text.splitlines() if line.startswith("sr "))
    assert sr_line.split()[:5] == ["sr", "20", "100.0", "85.0", "15.0"]
    assert not (root / "report").exists()  # --compare writes nothing
    assert R.main([str(root), "--compare", "a", "nope"]) == 2

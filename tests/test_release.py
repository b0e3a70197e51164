"""``python -m bench.release``: the plan is expanded as the sweepers expand it, a release resumes, and its
manifest and results page state what is stored against what is planned."""

from __future__ import annotations

import os
import platform
import textwrap
import time

import pytest
import yaml

from bench import release


def _plan(tmp_path, text: str):
    path = tmp_path / "plan.yaml"
    path.write_text(textwrap.dedent(text))
    return path


def _released_straight(tmp_path, stop: int):
    """A one-job plan (the straight-line planner on the first ``stop`` scenes) released into ``tmp_path/ref``."""
    plan = _plan(tmp_path, f"""
        artefacts:
          tiny:
            runs:
              - overrides: [planner=straight, suite=random_crowd, suite.stop={stop}]
    """)
    root = tmp_path / "ref"
    assert release.main(["--plan", str(plan), "--root", str(root), "--docs", ""]) == 0
    return plan, root


def test_the_shipped_plan_lists_every_paper_artefact_with_its_episode_count():
    plan = release.load_plan()
    names = [a.name for a in plan]
    assert names[0] == "table1"  # the headline first
    assert {"table1", "table2", "table3", "table4", "fig4_pareto", "fig3_fig5_trajectories", "deploy"} <= set(names)
    counts = {a.name: sum(j.episodes for r in a.runs for j in release.planned_jobs(r)) for a in plan
              if a.name in ("table2", "table2_gated", "table3", "fig4_pareto", "fig3_fig5_trajectories",
                            "fig5_sweep_gated")}
    # Table II (with and without the style gate): 17 style points x 500 geometric scenes; III: 6 x 500; Fig. 4:
    # 8 prox points x 500 (prox 0 is Table I's row); Fig. 5 + Fig. 3: (17 + 7) styles x 10 seeds x 4 scenes
    assert counts == {"table2": 8500, "table2_gated": 8500, "table3": 3000, "fig4_pareto": 4000,
                      "fig3_fig5_trajectories": 960, "fig5_sweep_gated": 680}


def test_planned_job_folders_are_the_ones_the_evaluator_writes():
    (run,) = [a for a in release.load_plan() if a.name == "fig4_pareto"][0].runs
    dirs = [j.dir for j in release.planned_jobs(run)]
    assert dirs[0] == "planner.style.prox=-1.0,planner=sogudiff,suite=random_crowd"
    table1 = release.planned_jobs(release.load_plan()[0].runs[0])
    assert "planner=sogudiff" in [j.dir for j in table1] and all(j.episodes == 500 for j in table1)


@pytest.mark.parametrize("text, message", [
    ("artefacts: {}", "non-empty"),
    ("artefacts:\n  a: {runs: [{overrides: [planner]}]}", "key=value"),
    ("artefacts:\n  a: {runs: [{overrides: [planner=orca], dir: x/y}]}", "plain folder"),
    ("artefacts:\n  a: {pool_with: [b], runs: [{overrides: [planner=orca]}]}", "listed before"),
    ("artefacts:\n  a: {readme_columns: [{artefact: b, heading: B}], runs: [{overrides: [planner=orca]}]}",
     "not artefacts of the plan"),
    ("artefacts:\n  a: {readme_columns: [{artefact: a}], runs: [{overrides: [planner=orca]}]}", "'heading'"),
])
def test_a_broken_plan_is_refused_with_what_is_wrong(tmp_path, text, message):
    with pytest.raises(ValueError, match=message):
        release.load_plan(_plan(tmp_path, text))


def test_unknown_artefact_names_are_refused(capsys):
    assert release.main(["--only", "table9", "--list"]) == 2
    assert "table9" in capsys.readouterr().err


def test_a_release_runs_resumes_and_writes_its_manifest_and_page(tmp_path):
    plan = _plan(tmp_path, """
        artefacts:
          tiny:
            title: two planners on two scenes
            runs:
              - overrides: ["planner=orca,straight", suite=random_crowd, suite.stop=2]
          pooled:
            title: pooled with tiny
            pool_with: [tiny]
            runs:
              - dir: part
                overrides: [planner=orca, suite=random_crowd, suite.start=2, suite.stop=3]
    """)
    root, page = tmp_path / "ref", tmp_path / "docs" / "results.md"
    args = ["--plan", str(plan), "--root", str(root), "--docs", str(page)]
    assert release.main(args + ["--only", "tiny"]) == 0
    manifest = yaml.safe_load((root / "tiny" / "MANIFEST.yaml").read_text())
    assert (manifest["status"], manifest["episodes"], manifest["planned_episodes"]) == ("complete", 4, 4)
    orca = "planner=orca,suite.stop=2,suite=random_crowd"  # the folder the evaluator named by its overrides
    assert set(manifest["jobs"]) == {orca, orca.replace("orca", "straight")}
    assert manifest["jobs"][orca]["episodes"] == 2 and manifest["jobs"][orca]["commits"]
    assert (root / "tiny" / orca / "episodes.parquet").exists()
    assert len(manifest["sessions"]) == 1 and manifest["sessions"][0]["machine"]["cores"] >= 1
    text = page.read_text()
    assert "| tiny | complete | 4 / 4 |" in text and "| pooled | not started | 0 / 1 |" in text
    assert "Not started (1 episode planned): `python -m bench.release --only pooled`" in text
    # a rerun resumes: nothing new is computed, the sessions accumulate
    assert release.main(args) == 0
    manifest = yaml.safe_load((root / "tiny" / "MANIFEST.yaml").read_text())
    assert manifest["episodes"] == 4 and len(manifest["sessions"]) == 2
    pooled = yaml.safe_load((root / "pooled" / "MANIFEST.yaml").read_text())
    assert (pooled["status"], pooled["episodes"], list(pooled["jobs"])) == (
        "complete", 1, ["part/planner=orca,suite.start=2,suite.stop=3,suite=random_crowd"])
    assert (root / "pooled" / "report" / "figures" / "pareto_pooled_random_crowd.png").exists()


def test_a_partial_artefact_says_so(tmp_path):
    plan, root = _released_straight(tmp_path, 3)
    # another planner added to the run: the stored job is kept, the plan grows, the manifest says partial
    plan.write_text(plan.read_text().replace("planner=straight,", '"planner=straight,orca",'))
    artefact = release.load_plan(plan)[0]
    release.write_manifest(artefact, root, release.REPO_ROOT, {r.dir: release.planned_jobs(r) for r in artefact.runs})
    manifest = yaml.safe_load((root / "tiny" / "MANIFEST.yaml").read_text())
    assert (manifest["status"], manifest["episodes"], manifest["planned_episodes"]) == ("partial", 3, 6)
    assert manifest["jobs"]["planner=orca,suite.stop=3,suite=random_crowd"]["episodes"] == 0
    from bench.release_docs import write_results_page

    text = write_results_page([artefact], root, tmp_path / "results.md", n_boot=200).read_text()
    assert "| tiny | partial | 3 / 6 |" in text and "will move as the rest is run" in text


def test_a_second_release_on_the_same_root_is_refused_and_docs_only_leaves_its_files(tmp_path, capsys):
    import os

    lock = tmp_path / ".release.lock"
    lock.write_text(str(os.getppid()))  # a live process other than this one holds the root
    with pytest.raises(RuntimeError, match="another release"):
        with release.ReleaseLock(tmp_path):
            pass
    plan = _plan(tmp_path, """
        artefacts:
          tiny:
            runs:
              - overrides: [planner=straight, suite=random_crowd, suite.stop=1]
    """)
    page = tmp_path / "results.md"
    assert release.main(["--plan", str(plan), "--root", str(tmp_path), "--docs-only", "--docs", str(page),
                         "--readme", ""]) == 0
    assert "only the results page and the README are rebuilt" in capsys.readouterr().out
    assert page.exists() and not (tmp_path / "tiny" / "MANIFEST.yaml").exists()
    lock.write_text("999999999")  # a holder that is gone: the lock is stale
    with release.ReleaseLock(tmp_path):
        assert lock.read_text() == str(os.getpid())
    assert not lock.exists()


def test_the_readme_block_is_rebuilt_from_the_stored_rows(tmp_path):
    plan = _plan(tmp_path, """
        artefacts:
          tiny:
            runs:
              - overrides: ["planner=orca,straight", suite=random_crowd, suite.stop=2]
            readme_table:
              - {label: orca, name: ORCA, paper: "98/0/2"}
              - {label: nobody, name: Missing planner}
    """)
    root = tmp_path / "ref"
    readme = tmp_path / "README.md"
    readme.write_text("intro\n<!-- bench.release tiny: generated from the canonical set, do not edit -->\nold table\n"
                      "<!-- end bench.release tiny -->\noutro\n")
    assert release.main(["--plan", str(plan), "--root", str(root), "--docs", "", "--readme", str(readme)]) == 0
    text = readme.read_text()
    from bench.metrics import aggregate
    from bench.report import load_results

    orca = aggregate(load_results(root / "tiny"), ["planner_label"], n_boot=1).set_index("planner_label").loc["orca"]
    assert text.startswith("intro\n") and text.endswith("<!-- end bench.release tiny -->\noutro\n")
    assert "old table" not in text
    assert f"| ORCA | {orca['sr']:.1f}/{orca['tr']:.1f}/{orca['cr']:.1f}/{orca['er']:.1f} | {orca['ttg']:.2f} |" in text
    assert "| 98/0/2 |" in text and "No stored rows yet: Missing planner." in text
    assert "[manifest](ref/tiny/MANIFEST.yaml)" in text


def test_a_style_readme_block_puts_each_artefacts_rows_in_its_column_beside_the_paper(tmp_path):
    plan = _plan(tmp_path, """
        artefacts:
          first:
            tables: [style]
            runs:
              - overrides: [planner=orca, suite=random_crowd, suite.stop=2]
            readme_columns:
              - {artefact: first, heading: ours A}
              - {artefact: second, heading: ours B}
            readme_table:
              - {label: orca, name: the row, paper: "96/4/0, 2.38"}
          second:
            tables: [style]
            runs:
              - overrides: [planner=straight, suite=random_crowd, suite.stop=2, label=orca]
    """)
    root = tmp_path / "ref"
    readme = tmp_path / "README.md"
    readme.write_text("<!-- bench.release first: generated from the canonical set, do not edit -->\n"
                      "<!-- end bench.release first -->\n")
    assert release.main(["--plan", str(plan), "--root", str(root), "--docs", "", "--readme", str(readme)]) == 0
    from bench.metrics import aggregate
    from bench.report import load_results

    cells = []
    for name in ("first", "second"):
        a = aggregate(load_results(root / name), ["planner_label"], n_boot=1).set_index("planner_label").loc["orca"]
        cells.append(f"{a['sr']:.1f}/{a['tr']:.1f}/{a['cr']:.1f}, {a['mean_d']:.2f}, {a['psb']:+.3f}, "
                     f"{a['tcr']:.2f}, {a['pcr']:.2f}, {a['gsr']:.2f}")
    text = readme.read_text()
    assert cells[0] != cells[1]  # the two planners differ, so a column filled from the wrong artefact shows
    assert "| style | ours A | ours B | paper |" in text
    assert f"| the row | {cells[0]} | {cells[1]} | 96/4/0, 2.38 |" in text
    assert "first: 2 episodes, complete" in text and "second: 2 episodes, complete" in text


def test_an_unknown_table_is_refused(tmp_path):
    with pytest.raises(ValueError, match="tables"):
        release.load_plan(_plan(tmp_path, "artefacts:\n  a: {tables: [pareto], runs: [{overrides: [planner=orca]}]}"))


def test_a_stopped_session_is_recorded_with_its_time_and_later_rewrites_keep_working(tmp_path):
    """A release stopped mid-run records its session as failed, with the time it ran; a manifest written by an
    older release with no time for a failed session (``wall_time_s: null``) still rewrites."""
    plan, root = _released_straight(tmp_path, 2)
    path = root / "tiny" / "MANIFEST.yaml"
    manifest = yaml.safe_load(path.read_text())
    manifest["sessions"].append({"started": "2026-12-17T00:00:00+00:00", "wall_time_s": None, "failed": True})
    path.write_text(yaml.safe_dump(manifest))
    artefact = release.load_plan(plan)[0]
    jobs = {r.dir: release.planned_jobs(r) for r in artefact.runs}
    session = {"started": "2026-12-17T01:00:00+00:00", "wall_time_s": 2.5, "failed": True}
    rewritten = release.write_manifest(artefact, root, release.REPO_ROOT, jobs, session)
    assert rewritten["wall_time_s"] == round(manifest["wall_time_s"] + 2.5, 1)
    assert rewritten["sessions"][-1]["failed"] is True


def test_a_killed_release_leaves_its_session_and_the_page_says_when_time_is_a_lower_bound(tmp_path):
    """A release killed without writing its manifest leaves its session record; the next manifest write keeps it as
    a stopped session with its time, and the page shows the recorded time as a lower bound while sessions do not
    account for every stored episode."""
    plan, root = _released_straight(tmp_path, 2)
    folder = root / "tiny"
    manifest = yaml.safe_load((folder / "MANIFEST.yaml").read_text())
    assert manifest["sessions"][0]["episodes_added"] == 2 and not (folder / release.SESSION_RECORD).exists()
    from bench.release_docs import release_time

    assert not release_time(manifest).startswith("at least")
    # a record left by a process that no longer runs (pid 0 is never a release's)
    record = {"started": "2026-12-18T00:00:00+00:00", "commit": "abc", "episodes_before": 0, "pid": 0,
              "host": "elsewhere", "wall_time_s": 600.0}
    (folder / release.SESSION_RECORD).write_text(yaml.safe_dump(record))
    artefact = release.load_plan(plan)[0]
    jobs = {r.dir: release.planned_jobs(r) for r in artefact.runs}
    rewritten = release.write_manifest(artefact, root, release.REPO_ROOT, jobs)
    stopped = rewritten["sessions"][-1]
    assert stopped["failed"] is True and stopped["wall_time_s"] == 600.0 and stopped["episodes_added"] == 2
    assert "pid" not in stopped and rewritten["wall_time_s"] >= 600.0
    assert not (folder / release.SESSION_RECORD).exists()
    # the record of a live release on this machine is left alone
    live = dict(record, pid=os.getpid(), host=platform.node())
    assert release.stale_session(folder) is None
    (folder / release.SESSION_RECORD).write_text(yaml.safe_dump(live))
    assert release.stale_session(folder) is None
    # sessions that recorded no episode counts make the time a lower bound
    old = {"episodes": 2, "wall_time_s": 60.0, "sessions": [{"wall_time_s": 60.0}]}
    assert release_time(old) == "at least 1 min"
    assert release_time({"episodes": 0, "sessions": []}) == "not recorded"


def test_the_session_record_is_rewritten_while_a_release_runs(tmp_path):
    record = release.SessionRecord(tmp_path, episodes_before=3, period=0.05)
    with record:
        first = yaml.safe_load((tmp_path / release.SESSION_RECORD).read_text())
        time.sleep(0.5)
        later = yaml.safe_load((tmp_path / release.SESSION_RECORD).read_text())
        assert first["episodes_before"] == 3 and later["wall_time_s"] > first["wall_time_s"]
    assert not (tmp_path / release.SESSION_RECORD).exists()
    session = record.session(failed=True)
    assert session["failed"] is True and "pid" not in session and session["episodes_before"] == 3

"""Every command and name that the user documentation (README.md, docs/*.md) gives works as typed.

Each ``python -m bench.evaluate ...`` command is composed with Hydra's compose API (every value of each
sweep, the experiment's own sweeps included) and its suite range and planner config are validated
without running an episode; every other ``python -m <module>`` must be a runnable module; every
``suite=``/``planner=``/``experiment=`` name must resolve.  A few of the cheapest commands
then run end to end on tiny ranges.
"""

from __future__ import annotations

import importlib.util
import itertools
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from hydra.core.override_parser.overrides_parser import OverridesParser

from bench.evaluate import _yaml_suite_argv, suite_indices, validate_planner_config

REPO = Path(__file__).resolve().parent.parent
CONF = REPO / "conf"
DOCS = [REPO / "README.md", *sorted((REPO / "docs").glob("*.md"))]
FENCE = re.compile(r"^```[^\n]*\n(.*?)^```", re.M | re.S)

#: Commands that name a package of the reader's own (``my_pkg``), which does not exist here: the README's
#: ``planner=custom planner._target_=my_pkg...`` command is checked with a planner of this repository in its
#: place (:func:`_substitute`); the search-path variant needs ``my_pkg.conf`` itself and is left out.
USER_PACKAGE = "my_pkg"
#: The user package's target is replaced by a planner with the same ``speed`` argument.
SUBSTITUTE_TARGET = "planners.simple.StraightToGoal"


def _doc_text(path: Path) -> str:
    return path.read_text(encoding="utf-8")


def _commands(text: str) -> list[str]:
    """Every ``python -m ...`` command of a markdown text: the lines of fenced code blocks (``\\`` continuations
    joined, ``&&`` chains split, ``#`` comments dropped) and inline code spans (which may wrap lines)."""
    found = []
    for block in FENCE.findall(text):
        for line in block.replace("\\\n", " ").splitlines():
            for part in line.split("&&"):
                part = part.split(" #")[0].strip()
                if part.startswith("python -m "):
                    found.append(" ".join(part.split()))
    for span in re.findall(r"`([^`]+)`", FENCE.sub("", text)):
        span = " ".join(span.split())
        if "python -m " in span:
            found.append(span[span.index("python -m "):])
    return found


def _all_commands() -> list[tuple[str, str]]:
    return [(path.name, cmd) for path in DOCS for cmd in _commands(_doc_text(path))]


def _split_top(value: str) -> list[str]:
    """The comma-separated items of an override value, commas inside brackets or braces not splitting."""
    items, depth, cur = [], 0, ""
    for ch in value:
        if ch in "{[(":
            depth += 1
        elif ch in "}])":
            depth -= 1
        if ch == "," and depth == 0:
            items.append(cur)
            cur = ""
        else:
            cur += ch
    return items + [cur]


def _substitute(overrides: list[str]) -> list[str]:
    return [o.replace(f"planner._target_={USER_PACKAGE}.creeper.Creeper", f"planner._target_={SUBSTITUTE_TARGET}")
            for o in overrides]


def _evaluate_overrides(cmd: str) -> list[str] | None:
    """The overrides of a ``bench.evaluate`` command as the evaluator's ``main`` hands them to Hydra, minus
    the launcher's (``hydra/...``, ``hydra.*``: compose cannot take them) and the ``-m`` flag; a placeholder
    (``...``) drops its override, or its sweep items from the first placeholder on.  None: not checkable here."""
    args = shlex.split(cmd)[3:]
    if any(USER_PACKAGE in a for a in args):
        args = _substitute(args)
        if any(USER_PACKAGE in a for a in args):
            return None
    out = []
    for arg in args:
        if arg in ("-m", "--multirun") or arg.lstrip("+~").startswith("hydra"):
            continue
        if "..." in arg:
            key, _, value = arg.partition("=")
            kept = list(itertools.takewhile(lambda v: "..." not in v, _split_top(value)))
            if not kept:
                continue
            arg = f"{key}={','.join(kept)}"
        out.append(arg)
    return _yaml_suite_argv(out)


def _first_values(overrides: list[str]) -> tuple[list[str], dict[str, list[str]]]:
    """The overrides with each sweep at its first value (one job of the sweep), and every sweep's values."""
    parser = OverridesParser.create()
    job, sweeps = [], {}
    for text in overrides:
        ov = parser.parse_override(text)
        if ov.is_sweep_override():
            prefix = re.match(r"[+~]*", text).group()
            sweeps[prefix + ov.key_or_group] = values = list(ov.sweep_string_iterator())
            text = f"{prefix}{ov.key_or_group}={values[0]}"
        job.append(text)
    return job, sweeps


def _missing_choices(sweeps: dict[str, list[str]]) -> list[str]:
    """``group=name`` values of sweeps over a config group (``planner``, ``suite``, ...) without a config file."""
    return [f"{key}={v}" for key, values in sweeps.items() if (CONF / key.lstrip("+~")).is_dir()
            for v in values if not (CONF / key.lstrip("+~") / f"{v}.yaml").is_file()]


@pytest.fixture(scope="module")
def hydra_conf():
    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        yield
    GlobalHydra.instance().clear()


def test_the_docs_give_commands():
    cmds = _all_commands()
    assert sum("bench.evaluate" in c for _, c in cmds) >= 30
    assert any(doc == "scenes.md" and "suite=yaml:" in c for doc, c in cmds)


def _check_job(job: list[str], multirun: bool) -> list[str]:
    """Compose one job and validate its suite range and planner config (and, for ``-m``, the first job of the
    experiment's own sweep); returns what failed."""
    cfg = compose(config_name="evaluate", overrides=job, return_hydra_config=True)
    suite_indices(cfg.suite)
    validate_planner_config(cfg.planner)
    given = {o.split("=", 1)[0].lstrip("+~") for o in job}
    problems = []
    # the basic sweeper's params, or each part of the union sweeper's (hydra_plugins/sogudiff_bench_sweeper)
    parts = [{**(cfg.hydra.sweeper.get("params") or {}), **part} for part in cfg.hydra.sweeper.get("union") or [{}]]
    for part in parts if multirun else []:
        params = [f"{k}={v}" for k, v in part.items() if k.lstrip("+~") not in given]
        extra, sweeps = _first_values(params)
        problems += _missing_choices({**sweeps, **{o.split("=", 1)[0]: [o.split("=", 1)[1]] for o in extra}})
        if extra:
            first = compose(config_name="evaluate", overrides=job + extra)
            suite_indices(first.suite)
            validate_planner_config(first.planner)
    return problems


def test_every_evaluate_command_composes_and_validates(hydra_conf, monkeypatch):
    """One job of each command (each sweep at its first value; every value of a config-group sweep must name
    a config); ``name=`` only names the results folder and is left out of the check."""
    monkeypatch.chdir(REPO)  # the docs' yaml: paths are relative to the repository root
    seen, failures = set(), []
    for doc, cmd in _all_commands():
        if not cmd.startswith("python -m bench.evaluate"):
            continue
        overrides = _evaluate_overrides(cmd)
        if overrides is None:
            continue
        multirun = "-m" in cmd.split()[3:]
        try:
            job, sweeps = _first_values([o for o in overrides if not o.startswith("name=")])
            failures += [f"{doc}: {cmd}\n    no config for {m}" for m in _missing_choices(sweeps)]
            if (tuple(job), multirun) in seen:
                continue
            seen.add((tuple(job), multirun))
            failures += [f"{doc}: {cmd}\n    no config for {m}" for m in _check_job(job, multirun)]
        except Exception as err:  # noqa: BLE001 - reported with the command below
            failures.append(f"{doc}: {cmd}\n    {type(err).__name__}: {err}")
    assert not failures, "\n".join(failures)
    assert len(seen) >= 20


def _is_runnable(module: str) -> bool:
    spec = importlib.util.find_spec(module)
    if spec is None:
        return False
    if spec.submodule_search_locations is not None:  # a package runs its __main__
        return importlib.util.find_spec(f"{module}.__main__") is not None
    return spec.origin is not None and "__main__" in Path(spec.origin).read_text(encoding="utf-8")


def test_every_other_module_is_runnable():
    modules = {shlex.split(c)[2] for _, c in _all_commands()} - {"bench.evaluate"}
    assert {"bench.report", "bench.perf", "planners.sogudiff.data.demos"} <= modules
    missing = sorted(m for m in modules if not _is_runnable(m))
    assert not missing, f"python -m <module> named in the docs but not runnable: {missing}"


NAME = re.compile(r"(?<![\w.+/~])\+?(suite|planner|experiment)=((?:yaml:[^\s`'|)]+)|[\w,]+)")


def test_every_named_config_resolves():
    bad = []
    for path in DOCS:
        for group, value in NAME.findall(_doc_text(path)):
            for name in value.split(","):
                if not name or "<" in name:
                    continue
                if group == "suite" and name.startswith("yaml:"):
                    ok = (REPO / name[len("yaml:"):]).is_file()
                elif group == "planner" and name == "creeper":  # the user package's own config (my_pkg/conf)
                    continue
                else:
                    ok = (CONF / group / f"{name}.yaml").is_file()
                if not ok:
                    bad.append(f"{path.name}: {group}={name}")
    assert not bad, f"names in the docs without a config: {sorted(set(bad))}"


def test_gymnasium_entry_point_is_installed_and_registers():
    """``SocialNav-v0`` through the package's ``gymnasium.envs`` entry point, the way gymnasium < 1.0 loads it
    (gymnasium 1.x does not load entry points), and the ``module:id`` form that works with every version;
    both in a fresh interpreter that has not imported ``envs``."""
    code = """
import sys
from importlib.metadata import entry_points
import gymnasium
assert "envs" not in sys.modules
env = gymnasium.make("envs.crowd_env:SocialNav-v0", suite="random_crowd")
obs, _ = env.reset(seed=0, options={"index": 0})
assert obs["robot"].shape == (5,)
(ep,) = [e for e in entry_points(group="gymnasium.envs") if e.value.startswith("envs:")]
assert ep.name == "__root__"
ep.load()()
ep.load()()  # idempotent
env = gymnasium.make("SocialNav-v0", suite="circle_crossing")
env.reset(seed=1)
print("ok")
"""
    out = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0 and out.stdout.strip().endswith("ok"), out.stderr[-3000:]


def _run(cmd: str, tmp_path: Path, *extra: str) -> subprocess.CompletedProcess:
    args = [sys.executable, *shlex.split(cmd)[1:], *extra, "run.progress=false"]
    env = {**os.environ, "HYDRA_FULL_ERROR": "1"}
    return subprocess.run(args, cwd=REPO, capture_output=True, text=True, timeout=180, env=env)


def _doc_command(needle: str) -> str:
    (cmd,) = {c for _, c in _all_commands() if needle in c}
    return cmd


def test_readme_one_job_runs(tmp_path):
    cmd = _doc_command("bench.evaluate planner=orca suite=random_crowd")
    out = _run(cmd, tmp_path, "suite.stop=2", f"hydra.run.dir={tmp_path}")
    assert out.returncode == 0, out.stderr[-3000:]
    assert len(pd.read_parquet(tmp_path / "episodes.parquet")) == 2


def test_scenes_doc_yaml_command_runs(tmp_path):
    cmd = _doc_command("bench.evaluate planner=orca suite=yaml:docs/examples/scenes.yaml")
    out = _run(cmd, tmp_path, "suite.stop=1", f"hydra.run.dir={tmp_path}")
    assert out.returncode == 0, out.stderr[-3000:]
    df = pd.read_parquet(tmp_path / "episodes.parquet")
    assert list(df["suite"]) == ["yaml:docs/examples/scenes.yaml"] and list(df["index"]) == [0]


def test_readme_parts_sweep_runs_with_joblib(tmp_path):
    cmd = _doc_command("suite.parts=2 'suite.part=0,1' hydra/launcher=joblib")
    out = _run(cmd, tmp_path, "suite.stop=4", "run.report=false", f"hydra.sweep.dir={tmp_path}")
    assert out.returncode == 0, out.stderr[-3000:]
    jobs = sorted(p.parent.name for p in tmp_path.glob("*/episodes.parquet"))
    assert jobs == [f"planner={p},suite.part={k},suite.parts=2,suite.stop=4" for p in ("orca", "sfm") for k in (0, 1)]
    assert sum(len(pd.read_parquet(tmp_path / j / "episodes.parquet")) for j in jobs) == 8


#: A markdown link or image, ``[text](target)`` / ``![alt](target "title")``: group 1 is the target.
LINK = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
README_MAX_LINES = 260


def _links(text: str) -> list[str]:
    """The targets of every link and image of a markdown text outside fenced blocks and inline code."""
    prose = re.sub(r"`[^`]*`", "", FENCE.sub("", text))
    return LINK.findall(prose)


def test_links_finds_links_and_images_outside_code():
    text = "see [a](docs/a.md#x) and ![f](fig.png \"t\")\n```\n[no](code.md)\n```\n`[no](span.md)` [w](https://x.org)"
    assert _links(text) == ["docs/a.md#x", "fig.png", "https://x.org"]


def test_every_relative_link_and_image_exists():
    """Every relative link and image of README.md and docs/*.md names a file or folder of the tree (resolved
    from the document's folder; a ``#anchor`` is ignored, and so are URLs and in-page anchors)."""
    dead = []
    for path in DOCS:
        for target in _links(_doc_text(path)):
            if re.match(r"[a-z][a-z0-9+.-]*:", target) or target.startswith("#"):
                continue
            file = target.split("#", 1)[0]
            resolved = (path.parent / file).resolve()
            if not resolved.exists() or REPO not in (resolved, *resolved.parents):
                dead.append(f"{path.relative_to(REPO)}: {target}")
    assert not dead, "dead relative links:\n" + "\n".join(dead)


def test_readme_is_short():
    lines = len(_doc_text(REPO / "README.md").splitlines())
    assert lines <= README_MAX_LINES, f"README.md has {lines} lines (at most {README_MAX_LINES})"

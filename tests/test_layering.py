"""The package layering: envs at the bottom, planners and baselines above, bench on top.

Every module of the four packages is parsed (ast) and each import checked: no import runs back up
(envs -> planners / baselines / bench, planners / baselines -> bench), baselines and SoGuDiff do not
import each other (what they share lives in ``planners.base``, ``planners.checkpoints`` or ``envs``), and
no module uses another module's private name (``from m import _x``, or ``m._x`` on an imported module).
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("envs", "planners", "baselines", "bench")
LEVEL = {"envs": 0, "planners": 1, "baselines": 1, "bench": 2}


def modules():
    """(dotted module name, path) of every .py file of the four packages."""
    for pkg in PACKAGES:
        for path in sorted((ROOT / pkg).rglob("*.py")):
            parts = list(path.relative_to(ROOT).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            yield ".".join(parts), path


def imports(name: str, path: Path):
    """(imported module, imported names or None, line, module aliases) of one file, relative imports resolved."""
    tree = ast.parse(path.read_text(), filename=str(path))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out, aliases = [], {}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                out.append((a.name, None, node.lineno))
                aliases[a.asname or a.name.split(".")[0]] = a.name if a.asname else a.name.split(".")[0]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            out.append((module, [a.name for a in node.names], node.lineno))
            for a in node.names:  # `from pkg import module as m`
                aliases[a.asname or a.name] = f"{module}.{a.name}"
    return tree, out, aliases


def top(module: str) -> str:
    return module.split(".")[0]


def is_sogudiff(module: str) -> bool:
    return module == "planners.sogudiff" or module.startswith("planners.sogudiff.")


def test_no_upward_or_sideways_import():
    bad = []
    for name, path in modules():
        _, found, _ = imports(name, path)
        for module, _names, line in found:
            if top(module) not in LEVEL:
                continue
            where = f"{path.relative_to(ROOT)}:{line} imports {module}"
            if LEVEL[top(module)] > LEVEL[top(name)]:
                bad.append(f"{where} (upward)")
            if top(name) == "baselines" and is_sogudiff(module):
                bad.append(f"{where} (baselines -> SoGuDiff)")
            if top(name) == "planners" and top(module) == "baselines":
                bad.append(f"{where} (planners -> baselines)")
    assert not bad, "imports against the layering:\n" + "\n".join(bad)


def test_no_private_name_crosses_a_module():
    own = {name for name, _ in modules()}
    bad = []
    for name, path in modules():
        tree, found, aliases = imports(name, path)
        for module, names, line in found:
            if top(module) not in LEVEL or module == name:
                continue
            for n in names or []:
                if n.startswith("_") and not n.startswith("__"):
                    bad.append(f"{path.relative_to(ROOT)}:{line}: from {module} import {n}")
        modules_here = {a: m for a, m in aliases.items() if m in own and m != name}
        for node in ast.walk(tree):
            if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id in modules_here
                    and node.attr.startswith("_") and not node.attr.startswith("__")):
                bad.append(f"{path.relative_to(ROOT)}:{node.lineno}: {modules_here[node.value.id]}.{node.attr}")
    assert not bad, "private names used outside their module:\n" + "\n".join(bad)


def test_the_checks_see_every_package():
    names = {name for name, _ in modules()}
    assert {"envs", "planners.base", "planners.sogudiff.planner", "baselines.sicnav", "bench.runner"} <= names


def test_runtime_backends_import_only_the_shared_graph():
    """Each sampler backend imports ``runtime.graph`` and no other runtime module (no cycle between backends);
    only ``runtime.sampler``, the registry, knows them all."""
    backends = {"planners.sogudiff.runtime." + b for b in ("fused", "torch_backend", "onnx_backend", "bf16")}
    allowed = {"planners.sogudiff.runtime.graph"}
    bad = []
    for name, path in modules():
        if name not in backends:
            continue
        _, found, _ = imports(name, path)
        for module, _names, line in found:
            if module.startswith("planners.sogudiff.runtime") and module not in allowed:
                bad.append(f"{path.relative_to(ROOT)}:{line} imports {module}")
    assert not bad, "a runtime backend imports another runtime module:\n" + "\n".join(bad)

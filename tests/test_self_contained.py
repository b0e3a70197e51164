"""No .py file cites a document a user of the repository does not have: the design notes, the reference
"facts" sheets (by name, or by a section number after the word) or the shared folder beside the checkout."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SKIP = {".venv", ".git", "results", "outputs", "multirun", "build", "dist"}
# assembled from parts so that this file does not match itself
PATTERNS = [re.compile(p, re.IGNORECASE) for p in (
    r"DESIGN" + r"\.md",
    r"(sogudiff|baselines)-" + r"facts",
    r"\bfacts" + r"'?\s*(section\s*)?[0-9]",
    r"\.\./" + r"shared",
)]


def python_files():
    for path in sorted(ROOT.rglob("*.py")):
        if not SKIP & set(path.relative_to(ROOT).parts):
            yield path


def test_no_python_file_cites_an_outside_document():
    hits = []
    for path in python_files():
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            if any(p.search(line) for p in PATTERNS):
                hits.append(f"{path.relative_to(ROOT)}:{n}: {line.strip()}")
    assert not hits, "references to documents outside the repository:\n" + "\n".join(hits)


def test_the_patterns_catch_what_they_should():
    examples = ("see DESIGN" + ".md section 3", "(sogudiff-" + "fa" + "cts 2.1)", "(fa" + "cts 6.4)",
                "../" + "shared/x")
    for text in examples:
        assert any(p.search(text) for p in PATTERNS), text
    assert not any(p.search("the paper's constants") for p in PATTERNS)

"""bench.diagnostics.equivalence: a candidate identical to the reference is inside every interval and keeps
every direction; one whose pass axis is reversed is caught, cell by cell and as a flipped direction."""

import pandas as pd

from bench.diagnostics.equivalence import compare, markdown
from tests.test_report import fake_rows

STYLES = [(0, 0, 0, 0), (0, 1, 0, 0), (0, -1, 0, 0)]


def _rows(flip_pass: bool = False) -> pd.DataFrame:
    parts = []
    for k, style in enumerate(STYLES):
        rows = fake_rows("sogudiff", "sogudiff", style, "geometric", 60, 1.0, 0.1, seed=k)
        sign = -style[1] if flip_pass else style[1]
        rows["psb"] = 0.6 * sign + 0.1 * (rows["index"] % 3 - 1)  # PSB follows the pass axis
        parts.append(rows)
    return pd.concat(parts, ignore_index=True)


def test_identical_candidate_is_inside_everywhere_and_keeps_directions():
    rows, directions = compare(_rows(), _rows(), n_boot=200)
    assert rows and all(r[-1] for r in rows)
    assert directions == [("pass", "PSB", directions[0][2], directions[0][2], True)]
    assert directions[0][2] > 1.0
    text = markdown(rows, directions, "paper", "fast")
    assert f"{len(rows)} of {len(rows)}" in text


def test_reversed_pass_axis_is_caught():
    rows, directions = compare(_rows(), _rows(flip_pass=True), n_boot=200)
    outside = {(r[0], r[1]) for r in rows if not r[-1]}
    assert outside == {("pass +1", "PSB"), ("pass -1", "PSB")}
    assert directions[0][-1] is False

"""RESULTS.md says what each number is: extrapolated figures labelled where they are printed,
no "vs default" ratio between rows at different accuracies, skipped targets with the reason."""

from __future__ import annotations

from benchmarks.report import work_precision, write_md
from tests.benchmarks._fake import results


def _row(lines: list[str], tool: str) -> str:
    return next(x for x in lines if x.startswith(f"| {tool} |"))


def test_work_precision_labels_and_ratios():
    lines = work_precision(results())
    reached = _row(lines, "numba prange Strang split (2 threads)")
    assert "| 4x (7x) |" in reached and "extrapolated" not in reached
    far = _row(lines, "numba prange EM (2 threads)")
    assert "| - |" in far  # no ratio against a run of another accuracy
    assert "to 2e-4: 3e+03 s (extrapolated)" in far


def test_write_md_has_every_section_and_refreshes_the_headline(tmp_path):
    r = results()
    path = tmp_path / "RESULTS.md"
    write_md(r, path)
    text = path.read_text()
    for title in (
        "README figures",
        "Throughput",
        "Work-precision",
        "Hierarchy",
        "Ideas",
        "Issue 20",
    ):
        assert f"## {title}" in text
    assert "Dropped: numba prange EM (float32): typed float64." in text
    assert "| skipped | not there yet: ['analytic.read_family'] |" in text
    assert r["headline"]["vs_numba"] == 4.0


def test_write_md_leaves_out_suites_that_did_not_run(tmp_path):
    r = results()
    for key in ("work_precision", "hierarchy", "ideas", "targets"):
        del r[key]
    path = tmp_path / "RESULTS.md"
    write_md(r, path)
    assert "## Work-precision" not in path.read_text()


def test_a_contended_run_says_so(tmp_path):
    r = results()
    path = tmp_path / "RESULTS.md"
    write_md(r, path)
    assert "Not contended" in path.read_text()
    r["machine"]["load_end"] = 9.5  # others were running on the 2 cores
    write_md(r, path)
    assert "**These timings were contended**" in path.read_text()


def test_the_bridge_rows_read_their_goal_the_right_way_round():
    from benchmarks.report import bridge
    from benchmarks.targets import _row

    rows = [_row("fragility", 300.0, "s", 320.0), _row("step ratio", 1.0, "x", 6.0)]
    lines = bridge({"bridge": rows})
    assert lines[0] == "## The bridge's fragility curves"
    assert "| fragility | 320 | < 300 s | no |" in lines[6]
    assert "| step ratio | 6 | >= 1 x | yes |" in lines[7]
    assert bridge({}) == []

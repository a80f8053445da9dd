"""The quoted figures are the rows' own numbers: the device speed-up is the ratio of the two
default rows, the headline's ratios those of its rows, and a missing row gives NaN, not a
number from elsewhere."""

from __future__ import annotations

import json
import math

import pytest

from benchmarks.summary import blocks, device_speedup, headline, main, readme_figures, speed
from tests.benchmarks._fake import results


def test_device_speedup_is_the_ratio_at_the_one_device_rows_paths():
    r = results()
    assert device_speedup(r) == pytest.approx(2.0e8 / 1.25e8)  # 4096 paths, not 16384


def test_speed_picks_the_largest_ensemble_and_never_the_one_device_row():
    r = results()
    assert speed(r, "sdesim default") == 2.2e8
    assert speed(r, "sdesim default", 4096) == 2.0e8
    assert speed(r, "sdesim default (1 device)", 4096) == 1.25e8
    assert math.isnan(speed(r, "no such tool"))


def test_headline_from_rows():
    h = headline(results())
    assert h["vs_numba"] == pytest.approx(2.2e8 / 5.5e7)
    assert h["vs_jax_3pt"] == pytest.approx(0.5)
    assert h["work_precision_s"] == 2.0 and h["work_precision_err"] == 1e-4
    assert h["work_precision_numba_strang_vs_default"] == 4.0


def test_the_headline_is_the_default_over_the_numba_peer_of_its_own_step():
    h = headline(results())
    assert h["vs_numba_default"] == pytest.approx(2.2e8 / 4.4e8)
    assert h["vs_numba_default_float32"] == pytest.approx(3.3e8 / 5.5e8)
    assert (h["cpu"], h["vector_bits"]) == ("test cpu", 256)
    first = readme_figures(results())[0]
    assert first.startswith("- **The default step at 0.50x the same algorithm")
    assert "float32: 3.3e+08 against 5.5e+08, 0.60x), on test cpu (256-bit vectors)" in first
    r = results()
    r["throughput"] = [x for x in r["throughput"] if x["dtype"] == "float64"]
    assert "path-steps/s), on test cpu (256-bit vectors), 2 cores" in readme_figures(r)[0]


def test_headline_without_work_precision_has_no_such_keys():
    r = results()
    del r["work_precision"]
    assert "work_precision_s" not in headline(r)


def test_readme_figures_quote_the_run(tmp_path, capsys):
    r = results()
    text = "\n".join(readme_figures(r))
    assert "1.60x as fast on 2 cores" in text
    assert "4x that time" in text
    assert "**extrapolated**, is 3000 s." in text
    r["throughput"][2]["path_steps_per_s"] = 1.0e8  # another run, another sentence
    assert "2.00x as fast" in "\n".join(readme_figures(r))
    path = tmp_path / "results.json"
    path.write_text(json.dumps(r))
    main([str(path)])
    assert "2.00x as fast" in capsys.readouterr().out


def test_blocks_are_the_readme_figures():
    r = results()
    assert blocks(r)["benchmark-figures"] == "\n".join(readme_figures(r))

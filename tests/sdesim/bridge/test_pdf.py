"""The bridge report's first page: every panel drawn from the report's verdict, the page
written, no text below 7 pt."""

import math

import matplotlib.pyplot as plt
import pytest

from analytic.bridge.names import model_name
from analytic.bridge.verdict import peak_acceleration
from sdesim.bridge.pdf import SMALL, plot_bridge
from sdesim.bridge.report import assess_bridge


def test_the_page_opens_with_the_verdict_and_draws_its_numbers(short_report, tmp_path):
    r = short_report
    pdf = tmp_path / "report.pdf"
    fig = plot_bridge(r, pdf)
    assert pdf.stat().st_size > 10_000
    box = fig.axes[0].texts[0].get_text().replace("\n", " ")
    assert box == r.verdict.first_line()
    titles = [ax.get_title(loc="left") + ax.get_title(loc="right") for ax in fig.axes]
    assert "(a) north span L1: every model's critical crowd" in titles
    assert "(b) north span L1: response as the crowd grows" in titles
    assert "(c) check these first" in titles
    # (a): a marker per model that applies, at its critical crowd, the headline's name bold
    forest = next(ax for ax in fig.axes if ax.get_title(loc="right").startswith("(a)"))
    by = r.by_model[0]
    drawn = {
        round(float(ln.get_xdata()[0]), 6) for ln in forest.get_lines() if len(ln.get_xdata()) == 1
    }
    assert {round(v, 6) for v in by.values() if math.isfinite(v)} <= drawn
    bold = [t.get_text() for t in forest.get_yticklabels() if t.get_weight() == "bold"]
    assert bold == [model_name(r.verdict.headline.model) + "\n(headline)"]
    # (b): the curve is the headline model's stationary peak
    comfort = next(ax for ax in fig.axes if ax.get_title(loc="left").startswith("(b)"))
    line = comfort.get_lines()[0]
    n, a = line.get_xdata(), line.get_ydata()
    mv = r.verdict.modes[0]
    want = peak_acceleration(
        r.bridge, mv.model, r.file.synchrony, float(n[5]), r.modes[0].force_per_walker_n
    )
    assert a[5] == pytest.approx(want, rel=1e-12)
    sizes = [t.get_fontsize() for ax in fig.axes for t in ax.texts]
    sizes += [
        t.get_fontsize() for ax in fig.axes for t in ax.get_xticklabels() + ax.get_yticklabels()
    ]
    assert min(sizes) >= SMALL


def test_panels_without_their_runs_say_so(short_strogatz, cheap_grids):
    r = assess_bridge(short_strogatz, check=False, synchrony=False, response=False)
    fig = plot_bridge(r)
    texts = [t.get_text() for ax in fig.axes for t in ax.texts]
    assert "not studied: run with --sensitivity" in texts
    assert "no [synchrony] section" in texts
    plt.close(fig)

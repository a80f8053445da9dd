"""The report's further pages: the tornado charts on one axis with the inputs' names, the
headline model among them, every page in the PDF."""

import math
from dataclasses import replace

import matplotlib.pyplot as plt

from analytic.bridge.names import input_name
from analytic.bridge.sensitivity import InputRange, Sensitivity, SensitivityRow
from sdesim.bridge.pages import TORNADO_MODELS, sensitivity_page, write_bridge_pages


def _with_sensitivity(r):
    """The short report with a made-up one-at-a-time study: two inputs, every model moved."""
    base = {m: v for m, v in r.by_model[0].items()}
    rows = (
        SensitivityRow(
            InputRange("modes[0].damping_ratio", 0.0075, 0.005, 0.01, "default"),
            {m: (0.7 * v, 1.3 * v) for m, v in base.items()},
        ),
        SensitivityRow(
            InputRange("crowd.pedestrian_k_n_s_m", 300.0, 210.0, 390.0, "default"),
            {m: (1.5 * v, 0.6 * v) for m, v in base.items()},
        ),
    )
    return replace(r, sensitivity=Sensitivity(r.bridge.mode, base, rows), sobol=())


def test_the_tornados_share_one_axis_and_name_their_inputs(short_report):
    r = _with_sensitivity(short_report)
    fig = sensitivity_page(r)
    tornados = [ax for ax in fig.axes if ax.get_title(loc="left").count("N* =")]
    head = r.verdict.headline.model
    assert len(tornados) == len(TORNADO_MODELS) + (head not in TORNADO_MODELS)
    assert len({ax.get_xlim() for ax in tornados}) == 1
    # the widest bar (+50 %, k at its low end) fits the shared axis
    assert tornados[0].get_xlim()[1] >= 50.0
    labels = {t.get_text().split("\n")[0] for ax in tornados for t in ax.get_yticklabels()}
    assert (
        input_name("modes[0].damping_ratio") in labels
        and "damping ratio zeta [-] (mode 1)" in labels
    )
    plt.close(fig)


def test_every_page_goes_into_the_pdf(short_report, tmp_path):
    r = _with_sensitivity(short_report)
    (pdf,) = write_bridge_pages(r, tmp_path / "r.pdf")
    data = pdf.read_bytes()
    assert data.count(b"/Type /Page") - data.count(b"/Type /Pages") == 2  # page 1, sensitivity
    pngs = write_bridge_pages(r, tmp_path / "r.png")
    assert [p.name for p in pngs] == ["r.png", "r-sensitivity.png"]
    assert all(math.isfinite(p.stat().st_size) and p.stat().st_size > 1000 for p in pngs)

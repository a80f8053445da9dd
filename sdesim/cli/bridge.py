"""``sdesim bridge``: a real bridge in physical units (docs/bridge.md)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from sdesim.cli.flags import add_common
from sdesim.cli.output import Printed


def add_bridge(sub: Any) -> None:
    p = sub.add_parser("bridge", help="assess a real bridge given in physical units (TOML)")
    p.add_argument("file", type=Path)
    p.add_argument(
        "--plot", type=Path, default=None, help="one-page report of the assessment (PDF, PNG)"
    )
    p.add_argument("--no-response", action="store_true", help="skip the forced-response ensemble")
    p.add_argument(
        "--mode",
        default=None,
        metavar="NAME",
        help="the lateral mode (of the file's [[modes]]) the top-level keys, the forced "
        "response and the danger map are for (default: the first)",
    )
    p.add_argument(
        "--no-check",
        action="store_true",
        help="skip the Monte Carlo check of each mode's critical crowd",
    )
    p.add_argument(
        "--no-synchrony", action="store_true", help="skip the synchrony model's crowd sweep"
    )
    p.add_argument(
        "--fragility",
        action="store_true",
        help="fragility curves: P(peak lateral acceleration > each comfort limit | N walkers) "
        "over random crowds (JSON fragility; a page of the --plot)",
    )
    p.add_argument(
        "--sensitivity",
        action="store_true",
        help="how far each model's critical crowd moves with each estimated input: one at a "
        "time, then Sobol indices (JSON sensitivity, sobol; a page of the --plot)",
    )
    p.add_argument(
        "--sobol-samples",
        type=int,
        default=None,
        metavar="N",
        help="base samples of the Sobol indices, a power of two (default 64)",
    )
    p.add_argument(
        "--design-chart",
        type=Path,
        default=None,
        metavar="PATH",
        help="critical crowd against the lateral frequency 0.3-2 Hz per model (PDF, PNG; "
        "also the last page of --plot)",
    )
    add_common(p)
    p.set_defaults(handler=bridge)


def bridge(a: argparse.Namespace) -> Printed:
    from sdesim._io import check_figure_path
    from sdesim.bridge import assess_bridge
    from sdesim.bridge.pages import write_bridge_pages
    from sdesim.bridge.report import Studies

    if a.design_chart is not None:
        check_figure_path("--design-chart", a.design_chart)
    quiet = a.quiet or a.json
    studies = Studies(fragility=a.fragility, sensitivity=a.sensitivity)
    if a.sobol_samples is not None:
        studies = Studies(a.fragility, a.sensitivity, a.sobol_samples)
    report = assess_bridge(
        a.file,
        mode=a.mode,
        check=not a.no_check,
        synchrony=not a.no_synchrony,
        response=not a.no_response,
        progress=None if quiet else (lambda msg: print(msg, file=sys.stderr)),
        studies=studies,
    )
    after: dict[str, Any] = {}
    design = None
    if a.design_chart is not None:  # drawn alone and as the PDF's last page
        from analytic.bridge.design import design_chart

        design = design_chart(report.file, a.mode)
    if a.plot:
        after["plot"] = str(a.plot)
        pages = write_bridge_pages(report, a.plot, design)
        if len(pages) > 1:
            after["plot_pages"] = [str(p) for p in pages]
    if design is not None:
        from sdesim.bridge.design_chart import plot_design_chart

        plot_design_chart(design, a.design_chart)
        after["design_chart"] = str(a.design_chart)
    return Printed(report, after=after)

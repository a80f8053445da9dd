"""Draw docs/figures/moment-spectrum.png: Lambda(p) over p in [-2, 6] at the benchmark point
(eta, omega, b, Omega, gamma) = (0.005, 0.5, 0.1, 1.0, 0.5), analytic (the angle-phase
eigenproblem, analytic.moment_lyapunov, on a fine grid of p) against the Monte Carlo
(sdesim.moment_spectrum: points with their 95 % intervals), with the almost-sure exponent as
the tangent at p = 0 and the stability index delta, Lambda(delta) = 0.

Usage: ``python docs/figures/moment_spectrum.py [--paths N] [--t-end T]`` (defaults 4096 and
1000: some minutes on two cores).  The figure is a PNG, not compared byte for byte; the
analytic numbers docs/moments.md prints beside it are a generated block (docs/blocks.py,
``moment-spectrum``), checked by ``python docs/generate.py --check``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

POINT = (0.005, 0.5, 0.1, 1.0, 0.5)
MC_P = (-2.0, -1.5, -1.0, -0.5, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0)
OUT = Path(__file__).resolve().parent / "moment-spectrum.png"


def main(argv: list[str] | None = None) -> Path:
    from analytic import lyapunov_exponent, moment_lyapunov, stability_index
    from sdesim import moment_spectrum
    from sdesim._io import save_figure
    from sdesim.plots import plt

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--paths", type=int, default=4096)
    ap.add_argument("--t-end", type=float, default=1000.0)
    ap.add_argument("--out", type=Path, default=OUT)
    a = ap.parse_args(argv)
    ps = np.linspace(-2.0, 6.0, 33)
    exact = [moment_lyapunov(POINT, float(p)).moment_exponent for p in ps]
    lam = lyapunov_exponent(POINT).lyapunov
    delta = stability_index(POINT).stability_index
    mc = moment_spectrum(*POINT, p=MC_P, paths=a.paths, t_end=a.t_end, progress=False)
    mid = np.asarray(mc.Lambda_mc)
    lo = mid - np.asarray([c[0] for c in mc.Lambda_mc_ci95])
    hi = np.asarray([c[1] for c in mc.Lambda_mc_ci95]) - mid
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.plot(ps, exact, "k-", lw=1.2, label=r"analytic $\Lambda(p)$ (angle-phase eigenproblem)")
    ax.errorbar(MC_P, mid, yerr=[lo, hi], fmt="o", ms=4, capsize=2, color="tab:orange",
                label=f"Monte Carlo, 95 % ({a.paths} paths, T = {a.t_end:g})")  # fmt: skip
    span = np.linspace(-1.0, 1.0, 11)
    ax.plot(span, lam * span, "g--", lw=0.9, label=rf"tangent at 0: $\lambda$ = {lam:+.4g}")
    if delta is not None:
        ax.plot([delta], [0.0], "bs", mfc="none", label=rf"stability index $\delta$ = {delta:.4g}")
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.axvline(0.0, color="0.6", lw=0.6)
    ax.set_xlabel("moment order p")
    ax.set_ylabel(r"$\Lambda(p)$ = growth rate of E|x|$^p$ [1/s]")
    ax.set_title(
        r"$\eta$ = 0.005, $\omega$ = 0.5, b = 0.1, $\Omega$ = 1, $\gamma$ = 0.5", fontsize=9
    )
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    out = save_figure(fig, a.out, dpi=150)
    plt.close(fig)
    for q, m, (lo_q, hi_q) in zip(MC_P, mc.Lambda_mc, mc.Lambda_mc_ci95, strict=True):
        print(f"p = {q:+5.2f}: Monte Carlo {m:+.5e} [{lo_q:+.5e}, {hi_q:+.5e}]")
    return out


if __name__ == "__main__":
    print(main())

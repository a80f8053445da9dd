"""Saved Monte Carlo runs: write one (with its provenance), read it back, plot it."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from sdesim._io import provenance, save_figure, to_json, write_atomic


def run_settings(r: Any) -> dict[str, Any]:
    """What a run was asked to do: the point, the ensemble and the numerics."""
    return {
        **r.params,
        "paths": r.paths,
        "t_end": r.t_end,
        "dt": r.dt,
        "scheme": r.scheme,
        "estimator": r.estimator,
        "seed": r.seed,
        "dtype": r.dtype,
        "save_every": r.save_every,
        "scheme_variant": r.variant,
        "noise": r.noise,
        "devices": len(r.config.sampling.devices),
    }


def run_result(r: Any) -> dict[str, Any]:
    """What a run found: the rate, its interval and how it was estimated."""
    return {
        "growth_rate": r.growth_rate,
        "ci95": list(r.ci95),
        "stable": r.stable,
        "estimator_reason": r.estimator_reason,
        "window": list(r.estimate.window),
        "half_width": r.half_width,
        "systematic": r.estimate.systematic,
        "error_budget": r.estimate.budget.as_dict(),
        "stopped_because": r.stopped_because,
        "looks": r.looks,
        "decision": r.decision,
        "population_bias": r.estimate.population_bias,
        "t_end_asked": r.t_end_asked,
    }


def save_run(path: str | Path, r: Any, **extra: Any) -> Path:
    """Save a :class:`~sdesim.SimulationResult` as ``.npz``: curves, rate, interval, metadata.

    The metadata (parameters, scheme, seed, estimator, package version, time of run) is a JSON
    string under the key ``meta``; the file is written under a temporary name and renamed.
    """
    meta = provenance(**run_settings(r))
    meta["result"] = run_result(r)
    meta.update(extra)
    arrays = {"times": r.times, "log_mean_q": r.log_mean_q, "group_log_mean_q": r.group_log_mean_q}
    if r.forced is not None:
        arrays["forced_rms_theta"] = r.forced.rms_theta

    def writer(tmp: Path) -> None:
        with tmp.open("wb") as fh:
            np.savez_compressed(fh, meta=np.array(to_json(meta)), **arrays)

    return write_atomic(path, writer)


def load_run(path: str | Path) -> dict[str, Any]:
    """Read back what :func:`save_run` wrote: ``{"meta": dict, "times": ..., ...}``."""
    with np.load(path, allow_pickle=False) as z:
        out: dict[str, Any] = {k: z[k] for k in z.files if k != "meta"}
        out["meta"] = json.loads(str(z["meta"]))
    return out


def plot_run(path: str | Path, r: Any, *, analytic_rate: float | None = None) -> Path:
    """log E[Q](t) with the fitted slope (and the analytic one) over the fitting window."""
    from sdesim.plots import plt

    if isinstance(r, dict):  # a loaded run
        times, logq, meta = r["times"], r["log_mean_q"], r["meta"]
        rate, window = meta["result"]["growth_rate"], meta["result"]["window"]
        params = meta["parameters"]
        if analytic_rate is None and "analytic" in meta:
            analytic_rate = meta["analytic"]["growth_rate"]
    else:
        times, logq, rate, window, params = (
            r.times,
            r.log_mean_q,
            r.growth_rate,
            r.estimate.window,
            r.params,
        )
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(times, logq / np.log(10), "k-", lw=0.9, label="Monte Carlo log10 E[Q]")
    m = (times >= window[0]) & (times <= window[1])
    tm = times[m]
    y0 = logq[m].mean()
    ax.plot(tm, (y0 + rate * (tm - tm.mean())) / np.log(10), "b--", lw=1, label=f"fit {rate:+.5g}")
    if analytic_rate is not None:
        ax.plot(
            tm,
            (y0 + analytic_rate * (tm - tm.mean())) / np.log(10),
            "r:",
            lw=1.2,
            label=f"analytic {analytic_rate:+.5g}",
        )
    ax.set_xlabel("t")
    ax.set_ylabel(r"$\log_{10} E[\theta^2 + \theta\dot\theta + \dot\theta^2]$")
    ax.set_title(", ".join(f"{k} = {params[k]:g}" for k in ("eta", "omega", "b", "Omega", "gamma")))
    ax.legend(fontsize=8)
    fig.tight_layout()
    out = save_figure(fig, path, dpi=150)
    plt.close(fig)
    return out


__all__ = ["load_run", "plot_run", "run_result", "run_settings", "save_run"]

"""The tools under test, one registry for every suite: sdesim's schemes and the peers.

A :class:`Tool` knows how to make one run of a given size and measure it (:meth:`Tool.measure`
-> :class:`Run`: rate, half-width, run and compile seconds), which scheme's exact discrete bias
it shares (for planning work-precision runs), and the hardware it ran on in words.  Labels
are the ``tool`` values of ``results.json`` (other tools match them by prefix).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import jax

from benchmarks import baselines as B
from benchmarks.numba_peer import NUMBA_DEFAULT, numba_default
from benchmarks.problem import PT, estimate
from benchmarks.timing import timed

__all__ = ["Run", "Tool", "sdesim_call", "tools"]


@dataclass(frozen=True)
class Run:
    """One measured run.  ``run_s``: wall time of the run, compilation apart [s];
    ``compile_s``: the compilation a cold process spends on it [s]; ``cpu_s``: CPU time of the
    run [s]; ``rate`` and ``half_width``: the tool's own estimate from its own ensemble
    [1/time]."""

    paths: int
    t_end: int
    dt: float
    save_every: float
    dtype: str
    rate: float
    half_width: float
    run_s: float
    compile_s: float
    cpu_s: float
    estimator: str = "plain"

    @property
    def path_steps(self) -> int:
        return self.paths * round(self.t_end / self.dt)

    @property
    def path_steps_per_s(self) -> float:
        return self.path_steps / self.run_s

    @property
    def cpu_over_wall(self) -> float:
        return self.cpu_s / self.run_s


def sdesim_call(paths, t_end, dt, dtype, *, scheme="default", devices=None, **kw) -> Any:
    """A user's call of :func:`sdesim.simulate_batch` at the benchmark point: the package's
    defaults (chunk included) but for what is named here; the plain estimator, as for peers."""
    from sdesim import simulate_batch

    kw = dict(
        paths=paths,
        t_end=float(t_end),
        dt=dt,
        scheme=scheme,
        estimator="plain",
        dtype=dtype,
        progress=False,
        devices=devices,
        **kw,
    )
    return simulate_batch([PT], **kw)[0]


@dataclass(frozen=True)
class Tool:
    """A tool under test.

    name : its label.
    bias_kind, noise : the scheme whose exact discrete rate
        (:func:`sdesim.scheme_growth_rate`) its bias is, and that scheme's noise law
        (``'shark'``: diffrax's ShARK, fitted from deterministic runs).
    hardware : where it runs, in words (the same 2 CPU devices or cores for all but numpy).
    make : ``(paths, t_end, dt, dtype, save_every) -> Prepared`` for a peer; ``None`` for sdesim.
    scheme, devices : sdesim's scheme and devices (sdesim tools only).
    pace : nominal path-steps/s on 2 cores, to size calibration runs (never reported).
    quick : in ``--quick``'s work-precision subset.
    reference : the row every ratio divides by (the default on all devices).
    needs : the module a peer imports (``pip install .[bench]``), or ``None``.
    note : what a reader of its work-precision row must know (a bias model that is not exact).
    """

    name: str
    bias_kind: str
    noise: str
    hardware: str
    make: Callable[..., B.Prepared] | None = None
    scheme: str = "default"
    devices: int | None = None
    pace: float = 5e7
    quick: bool = False
    reference: bool = False
    needs: str | None = None
    note: str = ""

    def missing(self) -> str | None:
        """Why the tool cannot run here (its module is not installed), or ``None``."""
        if self.needs is None:
            return None
        try:
            __import__(self.needs)
        except ImportError:
            return f"{self.needs} not installed (pip install .[bench])"
        return None

    @property
    def is_sdesim(self) -> bool:
        return self.make is None

    def measure(self, paths: int, t_end: int, dt: float, dtype: str, save_every: float) -> Run:
        """One run of this size, measured (sdesim: its program cache as it stands)."""
        size = dict(paths=paths, t_end=t_end, dt=dt, save_every=save_every, dtype=dtype)
        if self.make is None:
            t = timed(
                lambda: sdesim_call(
                    paths,
                    t_end,
                    dt,
                    dtype,
                    scheme=self.scheme,
                    devices=self.devices,
                    save_every=save_every,
                )
            )
            r = t.out
            return Run(
                **size,
                rate=r.growth_rate,
                half_width=r.half_width,
                run_s=t.wall_s - r.compile_s,
                compile_s=r.compile_s,
                cpu_s=t.cpu_s,
                estimator=r.estimator,
            )
        with jax.enable_x64(dtype == "float64"):
            prep = self.make(paths, t_end, dt, dtype, save_every)
            compile_s = prep.compile()
            t = timed(lambda: estimate(prep.run(), paths, save_every))
        return Run(
            **size,
            rate=t.out[0],
            half_width=t.out[1],
            run_s=t.wall_s,
            compile_s=compile_s,
            cpu_s=t.cpu_s,
        )


def _sdesim_tools(ndev: int) -> list[Tool]:
    both = f"{ndev} devices"
    return [
        Tool(
            f"sdesim default ({both})",
            "default",
            "three-point",
            both,
            pace=2e8,
            quick=True,
            reference=True,
        ),
        Tool(
            "sdesim default (1 device)", "default", "three-point", "1 device", devices=1, pace=1.2e8
        ),
        Tool(
            f"sdesim strang, gaussian ({both})",
            "strang",
            "gaussian",
            both,
            scheme="strang",
            pace=2.5e7,
        ),
        Tool(f"sdesim euler ({both})", "euler", "gaussian", both, scheme="euler"),
        Tool(
            f"sdesim milstein ({both})",
            "euler",
            "gaussian",
            both,
            scheme="milstein",
            pace=8e7,
            note="Milstein's plan uses Euler's bias (its state has no exact discrete rate)",
        ),
    ]


SHARK_NOTE = (
    "ShARK's plan uses its bias at b = 0 (deterministic runs), a lower bound: its "
    "extrapolated time is one too"
)


def _diffrax_tools(ndev: int) -> list[Tool]:
    both = f"{ndev} devices"

    def dfx(solver: str, bm: str) -> Tool:
        return Tool(
            f"diffrax {solver} {bm} ({both})",
            "euler" if solver == "euler" else "shark",
            "gaussian",
            both,
            lambda n, t, h, d, s, so=solver, b=bm: B.diffrax_solver(n, t, h, so, b, d, ndev, s),
            pace=(8e6 if solver == "euler" else 4e6) / (10 if bm == "vbt" else 1),
            needs="diffrax",
            note="" if solver == "euler" else SHARK_NOTE,
        )

    return [
        dfx("euler", "unsafe"),
        dfx("euler", "vbt"),
        dfx("shark", "unsafe"),
        dfx("shark", "vbt"),
    ]


def _loop_tools(ndev: int) -> list[Tool]:
    both, cores = f"{ndev} devices", f"{ndev} threads"
    return [
        Tool(
            f"jax lax.scan EM ({both})",
            "euler",
            "gaussian",
            both,
            lambda n, t, h, d, s: B.jax_scan_em(n, t, h, d, ndev, s),
        ),
        Tool(
            f"jax lax.scan EM, three-point, poly cos ({both})",
            "euler",
            "three-point",
            both,
            lambda n, t, h, d, s: B.jax_scan_em_three_point(n, t, h, d, ndev, s),
            pace=3e8,
            quick=True,
        ),
        Tool(
            f"{NUMBA_DEFAULT} ({cores})",
            "default",
            "three-point",
            cores,
            lambda n, t, h, d, s: numba_default(n, t, h, d, save_every=s),
            pace=4e8,
            quick=True,
            needs="numba",
            note="the default's algorithm; xorshift64* per lane, not bit-identical across layouts",
        ),
        Tool(
            f"numba prange EM ({cores})",
            "euler",
            "gaussian",
            cores,
            lambda n, t, h, d, s: B.numba_loop(n, t, h, d, save_every=s),
            needs="numba",
        ),
        Tool(
            f"numba prange Strang split ({cores})",
            "strang",
            "gaussian",
            cores,
            lambda n, t, h, d, s: B.numba_loop(n, t, h, d, scheme="strang", save_every=s),
            pace=2.7e7,
            quick=True,
            needs="numba",
        ),
        Tool(
            "numpy loop EM (1 core: numpy runs no loop in parallel)",
            "euler",
            "gaussian",
            "1 core",
            lambda n, t, h, d, s: B.numpy_loop(n, t, h, d, save_every=s),
            pace=3e7,
        ),
    ]


def tools(ndev: int | None = None) -> list[Tool]:
    """Every tool, sdesim's first (the default on all devices is the reference)."""
    n = ndev or len(jax.devices())
    return _sdesim_tools(n) + _loop_tools(n) + _diffrax_tools(n)

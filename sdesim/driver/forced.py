"""The forced response of eq. (6): the RMS of ``th`` over paths, with no renormalisation
(the equation is affine in ``(th, th')``), for the bridge's accelerations and millimetres."""

from __future__ import annotations

from typing import Any

import jax

from analytic._validate import check_positive, check_real
from sdesim.driver.config import make_config
from sdesim.driver.loops import Meter, SquareSums, run_chunks
from sdesim.driver.mesh import resolve_devices
from sdesim.driver.points import eq8_points
from sdesim.driver.results import ForcedResponse, forced
from sdesim.driver.subject import initial_state
from sdesim.schemes import Scheme, resolve

__all__ = ["forced_response"]


def forced_response(
    eta: float,
    omega: float,
    b: float,
    Omega: float,
    gamma: float,
    eps3: float,
    *,
    paths: int = 4096,
    t_end: float = 200.0,
    dt: float = 0.05,
    scheme: str | Scheme = "default",
    noise: str = "auto",
    seed: int = 0,
    dtype: str = "float64",
    save_every: float = 1.0,
    progress: bool = True,
    chunk: int = 8192,
    x0: Any = (0.0, 0.0),
    devices: Any = None,
    sync_amplitude: float | None = None,
) -> ForcedResponse:
    """RMS response ``sqrt(E[th^2](t))`` of the forced eq. (6) over paths.

    ``th'' + eta th' + omega^2 [1 + b cos(psi)] th = eps3 cos(psi)``. The equation is affine in
    ``(th, th')``, so no renormalisation: meant for stable points or moderate growth; an
    overflow raises :class:`SimulationOverflowError` with the time it happened. Default initial
    state is at rest (``x0 = (0, 0)``). Parameters as in :func:`sdesim.simulate`.

    ``sync_amplitude`` (model extension, off by default): the crowd synchronises with the deck
    as it moves, so the phase noise falls with each path's amplitude envelope as
    :func:`sdesim.model.synchronised_gamma` says, with ``A_sync = sync_amplitude`` [rad]: free
    walking (``gamma``) at small amplitude, near lock-in (``gamma -> 0``) well above
    ``A_sync``.  The law and its scale are this package's choice, not the paper's.

    Examples
    --------
    >>> r = forced_response(0.005, 0.5, 0.1, 1.0, 0.5, 1.0, paths=64, t_end=20.0, progress=False)
    >>> r.rms_theta.shape, bool(r.rms_theta[-1] > 0)
    ((21,), True)
    """
    amplitude = float(check_real("eps3", eps3))
    pts = eq8_points([(eta, omega, b, Omega, gamma)], seed, amplitude)
    cfg = make_config(
        pts,
        paths=paths,
        t_end=t_end,
        dt=dt,
        scheme=scheme,
        noise=noise,
        estimator="plain",
        dtype=dtype,
        save_every=save_every,
        chunk=chunk,
        replicas=2,
        x0=initial_state(x0, 2, zero=True),
        window=None,
        devices=resolve_devices(devices),
        homogeneous=False,
    )
    sync = (
        0.0 if sync_amplitude is None else float(check_positive("sync_amplitude", sync_amplitude))
    )
    sch, law = resolve(cfg.method.scheme, cfg.method.noise, float(gamma))
    with jax.enable_x64(cfg.sampling.dtype == "float64"):
        acc = SquareSums(cfg, 1)
        sq = run_chunks(acc, pts, cfg, sch, law, Meter(), progress=progress, sync_amplitude=sync)
    return forced(cfg.grid.times, sq[0], amplitude, cfg.sampling.paths)

"""Runs the cases of test_sharding.py in a fresh process (the device layout is fixed at jax start).

    python _sharding_worker.py OUT.npz [--devices N] [--process I --processes P --port PORT]
                               [--long]

``--devices N`` gives this process N host devices (``jax_num_cpu_devices``); ``--process``
joins a ``jax.distributed`` run on 127.0.0.1:PORT; ``--long`` runs :func:`long_case` instead
of :func:`cases`. Results go to ``OUT.npz`` as flat arrays.
"""

from __future__ import annotations

import argparse


def cases(devices=None) -> dict:
    """Small runs covering every program (plain, robust, forced), padding and both dtypes."""

    from sdesim import forced_response, simulate, simulate_batch

    kw = dict(t_end=30.0, seed=7, progress=False, devices=devices)
    out = {}

    def keep(name, r):
        out.update(_kept(name, r))

    # 1000 paths in chunks of 256: several chunks, the last one padded
    keep(
        "plain", simulate(0.005, 0.5, 0.1, 1.0, 0.5, paths=1000, chunk=256, estimator="plain", **kw)
    )
    # 3 populations per chunk: rounded up to a multiple of the devices, the extra dropped
    keep(
        "robust", simulate(0.005, 1.0, 0.3, 1.0, 1.0, paths=512, chunk=96, estimator="robust", **kw)
    )
    for k, r in enumerate(
        simulate_batch(
            [(0.005, 0.5, 0.1, 1.0, 0.0), (0.005, 0.5, 0.2, 1.0, 0.5)],
            paths=300,
            dtype="float32",
            **kw,
        )
    ):
        keep(f"batch32_{k}", r)
    keep(
        "euler",
        simulate(0.005, 0.5, 0.1, 1.0, 0.5, paths=256, scheme="euler", estimator="plain", **kw),
    )
    keep(
        "strang_gaussian",
        simulate(0.005, 0.5, 0.1, 1.0, 0.5, paths=300, noise="gaussian", estimator="plain", **kw),
    )
    out["forced/rms_theta"] = forced_response(
        0.05, 0.5, 0.1, 1.0, 0.5, 0.01, paths=700, t_end=20.0, progress=False, devices=devices
    ).rms_theta
    return out


def _kept(name: str, r) -> dict:
    import numpy as np

    return {
        f"{name}/growth_rate": np.float64(r.growth_rate),
        f"{name}/ci95": np.asarray(r.ci95),
        f"{name}/log_mean_q": r.log_mean_q,
        f"{name}/group_log_mean_q": r.group_log_mean_q,
    }


def long_case() -> dict:
    """The default chunk (8192 paths over all devices: 4096 a device on one, 2048 on two) of
    4096 paths to T = 600, where the blocks' octaves have spread apart (their largest is no
    longer 0): the run whose ``log_mean_q`` once moved by 1.8e-15 with the device count."""
    from sdesim import simulate

    r = simulate(
        0.005,
        0.5,
        0.1,
        1.0,
        0.5,
        paths=4096,
        t_end=600.0,
        seed=7,
        estimator="plain",
        progress=False,
    )
    out = _kept("long", r)
    d = r.diagnostics
    assert d is not None  # a plain run's
    out["long/diagnostics"] = [float(getattr(d, f)) for f in d.__dataclass_fields__]
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--devices", type=int, default=1)
    ap.add_argument("--process", type=int)
    ap.add_argument("--processes", type=int, default=2)
    ap.add_argument("--port", type=int)
    ap.add_argument("--long", action="store_true")
    a = ap.parse_args()

    import jax

    jax.config.update("jax_num_cpu_devices", a.devices)
    if a.process is not None:
        jax.distributed.initialize(
            coordinator_address=f"127.0.0.1:{a.port}",
            num_processes=a.processes,
            process_id=a.process,
        )
    import numpy as np

    res = long_case() if a.long else cases()
    res["layout"] = np.asarray([jax.process_count(), len(jax.devices())])
    np.savez(a.out, **res)
    if a.process is not None:
        jax.distributed.shutdown()


if __name__ == "__main__":
    main()

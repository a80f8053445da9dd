"""A small results dict of the shape the suites write, with round numbers a test can check."""

from __future__ import annotations


def _tp(tool: str, paths: int, speed: float, dtype: str = "float64") -> dict:
    return dict(
        tool=tool,
        hardware="2 devices",
        paths=paths,
        t_end=100,
        dt=0.05,
        save_every=1.0,
        dtype=dtype,
        wall_s=1.0,
        compile_s=0.5,
        cpu_over_wall=1.9,
        path_steps_per_s=speed,
        rate=-1e-4,
        half_width=1e-3,
        note="",
    )


def _wp(tool: str, time_s: float, reached: bool, **kw) -> dict:
    row = dict(
        tool=tool,
        hardware="2 devices",
        reference=tool.startswith("sdesim default"),
        time_s=time_s,
        run_s=time_s - 1.0,
        compile_s=1.0,
        dt=0.2,
        paths=65536,
        bias=1e-5,
        half_width=9e-5 if reached else 1e-3,
        err=1e-4 if reached else 3e-3,
        target_reached=reached,
        how="measured" if reached else "measured at a reachable accuracy",
        runs=1,
        estimator="plain",
        planned_bias=4e-5,
        save_cost_steps=10.0,
        step_s=1e-8,
        save_s=1e-7,
        note="",
    )
    row.update(kw)
    return row


MACHINE = dict(
    cpu="test cpu",
    vector_bits=256,
    cores=2,
    affinity=2,
    python="3",
    jax="0",
    jax_devices=["a", "b"],
    numpy="2",
    numba="0",
    diffrax="0",
    scipy="1",
    load_start=0.5,
    load_end=0.7,
)


def _throughput() -> list[dict]:
    return [
        _tp("sdesim default (2 devices)", 4096, 2.0e8),
        _tp("sdesim default (2 devices)", 16384, 2.2e8),
        _tp("sdesim default (1 device)", 4096, 1.25e8),
        _tp("numba prange EM (2 threads)", 16384, 5.5e7),
        _tp("jax lax.scan EM, three-point, poly cos (2 devices)", 16384, 4.4e8),
        _tp("diffrax euler unsafe (2 devices)", 4096, 8e6),
        _tp("numba default step, 64 lanes (2 threads)", 16384, 4.4e8),
        _tp("sdesim default (2 devices)", 16384, 3.3e8, "float32"),
        _tp("numba default step, 64 lanes (2 threads)", 16384, 5.5e8, "float32"),
    ]


def _work_precision() -> list[dict]:
    far = dict(
        extrapolated_time_s=3000.0,
        extrapolated_dt=1e-3,
        extrapolated_paths=40000,
        extrapolated_vs_default=1500.0,
    )
    return [
        _wp("sdesim default (2 devices)", 2.0, True, vs_default=1.0, vs_default_run=1.0),
        _wp("numba prange Strang split (2 threads)", 8.0, True, vs_default=4.0, vs_default_run=7.0),
        _wp(
            "numba prange EM (2 threads)", 11.0, False, vs_default=None, vs_default_run=None, **far
        ),
    ]


def _hierarchy() -> list[dict]:
    row = dict(ours="a", naive="b", note="")
    return [
        dict(
            row,
            task="stability chart (161 omegas, 101 x 51 grid)",
            ours_s=1.5,
            naive_s=20.0,
            speedup=20.0 / 1.5,
        ),
        dict(
            row,
            task="Figs. 2-6 (sdesim.reproduce.reproduce(['all']))",
            ours_s=46.0,
            naive_s=None,
            speedup=None,
        ),
    ]


def _targets() -> list[dict]:
    return [
        dict(
            target="built-in",
            goal=3e8,
            unit="path-steps/s",
            value=2.2e8,
            meets=False,
            status="measured",
            note="",
        ),
        dict(
            target="hierarchy",
            goal=1.0,
            unit="s",
            value=None,
            meets=None,
            status="skipped",
            note="not there yet: ['analytic.read_family']",
        ),
    ]


def results() -> dict:
    return dict(
        machine=dict(MACHINE),
        quick=False,
        total_s=100.0,
        suite_runs={"throughput": dict(quick=False, seconds=60.0, when="now")},
        throughput=_throughput(),
        throughput_dropped=[dict(tool="numba prange EM", dtype="float32", why="typed float64")],
        work_precision=_work_precision(),
        work_precision_setup=dict(
            tol=2e-4,
            t_end=1000,
            save_every=5.0,
            budget_s=60.0,
            reach_budget_s=10.0,
            hierarchy=-1.714e-4,
        ),
        hierarchy=_hierarchy(),
        ideas=[dict(idea="default", path_steps_per_s=2e8, ratio=1.0, rate=1e-7, half_width=1e-4)],
        targets=_targets(),
    )

"""The chunk programs' compilation: XLA's CPU options change the code, not the numbers."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from sdesim import simulate
from sdesim.driver import mesh

ETA = 0.005


@pytest.mark.parametrize("bits", [512, 256, None])
def test_options_are_for_cpu_devices_and_the_vector_width_for_float64_on_avx512(monkeypatch, bits):
    monkeypatch.setattr(mesh, "vector_bits", lambda: bits)
    cpu, gpu = SimpleNamespace(platform="cpu"), SimpleNamespace(platform="gpu")
    f64 = mesh.compiler_options((cpu, cpu), "float64")
    f32 = mesh.compiler_options((cpu,), "float32")
    wide = mesh.CPU_FLOAT64_OPTIONS if bits == 512 else {}
    assert f64 == {**mesh.CPU_OPTIONS, **wide}
    assert f32 == mesh.CPU_OPTIONS and "xla_cpu_prefer_vector_width" not in f32
    assert mesh.compiler_options((cpu, gpu), "float64") is None


@pytest.mark.parametrize(("dtype", "estimator"), [("float64", "plain"), ("float32", "robust")])
def test_options_change_no_number(monkeypatch, dtype, estimator):
    kw = dict(paths=512, t_end=12.0, estimator=estimator, dtype=dtype, seed=7, progress=False)
    mesh.clear_cache()
    tuned = simulate(ETA, 1.0, 0.3, 1.0, 1.0, **kw)
    monkeypatch.setattr(mesh, "compiler_options", lambda devices, dtype: None)
    mesh.clear_cache()
    plain = simulate(ETA, 1.0, 0.3, 1.0, 1.0, **kw)
    mesh.clear_cache()
    # exact by construction for these options: copy insertion only moves buffers, and the
    # vector width (float64 only; no change on a CPU without 512-bit vectors) repacks the same
    # elementwise IEEE operations, the sums over paths being pairwise adds in a fixed order
    # (sdesim.driver.programs), not XLA's width-dependent reductions
    np.testing.assert_array_equal(tuned.log_mean_q, plain.log_mean_q)
    assert tuned.growth_rate == plain.growth_rate

"""Where the default Monte Carlo step's time goes, and what each change to it bought.

``python benchmarks/step_parts.py [--quick] [--json PATH]``

The default chunk program (``strang-3pt``, three-point noise, float64, 16384 paths in chunks
of 8192 over all host devices, h = 0.05, a save every 20 steps) is timed against variants of
itself compiled in the same run:

- **parts**: one piece replaced by a nearly free stand-in (the Threefry draw by a
  multiplicative hash, the step by one complex add, 20 steps a save by 200): what the stand-in
  saves is what the piece costs;
- **history**: the program with one of the changes that made it fast undone (the real
  four-array rotor state, the decode by converted comparisons, ``jnp.ldexp``, the cipher once
  per 16-bit field, XLA's default options), and with all of them undone (the step as it was);
- **ideas**: lighter generators (Threefry-2x32-13, the fewest rounds Salmon et al. 2011 find
  Crush-resistant for 2x32; 8-bit fields, eight variables a block) and other chunk sizes,
  measured and not adopted (docs/schemes.md says why).

Every figure is a ratio of best-of-``repeats`` times, wall and process CPU, measured
alternately in one process, so a machine shared with other work shifts them less than it
shifts absolute times; the variants that keep the numbers are checked to give the default's
output bit for bit.
"""

from __future__ import annotations

import os
import sys

import jax

if __name__ == "__main__":  # all host devices, before jax starts (the CLI does the same)
    jax.config.update("jax_num_cpu_devices", max(2, os.cpu_count() or 1))

import argparse  # noqa: E402
import contextlib  # noqa: E402
import json  # noqa: E402
import time  # noqa: E402
from dataclasses import dataclass, replace  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any, ClassVar  # noqa: E402

import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402
from jax import lax  # noqa: E402
from jax.sharding import Mesh, NamedSharding  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from sdesim import noise as noise_mod  # noqa: E402
from sdesim import schemes  # noqa: E402
from sdesim.cores import vector_bits  # noqa: E402
from sdesim.driver import mesh, programs  # noqa: E402
from sdesim.driver.config import TimeGrid  # noqa: E402
from sdesim.model import Params  # noqa: E402

POINT = (0.005, 0.5, 0.1, 1.0, 0.5)  # (eta, omega, b, Omega, gamma), as benchmarks/run.py
PATHS, CHUNK, DT, STEPS_PER_SAVE = 16384, 8192, 0.05, 20


# --------------------------------------------------------------------------- stand-ins


@dataclass(frozen=True)
class HashNoise(noise_mod.ThreePointNoise):
    """Raw bits from one multiply-xor per variable instead of Threefry-2x32-20 (not random
    enough for anything but timing the cipher)."""

    name: ClassVar[str] = "hash (timing only)"

    def draw(self, stream, j, w, n_steps, dim, draws_per_save, dtype):
        _, idx = stream
        v = jnp.asarray(j * 977 + w, jnp.uint32) * 4096 + jnp.arange(
            n_steps * dim, dtype=jnp.uint32
        )
        bits = (idx * jnp.uint32(0x9E3779B1)) ^ (v[:, None] * jnp.uint32(0x85EBCA77))
        return (bits >> 16).reshape((n_steps, dim) + idx.shape)


@dataclass(frozen=True)
class ShortDraws(noise_mod.ThreePointNoise):
    """The default noise, drawn 20 steps at a time whatever the save interval."""

    max_steps: ClassVar[int] = STEPS_PER_SAVE


@dataclass(frozen=True)
class AddStep(schemes.StrangRotor):
    """A step that only adds the increment to ``th + i th'`` (the rotor stays: what is left
    of the step is one loop, which keeps the draw alive)."""

    def step(self, state, coeffs, dw, h):
        return state._replace(w=state.w + dw[0])


# --------------------------------------------------------------------------- as it was


@dataclass(frozen=True)
class ComparisonDecode(noise_mod.ThreePointNoise):
    """The decode as it was: the difference of the two comparisons converted to floats."""

    def decode(self, raw, h, fractions, dtype):
        spread = jnp.asarray([noise_mod.three_point_spread(f * h) for f in fractions], dtype)
        hi = (raw >= jnp.uint32(65536 - noise_mod._THRESHOLD)).astype(dtype)
        lo = (raw < jnp.uint32(noise_mod._THRESHOLD)).astype(dtype)
        return (hi - lo) * spread[:, None]


@dataclass(frozen=True)
class FieldCipher(noise_mod.ThreePointNoise):
    """The draw as it was: the cipher fused into the field concatenation (once per field)."""

    def draw(self, stream, j, w, n_steps, dim, draws_per_save, dtype):
        root, idx = stream
        k0, k1 = noise_mod._side_key(root, noise_mod._THREE_POINT_SALT, j)
        calls = -(-n_steps * dim // 4)
        c = jnp.asarray(w, jnp.uint32) * calls + jnp.arange(calls, dtype=jnp.uint32)[:, None]
        a, b = noise_mod.threefry2x32(k0, k1, jnp.broadcast_to(idx, c.shape[:1] + idx.shape), c)
        fields = jnp.concatenate([a & 0xFFFF, a >> 16, b & 0xFFFF, b >> 16])
        return fields[: n_steps * dim].reshape((n_steps, dim) + idx.shape)


@dataclass(frozen=True)
class RealRotor(schemes.StrangRotor):
    """The rotor step as it was, on the four real arrays ``(th, th', x, y)``."""

    def init(self, theta, dtheta, phi):
        return schemes.CircleState(theta, dtheta, jnp.cos(phi), jnp.sin(phi))

    def step(self, state, c, dw, h):
        th, v, x, y = state
        s = c.split
        v = v + (s.force - s.kick * th) * x
        th, v = s.e11 * th + s.e12 * v, s.e21 * th + s.e22 * v
        v = v + (s.force - s.kick * th) * x
        xi = dw[0] * c.inv_spread
        re, im = 1.0 + xi * xi * c.jump_c, xi * c.jump_s
        rc, rs = c.drift_c * re - c.drift_s * im, c.drift_s * re + c.drift_c * im
        return schemes.CircleState(th, v, x * rc - y * rs, x * rs + y * rc)

    def observe(self, state):
        return state.theta, state.dtheta

    def rescale(self, state, factor):
        return state._replace(theta=state.theta * factor, dtheta=state.dtheta * factor)

    def wrap(self, state):
        r = lax.rsqrt(state.x * state.x + state.y * state.y)
        return state._replace(x=state.x * r, y=state.y * r)


def _ldexp_pow2(n: Any, dtype: Any) -> Any:
    return jnp.ldexp(jnp.ones((), dtype), n)


@contextlib.contextmanager
def _ldexp_renormalisation(on: bool):
    """Trace the programs with ``jnp.ldexp`` where they now write the exponent bits."""
    kept = programs.pow2
    programs.pow2 = _ldexp_pow2 if on else kept
    try:
        yield
    finally:
        programs.pow2 = kept


# --------------------------------------------------------------------------- ideas


def _threefry(k0: Any, k1: Any, x0: Any, x1: Any, rounds: int) -> tuple[Any, Any]:
    """:func:`sdesim.noise.threefry2x32` with ``rounds`` rounds (Random123's
    ``threefry2x32_R``: a key injection after every fourth round)."""
    ks = (k0, k1, k0 ^ k1 ^ jnp.uint32(noise_mod._PARITY))
    x0, x1 = x0 + k0, x1 + k1
    for r in range(rounds):
        x0 = x0 + x1
        x1 = noise_mod._rotl(x1, noise_mod._ROTATIONS[r % 8]) ^ x0
        if r % 4 == 3:
            s = r // 4 + 1
            x0, x1 = x0 + ks[s % 3], x1 + ks[(s + 1) % 3] + jnp.uint32(s)
    return x0, x1


@dataclass(frozen=True)
class LighterNoise(noise_mod.ThreePointNoise):
    """Three-point variables from a lighter generator, for timing: Threefry-2x32 with
    ``rounds`` rounds and ``bits``-bit fields (``64 / bits`` variables a block, the threshold
    nearest ``2^bits / 6``)."""

    rounds: int = 20
    bits: int = 16

    def draw(self, stream, j, w, n_steps, dim, draws_per_save, dtype):
        root, idx = stream
        k0, k1 = noise_mod._side_key(root, noise_mod._THREE_POINT_SALT, j)
        per = 64 // self.bits
        calls = -(-n_steps * dim // per)
        c = jnp.asarray(w, jnp.uint32) * calls + jnp.arange(calls, dtype=jnp.uint32)

        def block(ci):
            a, b = _threefry(k0, k1, idx, ci, self.rounds)
            return (b.astype(jnp.uint64) << 32) | a.astype(jnp.uint64)

        words = lax.map(block, c)
        mask = (1 << self.bits) - 1
        fields = [((words >> self.bits * f) & mask).astype(jnp.uint32) for f in range(per)]
        return jnp.concatenate(fields)[: n_steps * dim].reshape((n_steps, dim) + idx.shape)

    def decode(self, raw, h, fractions, dtype):
        spread = jnp.asarray([noise_mod.three_point_spread(f * h) for f in fractions], dtype)
        t = round((1 << self.bits) / 6)
        one, zero = jnp.ones((), dtype), jnp.zeros((), dtype)
        hi = jnp.where(raw >= jnp.uint32((1 << self.bits) - t), one, zero)
        return jnp.where(raw < jnp.uint32(t), -one, hi) * spread[:, None]


# --------------------------------------------------------------------------- the runs


@dataclass(frozen=True)
class Variant:
    """A chunk program to time: the scheme, the noise, steps per save, the XLA options
    (``None``: XLA's defaults; ``'package'``: the package's), ``jnp.ldexp`` or not, and
    whether its output must equal the default's."""

    label: str
    scheme: Any = schemes.strang_3pt
    noise: Any = noise_mod.ThreePointNoise()
    steps_per_save: int = STEPS_PER_SAVE
    options: Any = "package"
    ldexp: bool = False
    same_numbers: bool = True
    chunk: int = CHUNK


def compile_variant(v: Variant, t_end: float, devices: tuple[Any, ...], paths: int = PATHS):
    """``run() -> output`` of the variant over ``paths`` paths (a multiple of its chunk),
    compiled (not timed)."""
    ndev = len(devices)
    spec = programs.ProgramSpec(
        scheme=v.scheme,
        noise=v.noise,
        grid=TimeGrid(DT, v.steps_per_save, round(t_end / (DT * v.steps_per_save))),
        chunk=v.chunk // ndev,
        group=128,
        points=1,
        dtype="float64",
        reduction="plain",
        x0=(1.0, 0.0),
    )
    grid = Mesh(np.asarray(devices, dtype=object), (mesh.AXIS,))
    body = jax.shard_map(
        spec.build(),
        mesh=grid,
        in_specs=mesh._IN_SPECS,
        out_specs=mesh.out_specs(spec),
        check_vma=False,
    )
    opts = mesh.compiler_options(devices, "float64") if v.options == "package" else v.options
    params = Params(*(np.asarray([x]) for x in (*POINT, 0.0)))

    def inputs(first: int) -> tuple[Any, ...]:
        idx = np.arange(first, first + v.chunk, dtype=np.uint32)
        return (params, np.zeros(1, np.uint32), idx, np.ones(v.chunk, bool))

    with _ldexp_renormalisation(v.ldexp):
        exe = jax.jit(body).lower(*mesh._abstract(inputs(0), grid)).compile(opts)
    chunks = []
    for first in range(0, paths, v.chunk):
        args = inputs(first)
        chunks.append(
            [
                _placed(arg, NamedSharding(grid, p))
                for arg, p in zip(args, mesh._IN_SPECS, strict=True)
            ]
        )

    def run() -> np.ndarray:
        # (n_save, points, blocks, 3) per chunk, the logs made on the host as the package
        # makes them (programs.block_logs): the blocks of all chunks in order
        outs = [programs.block_logs(*(np.asarray(a) for a in exe(*c))) for c in chunks]
        return np.concatenate(outs, axis=2)

    return run


def _placed(arg: Any, sharding: NamedSharding) -> Any:
    return jax.tree_util.tree_map(lambda a: mesh._place(np.asarray(a), sharding), arg)


def race(runs: dict[str, Any], repeats: int) -> dict[str, tuple[float, float]]:
    """Best wall time and best process CPU time of each run over ``repeats`` rounds, the runs
    taken in turn (CPU time counts only while the process runs: the steadier of the two on a
    shared machine)."""
    best = {name: (float("inf"), float("inf")) for name in runs}
    for _ in range(repeats):
        for name, run in runs.items():
            cpu, wall = time.process_time(), time.perf_counter()
            jax.block_until_ready(run())
            wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
            best[name] = (min(best[name][0], wall), min(best[name][1], cpu))
    return best


def parts(base: Variant, hashed: Any, add_step: Any, short: Any) -> list[Variant]:
    """``base`` and its stand-ins: the draw by ``hashed``, the step by ``add_step``, and the
    saves, 20 and 200 steps apart with the draws of ``short`` (20 steps each)."""
    tag = "" if base.label == "default" else "as it was: "
    return [
        base,
        replace(base, label=f"{tag}draw by a hash, not Threefry", noise=hashed, same_numbers=False),
        replace(
            base, label=f"{tag}step: only th + i th' += dW", scheme=add_step, same_numbers=False
        ),
        replace(base, label=f"{tag}a save every 20 steps (draws of 20)", noise=short),
        replace(
            base,
            label=f"{tag}a save every 200 steps (draws of 20)",
            noise=short,
            steps_per_save=10 * STEPS_PER_SAVE,
            same_numbers=False,
        ),
    ]


HISTORY = [
    Variant("default"),
    Variant("XLA's default options", options=None),
    # the width the package did not choose for this CPU (mesh.compiler_options): 256 on
    # AVX-512, 512 on AVX2
    Variant(
        "the other vector width (512 or 256)",
        options=dict(mesh.CPU_OPTIONS)
        if vector_bits() == 512
        else {**mesh.CPU_OPTIONS, **mesh.CPU_FLOAT64_OPTIONS},
    ),
    Variant("no copy-insertion region analysis", options=dict(mesh.CPU_FLOAT64_OPTIONS)),
    Variant("real four-array rotor state", scheme=RealRotor()),
    Variant("decode by converted comparisons", noise=ComparisonDecode()),
    Variant("jnp.ldexp renormalisation", ldexp=True),
    Variant("cipher once per 16-bit field", noise=FieldCipher()),
]


IDEAS = [
    Variant("default"),
    Variant("Threefry-2x32-20, 16-bit fields, drawn as above", noise=LighterNoise()),
    Variant("Threefry-2x32-13", noise=LighterNoise(rounds=13), same_numbers=False),
    Variant("8-bit fields (8 a block)", noise=LighterNoise(bits=8), same_numbers=False),
    Variant("Threefry-2x32-13, 8-bit fields", noise=LighterNoise(13, 8), same_numbers=False),
    Variant("chunk 4096", chunk=4096),
    Variant("chunk 16384", chunk=16384),
]


@dataclass(frozen=True)
class BeforeNoise(ComparisonDecode, FieldCipher):
    """The noise as it was: the cipher once per field, the decode by converted comparisons."""


@dataclass(frozen=True)
class BeforeHash(HashNoise, ComparisonDecode):
    """:class:`HashNoise`'s draw with the decode as it was."""


@dataclass(frozen=True)
class BeforeShortDraws(BeforeNoise):
    max_steps: ClassVar[int] = STEPS_PER_SAVE


@dataclass(frozen=True)
class RealAddStep(RealRotor):
    """:class:`AddStep` on the four real arrays."""

    def step(self, state, coeffs, dw, h):
        return state._replace(theta=state.theta + dw[0])


BEFORE = Variant(
    "all undone: the step as it was", RealRotor(), BeforeNoise(), options=None, ldexp=True
)
PARTS = parts(Variant("default"), HashNoise(), AddStep(), ShortDraws())
PARTS_BEFORE = parts(BEFORE, BeforeHash(), RealAddStep(), BeforeShortDraws())


def measure(variants: list[Variant], t_end: float, repeats: int, paths: int = PATHS) -> list[dict]:
    """Each variant's best time, its ratio to the first one's and its path-steps/s."""
    devices = tuple(jax.devices())
    runs = {v.label: compile_variant(v, t_end, devices, paths) for v in variants}
    ref = runs[variants[0].label]()
    for v in variants:
        out = runs[v.label]()
        same = np.array_equal(out, ref)
        if v.same_numbers and not same:
            raise AssertionError(f"{v.label!r} changed the numbers")
    best = race(runs, repeats)
    steps = paths * round(t_end / DT)
    wall0, cpu0 = best[variants[0].label]
    return [
        dict(
            variant=v.label,
            wall_s=best[v.label][0],
            cpu_s=best[v.label][1],
            ratio=best[v.label][0] / wall0,
            cpu_ratio=best[v.label][1] / cpu0,
            path_steps_per_s=steps / best[v.label][0],
        )
        for v in variants
    ]


def table(title: str, rows: list[dict]) -> str:
    """The rows as a Markdown table; ratios are to the first row (wall and CPU time)."""
    head = "| variant | wall s | vs default | CPU s | vs default (CPU) | path-steps/s |"
    lines = [f"### {title}", "", head, "|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(
            f"| {r['variant']} | {r['wall_s']:.3f} | {r['ratio']:.3f} | {r['cpu_s']:.3f} | "
            f"{r['cpu_ratio']:.3f} | {r['path_steps_per_s']:.3g} |"
        )
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="T = 50 and 3 rounds (a smoke run)")
    ap.add_argument("--json", type=Path, help="also write the rows here")
    args = ap.parse_args()
    t_end, repeats = (50.0, 3) if args.quick else (250.0, 7)
    with jax.enable_x64(True):
        parts = measure(PARTS, t_end, repeats)
        before = measure(PARTS_BEFORE, t_end, repeats)
        history = measure([*HISTORY, BEFORE], t_end, repeats)
        ideas = measure(IDEAS, t_end, repeats)
    print(f"{len(jax.devices())} devices, {PATHS} paths, T = {t_end:g}, h = {DT}, float64\n")
    print(table("Parts: one piece replaced by a stand-in", parts) + "\n")
    print(table("Parts of the step as it was", before) + "\n")
    print(table("History: one change undone", history) + "\n")
    print(table("Ideas: measured, not adopted", ideas))
    if args.json:
        rows = {"parts": parts, "parts_before": before, "history": history, "ideas": ideas}
        args.json.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()

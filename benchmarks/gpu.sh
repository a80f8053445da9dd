#!/usr/bin/env bash
# The throughput and work-precision suites on one GPU, written as the CPU run's tables
# (results.json and RESULTS.md, the machine's jax devices named in them).
#
#   benchmarks/gpu.sh [OUT]          OUT defaults to benchmarks/gpu/
#
# Installs jax's CUDA 12 wheels at the installed jax's own version (so jax and its plugin
# agree), then the package with its benchmark peers, checks that jax sees a GPU (exit 2 with
# one line if not: the suites would silently run on the CPU), and runs the two suites on the
# first GPU.  Set SDESIM_GPU_NO_INSTALL=1 where the wheels are installed already.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
out=${1:-$here/gpu}
cd "$root"
if [ "${SDESIM_GPU_NO_INSTALL:-0}" != "1" ]; then
    version=$(python -c 'import jax; print(jax.__version__)')
    python -m pip install -q "jax[cuda12]==${version}"
    python -m pip install -q -e ".[bench]"
fi
python - <<'PY' || exit 2
import sys
import jax
gpus = [d for d in jax.devices() if d.platform == "gpu"]
if not gpus:
    print(f"benchmarks/gpu.sh: jax sees no GPU (devices {jax.devices()}): nothing run", file=sys.stderr)
    sys.exit(2)
print(f"GPU: {gpus[0].device_kind} ({len(gpus)} visible, the first one used)")
PY
export CUDA_VISIBLE_DEVICES=${CUDA_VISIBLE_DEVICES:-0}
python benchmarks/run.py --suite throughput work-precision --out "$out"
echo "wrote $out/results.json and $out/RESULTS.md"

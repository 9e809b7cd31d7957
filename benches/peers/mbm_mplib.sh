#!/usr/bin/env bash
# armplan's RRT-Connect vs mplib's (OMPL) on the MotionBenchMaker Panda set,
# side by side in one invocation. Run by hand (not in CI):
#
#   bash benches/peers/mbm_mplib.sh [--limit N] [--time-limit S] [--seed K] [--range R]
#
# Makes a venv (ARMPLAN_PEERS_VENV, default target/peers-venv) with mplib
# 0.2.1 (the newest on PyPI for CPython 3.11 x86-64), builds armplan's `mbm`
# example (release), then runs benches/peers/mbm_mplib.py with the arguments
# given here; see that file for what is measured and printed.
set -euo pipefail
cd "$(dirname "$0")/../.."
VENV="${ARMPLAN_PEERS_VENV:-target/peers-venv}"
PY="${PYTHON:-python3}"
if [ ! -x "$VENV/bin/python" ]; then
    "$PY" -m venv "$VENV"
fi
if ! "$VENV/bin/python" -c 'import mplib, yaml; assert mplib.__version__ == "0.2.1"' 2>/dev/null; then
    "$VENV/bin/pip" install --quiet 'mplib==0.2.1' 'pyyaml>=6'
fi
cargo build --release --example mbm
# One thread for both planners.
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
exec "$VENV/bin/python" benches/peers/mbm_mplib.py "$@"

#!/usr/bin/env bash
# One command for the side-by-side peer comparison: sets up its own virtual environment (NumPy,
# SciPy from PyPI), builds flexspace, writes identical seeded inputs as Matrix Market files and
# times both on them. Usage: benches/peers/run.sh [--sizes 10000 100000 1000000] [--repeat 3]
set -euo pipefail
source "$(dirname "$0")/setup.sh"
peer_setup numpy scipy
"$venv/bin/python" "$here/peers.py" --flexspace "$CARGO_TARGET_DIR/release/flexspace" --out "$here/out" "$@"

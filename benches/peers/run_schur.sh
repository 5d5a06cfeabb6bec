#!/usr/bin/env bash
# Side-by-side real Schur form: `flexspace schur` beside SciPy's schur (LAPACK DGEES) on
# identical seeded matrices.
# Usage: benches/peers/run_schur.sh [--sizes 100 200 400 800] [--threads 2]
set -euo pipefail
source "$(dirname "$0")/setup.sh"
peer_setup numpy scipy
"$venv/bin/python" "$here/schur_peers.py" --flexspace "$CARGO_TARGET_DIR/release/flexspace" \
  --out "$here/out/schur" "$@"

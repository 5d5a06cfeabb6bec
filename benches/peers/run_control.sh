#!/usr/bin/env bash
# Side-by-side numerical controllability: flexspace's staircase beside NumPy's Kalman rank
# (python-control's ctrb + matrix_rank) and SLICOT's AB01ND (slycot), on identical seeded pairs
# written as Matrix Market files. Sets up its own virtual environment from PyPI (the peers are
# yardsticks, never runtime dependencies). Usage: benches/peers/run_control.sh [--min-time 0.2]
set -euo pipefail
source "$(dirname "$0")/setup.sh"
peer_setup numpy scipy control slycot
"$venv/bin/python" "$here/control_peers.py" --flexspace "$CARGO_TARGET_DIR/release/flexspace" \
  --out "$here/out/control" --json-out "$here/out/control/results.json" "$@"

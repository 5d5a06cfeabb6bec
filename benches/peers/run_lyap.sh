#!/usr/bin/env bash
# Side-by-side continuous Lyapunov: flexspace `lyapunov` beside SciPy's
# solve_continuous_lyapunov and SLICOT's SB03MD (slycot) on identical seeded problems.
# Usage: benches/peers/run_lyap.sh [--sizes 100 200 400 800]
set -euo pipefail
source "$(dirname "$0")/setup.sh"
peer_setup numpy scipy slycot
"$venv/bin/python" "$here/lyap_peers.py" --flexspace "$CARGO_TARGET_DIR/release/flexspace" \
  --out "$here/out/lyap" "$@"

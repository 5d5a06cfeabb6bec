#!/usr/bin/env bash
# Side-by-side DARE: flexspace `dare` beside SciPy's solve_discrete_are and SLICOT's SB02OD
# (slycot) on identical seeded problems, and the DAREX forward errors.
# Usage: benches/peers/run_dare.sh [--sizes 50 100 200 400]
set -euo pipefail
source "$(dirname "$0")/setup.sh"
peer_setup numpy scipy slycot
"$venv/bin/python" "$here/dare_peers.py" --flexspace "$CARGO_TARGET_DIR/release/flexspace" \
  --out "$here/out/dare" "$@"

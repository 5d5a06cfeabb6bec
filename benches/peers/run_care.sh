#!/usr/bin/env bash
# Side-by-side CARE: flexspace `lqr` beside SciPy's solve_continuous_are and SLICOT's SB02MD
# (slycot) on identical seeded problems. Usage: benches/peers/run_care.sh [--sizes 10 50 100 200]
set -euo pipefail
source "$(dirname "$0")/setup.sh"
peer_setup numpy scipy slycot
"$venv/bin/python" "$here/care_peers.py" --flexspace "$CARGO_TARGET_DIR/release/flexspace" \
  --out "$here/out/care" "$@"

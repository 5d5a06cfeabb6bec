#!/usr/bin/env bash
# Side-by-side continuous Sylvester: flexspace `sylvester` beside SciPy's
# solve_sylvester and SLICOT's SB04MD (slycot) on identical seeded problems.
# Usage: benches/peers/run_sylvester.sh [--sizes 100 200 400 800]
set -euo pipefail
source "$(dirname "$0")/setup.sh"
peer_setup numpy scipy slycot
"$venv/bin/python" "$here/sylvester_peers.py" --flexspace "$CARGO_TARGET_DIR/release/flexspace" \
  --out "$here/out/sylvester" "$@"

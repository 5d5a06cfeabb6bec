#!/usr/bin/env bash
# Side-by-side pole placement: flexspace `place` beside SciPy's place_poles (YT, KNV0) on
# identical seeded problems. Usage: benches/peers/run_place.sh [--sizes 10 50 100] [--complex]
set -euo pipefail
source "$(dirname "$0")/setup.sh"
peer_setup numpy scipy
"$venv/bin/python" "$here/place_peers.py" --flexspace "$CARGO_TARGET_DIR/release/flexspace" \
  --out "$here/out/place" "$@"

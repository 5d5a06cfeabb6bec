#!/usr/bin/env bash
# Side-by-side balanced truncation: `flexspace reduce` beside SLICOT's AB09AD (slycot) and
# python-control's balanced_reduction on identical seeded stable models.
# Usage: benches/peers/run_reduce.sh [--sizes 50 100 200 400]
set -euo pipefail
source "$(dirname "$0")/setup.sh"
peer_setup numpy scipy control slycot
"$venv/bin/python" "$here/reduce_peers.py" --flexspace "$CARGO_TARGET_DIR/release/flexspace" \
  --out "$here/out/reduce" "$@"

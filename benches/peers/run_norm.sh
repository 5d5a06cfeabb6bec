#!/usr/bin/env bash
# Side-by-side system norms and frequency response: `flexspace norm` beside SLICOT's AB13DD
# (slycot) and `flexspace freqresp` beside python-control (TB05AD) and NumPy solves.
# Usage: benches/peers/run_norm.sh [--sizes 100 200 400 800]
set -euo pipefail
source "$(dirname "$0")/setup.sh"
peer_setup numpy scipy control slycot
"$venv/bin/python" "$here/norm_peers.py" --flexspace "$CARGO_TARGET_DIR/release/flexspace" \
  --out "$here/out/norm" "$@"

#!/usr/bin/env bash
# Side-by-side numerical controllability: flexspace's staircase beside NumPy's Kalman rank
# (python-control's ctrb + matrix_rank) and SLICOT's AB01ND (slycot), on identical seeded pairs
# written as Matrix Market files. Sets up its own virtual environment from PyPI (the peers are
# yardsticks, never runtime dependencies). Usage: benches/peers/run_control.sh [--min-time 0.2]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
venv="$here/.venv"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
"$venv/bin/python" -c "import numpy, scipy, control, slycot" 2>/dev/null ||
  "$venv/bin/pip" install --quiet numpy scipy control slycot
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-${HOME:-/root}/.cache/flexspace-target}"
(cd "$root" && cargo build --release --quiet)
"$venv/bin/python" "$here/control_peers.py" --flexspace "$CARGO_TARGET_DIR/release/flexspace" \
  --out "$here/out/control" --json-out "$here/out/control/results.json" "$@"

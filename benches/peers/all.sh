#!/usr/bin/env bash
# One command for every peer comparison: sets up the virtual environment (NumPy, SciPy,
# python-control, slycot, mpmath from PyPI; yardsticks only, never runtime dependencies), builds
# flexspace, runs each side-by-side script on identical seeded inputs and writes BENCHMARKS.md
# at the top of the repository with the machine, the versions and every table.
#   benches/peers/all.sh [--quick]      (--quick: smaller sizes, a few minutes)
set -euo pipefail
source "$(dirname "$0")/setup.sh"
peer_setup numpy scipy control slycot mpmath
"$venv/bin/python" "$here/report.py" --flexspace "$CARGO_TARGET_DIR/release/flexspace" \
  --python "$venv/bin/python" --out "$here/out" --markdown "$root/BENCHMARKS.md" "$@"

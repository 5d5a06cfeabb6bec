#!/usr/bin/env bash
# One command for the side-by-side peer comparison: sets up its own virtual environment (NumPy,
# SciPy from PyPI), builds flexspace, writes identical seeded inputs as Matrix Market files and
# times both on them. Usage: benches/peers/run.sh [--sizes 10000 100000 1000000] [--repeat 3]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
venv="$here/.venv"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet numpy scipy
fi
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-${HOME:-/root}/.cache/flexspace-target}"
(cd "$root" && cargo build --release --quiet)
"$venv/bin/python" "$here/peers.py" --flexspace "$CARGO_TARGET_DIR/release/flexspace" --out "$here/out" "$@"

# Sourced by run.sh and run_control.sh: sets $here, $root, $venv and CARGO_TARGET_DIR, and
# `peer_setup PKG...` makes the virtual environment, installs the PyPI packages it lacks (their
# import names equal their package names) and builds flexspace.
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
venv="$here/.venv"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-${HOME:-/root}/.cache/flexspace-target}"

peer_setup() {
  if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
  fi
  local imports
  imports=$(IFS=,; echo "$*")
  "$venv/bin/python" -c "import $imports" 2>/dev/null || "$venv/bin/pip" install --quiet "$@"
  (cd "$root" && cargo build --release --quiet)
}

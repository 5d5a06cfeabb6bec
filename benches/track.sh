#!/usr/bin/env bash
# Performance tracking with criterion: runs the benches, saves them as a named criterion baseline
# (compare any two later with criterion's own `--baseline`), divides every median by the in-run
# reference kernel (track/reference_matmul_256) and prints each figure beside the last one in
# benches/history.csv, to which it appends the new figures.
#   benches/track.sh [--full] [--check] [--no-append] [--baseline NAME]
#     (default)   the quick subset (benches/track.rs), short measurements: about a minute
#     --full      every bench, criterion's default measurement times, then the quick subset
#     --check     exit 1 when a normalised figure is more than 2x its last recorded value
#     --no-append print only (CI)
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-${HOME:-/root}/.cache/flexspace-target}"
mode=quick check=() append=() baseline="track-$(date -u +%Y%m%d-%H%M%S)"
while [ $# -gt 0 ]; do
  case "$1" in
    --full) mode=full ;;
    --check) check=(--check) ;;
    --no-append) append=(--no-append) ;;
    --baseline) baseline="$2"; shift ;;
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done
quick=(--warm-up-time 0.3 --measurement-time 1)
if [ "$mode" = full ]; then
  cargo bench -- --save-baseline "$baseline"
  quick=()
fi
cargo bench --bench track -- --save-baseline "$baseline" "${quick[@]}"
python3 benches/track.py --criterion "$CARGO_TARGET_DIR/criterion" --baseline "$baseline" \
  --history benches/history.csv --mode "$mode" "${check[@]}" "${append[@]}"

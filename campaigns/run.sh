#!/usr/bin/env bash
# A test campaign with a record: the property tests at N cases (and, with --fuzz-seconds, every
# fuzz target for T seconds through fuzz/campaign.sh), written as a dated log into campaigns/
# with the commit, the command, the counts and the failures. Run from anywhere:
#   campaigns/run.sh [--cases N] [--fuzz-seconds T] [--filter NAME] [--threads K]
# (--cases 0 runs the fuzz targets only.)
# The log is campaigns/YYYY-MM-DD-<commit>-proptest<N>[-fuzz<T>].md; commit it beside the
# change it covers. Claims about campaigns in the docs cite these files.
set -euo pipefail
cd "$(dirname "$0")/.."
cases=1000
fuzz=0
filter=""
threads=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --cases) cases=$2; shift 2 ;;
    --fuzz-seconds) fuzz=$2; shift 2 ;;
    --filter) filter=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
done
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-${HOME:-/root}/.cache/flexspace-target}"
commit=$(git rev-parse --short=12 HEAD)
changes=$(git status --porcelain --untracked-files=no | wc -l)
dirty=""
[[ "$changes" != 0 ]] && dirty=" (with ${changes} uncommitted changes)"
day=$(date -u +%Y-%m-%d)
name="campaigns/${day}-${commit}"
[[ "$cases" != 0 ]] && name="${name}-proptest${cases}"
[[ "$fuzz" != 0 ]] && name="${name}-fuzz${fuzz}"
log="${name}.md"
raw=$(mktemp)
rc=0
{
  echo "# Campaign ${day}, commit ${commit}${dirty}"
  echo
  echo "- machine: $(nproc) cores, $(rustc --version)"
} >"$log"
if [[ "$cases" != 0 ]]; then
cargo test --release --test proptests --no-run >/dev/null 2>&1
start=$(date +%s)
set +e
PROPTEST_CASES=$cases cargo test --release --test proptests -- --test-threads="$threads" $filter >"$raw" 2>&1
rc=$?
set -e
secs=$(( $(date +%s) - start ))
result=$(grep -E '^test result:' "$raw" | tail -1)
passed=$(echo "$result" | grep -o '[0-9]* passed' | grep -o '[0-9]*' || echo 0)
failed=$(echo "$result" | grep -o '[0-9]* failed' | grep -o '[0-9]*' || echo 0)
ignored=$(echo "$result" | grep -o '[0-9]* ignored' | grep -o '[0-9]*' || echo 0)
{
  echo "- command: \`PROPTEST_CASES=${cases} cargo test --release --test proptests -- --test-threads=${threads} ${filter}\`"
  echo "- wall time: ${secs} s; exit code ${rc}"
  echo "- property and command-line tests: ${passed} passed, ${failed} failed, ${ignored} ignored"
  echo
  echo "## Failures"
  echo
  if [[ "$failed" == 0 ]]; then
    echo "none"
  else
    grep -E '^test .* FAILED$' "$raw" | sed 's/^/- /'
    echo
    echo '```text'
    grep -E -A6 "panicked at|minimal failing input" "$raw" | head -200
    echo '```'
  fi
  echo
  echo "## Slowest tests (over 60 s, as cargo reports them)"
  echo
  grep -E 'has been running for over 60 seconds' "$raw" | sed 's/^/- /' || echo "none"
} >>"$log"
fi
if [[ "$fuzz" != 0 ]]; then
  fuzz_rc=0
  env -u CARGO_TARGET_DIR fuzz/campaign.sh --seconds "$fuzz" || fuzz_rc=$?
  {
    echo
    echo "## Fuzzing (fuzz/campaign.sh --seconds ${fuzz}; exit code ${fuzz_rc})"
    echo
    cat fuzz/logs/summary.md
  } >>"$log"
fi
rm -f "$raw"
echo "$log"
[[ "$rc" == 0 ]]

#!/usr/bin/env bash
# Fuzz campaign: every target (or the ones named) for SECONDS each (default 600, the issue's
# bar), one after the other on one core, then a corpus minimisation (`cargo fuzz cmin`) into
# fuzz/seeds/TARGET, which is committed. Prints one row a target: runs, coverage (edges),
# features, corpus size, crashes found. Run from anywhere:
#   fuzz/campaign.sh [--seconds N] [target ...]
# Needs cargo-fuzz; only the stable toolchain exists here, so nightly flags are reached with
# RUSTC_BOOTSTRAP=1.
set -euo pipefail
cd "$(dirname "$0")"
secs=600
if [[ "${1:-}" == "--seconds" ]]; then secs=$2; shift 2; fi
targets=("$@")
if [[ ${#targets[@]} -eq 0 ]]; then
  mapfile -t targets < <(ls fuzz_targets | sed 's/\.rs$//')
fi
export RUSTC_BOOTSTRAP=1
mkdir -p logs seeds
# Extra libFuzzer options a target needs (text targets with long inputs).
opts_for() {
  case "$1" in
    scenario) echo "-max_len=2048" ;;
    coupling) echo "-max_len=1024" ;;
    *) echo "" ;;
  esac
}
printf '| target | seconds | runs | coverage (edges) | features | corpus | crashes |\n|---|---|---|---|---|---|---|\n' > logs/summary.md
for t in "${targets[@]}"; do
  mkdir -p "corpus/$t" "seeds/$t"
  # Start from the committed minimised seeds as well as any local corpus.
  cp -n seeds/"$t"/* "corpus/$t/" 2>/dev/null || true
  before=$( (ls "artifacts/$t" 2>/dev/null || true) | wc -l)
  log="logs/$t.log"
  # shellcheck disable=SC2046
  cargo fuzz run "$t" "corpus/$t" -- -max_total_time="$secs" -print_final_stats=1 $(opts_for "$t") >"$log" 2>&1 || true
  after=$( (ls "artifacts/$t" 2>/dev/null || true) | wc -l)
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  last=$(grep -E '^#[0-9]+' "$log" | tail -1)
  cov=$(echo "$last" | grep -o 'cov: [0-9]*' | grep -o '[0-9]*')
  ft=$(echo "$last" | grep -o 'ft: [0-9]*' | grep -o '[0-9]*')
  # Minimise the corpus in place, then keep it as the committed seed directory.
  cargo fuzz cmin "$t" "corpus/$t" -- $(opts_for "$t") >"logs/$t.cmin.log" 2>&1 || true
  rm -rf "seeds/$t" && mkdir -p "seeds/$t" && cp corpus/"$t"/* "seeds/$t/" 2>/dev/null || true
  n=$(ls "seeds/$t" | wc -l)
  printf '| %s | %s | %s | %s | %s | %s | %s |\n' "$t" "$secs" "${runs:-?}" "${cov:-?}" "${ft:-?}" "$n" "$((after - before))" | tee -a logs/summary.md
done

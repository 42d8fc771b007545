#!/usr/bin/env bash
# Runs each libFuzzer target of a build-fuzz tree for a bounded time and prints a summary:
#   tests/fuzz/run.sh BUILD_DIR SECONDS [TARGET...]
# Each target starts from its corpus in the repo (tests/fuzz/corpus/<t>, read only) and
# writes what it finds to BUILD_DIR/fuzz-work/<t>; a crash is saved as
# BUILD_DIR/fuzz-work/<t>-crash-* and makes the script exit 1. To keep new inputs, merge
# them into the repo's corpus: bin/<t>_fuzz -merge=1 tests/fuzz/corpus/<t> BUILD_DIR/fuzz-work/<t>
set -uo pipefail
cd "$(dirname "$0")/../.."
build=${1:?build dir}
seconds=${2:?seconds per target}
shift 2
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=(spec csv convert detect)

work="$build/fuzz-work"
mkdir -p "$work"
summary=()
status=0
for t in "${targets[@]}"; do
  bin="$build/bin/${t}_fuzz"
  dict=()
  [[ -f tests/fuzz/$t.dict ]] && dict=(-dict="tests/fuzz/$t.dict")
  mkdir -p "$work/$t"
  log="$work/$t.log"
  echo "== $t: ${seconds}s (log $log)"
  "$bin" -max_total_time="$seconds" -print_final_stats=1 -timeout=10 -rss_limit_mb=2048 \
    "${dict[@]}" -artifact_prefix="$work/$t-" "$work/$t" "tests/fuzz/corpus/$t" >"$log" 2>&1
  rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$')
  last=$(grep -E '^#[0-9]+' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' <<<"$last" | grep -o '[0-9]*')
  ft=$(grep -o 'ft: [0-9]*' <<<"$last" | grep -o '[0-9]*')
  corp=$(grep -o 'corp: [0-9]*' <<<"$last" | grep -o '[0-9]*')
  rate=$(grep -o 'exec/s: [0-9]*' <<<"$last" | grep -o '[0-9]*')
  if [[ $rc -eq 0 ]]; then result=clean; else result="FAILED (rc $rc, see $log)"; status=1; fi
  summary+=("$(printf '%-8s %12s execs %8s exec/s  cov %6s  ft %6s  corpus %5s  %s' \
    "$t" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" "${corp:-?}" "$result")")
  [[ $rc -eq 0 ]] || tail -40 "$log"
done
echo
echo "fuzz summary (${seconds}s each):"
printf '  %s\n' "${summary[@]}"
exit $status

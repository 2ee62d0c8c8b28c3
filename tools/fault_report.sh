#!/usr/bin/env bash
# Runs the fault tests (ctest -L fault, one at a time) and the long fuzz run, then prints every
# measured detection and reaction time as one table (the tests' FAULT_MEASURE lines), for
# docs/safety.md.
#   tools/fault_report.sh [build-dir] [ctest -R regex]
# Environment: FUZZ_INPUTS (default 1000000; 0 skips cia_fuzz and caneth_fuzz).
set -euo pipefail

root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
regex="${2:-.}"
fuzz_inputs="${FUZZ_INPUTS:-1000000}"
log="$(mktemp /tmp/fault_report.XXXXXX.log)"

echo "fault_report: ctest -L fault in $build (log: $log)" >&2
status=0
ctest --test-dir "$build" -L fault -R "$regex" -V --timeout 300 >"$log" 2>&1 || status=$?

if [[ "$fuzz_inputs" != 0 ]]; then
  for fuzz in cia_fuzz caneth_fuzz; do
    if [[ -x "$build/tests/$fuzz" ]]; then
      start=$(date +%s.%N)
      if "$build/tests/$fuzz" "$fuzz_inputs" >>"$log" 2>&1; then
        end=$(date +%s.%N)
        echo "FAULT_MEASURE fuzz ${fuzz}_${fuzz_inputs}_inputs_no_broken_promise" \
          "$(echo "($end - $start) * 1000" | bc -l) ms" >>"$log"
      else
        echo "FAULT_MEASURE fuzz ${fuzz}_BROKEN_PROMISE 1 count" >>"$log"
        status=1
      fi
    fi
  done
fi

echo
printf '| %-34s | %-48s | %12s | %-6s |\n' "case" "what" "value" "unit"
printf '|%s|%s|%s|%s|\n' "$(printf -- '-%.0s' {1..36})" "$(printf -- '-%.0s' {1..50})" \
  "$(printf -- '-%.0s' {1..14})" "$(printf -- '-%.0s' {1..8})"
# ctest -V prefixes each line with "<test number>: ".
grep -ho 'FAULT_MEASURE .*' "$log" |
  awk '{ printf "| %-34s | %-48s | %12s | %-6s |\n", $2, $3, $4, $5 }'
echo
grep -E '^[0-9]+/[0-9]+ Test|tests passed|tests failed' "$log" | sed 's/^/  /' || true
grep -E '^\s*[0-9]+ - .*\((Failed|Timeout|Not Run)\)' "$log" | sed 's/^/  FAILED: /' || true
exit "$status"

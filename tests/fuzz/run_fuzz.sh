#!/usr/bin/env bash
# Runs one fuzz target for its time and checks the coverage it reached against the floor
# in tests/fuzz/coverage_floors.txt (set from a real run: docs/reliability.md). A target
# whose instrumentation broke, or whose seeds went missing, reaches far less and fails.
#   run_fuzz.sh TARGET_NAME FUZZER FLOORS_FILE ARGS...
set -uo pipefail
name="$1" fuzzer="$2" floors="$3"
shift 3
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
"$fuzzer" "$@" >"$log" 2>&1
rc=$?
grep -E "^(==|SUMMARY|#[0-9]+ +(INITED|DONE))|ERROR|crash-|deadly" "$log" || true
if [[ $rc != 0 ]]; then
  echo "fuzz.$name: the fuzzer failed (exit $rc)"; tail -50 "$log"; exit 1
fi
cov=$(grep -oE "cov: [0-9]+" "$log" | tail -1 | grep -oE "[0-9]+")
floor=$(awk -v t="$name" '$1 == t {print $2}' "$floors")
[[ -n "$cov" ]] || { echo "fuzz.$name: no coverage figure in the fuzzer's output"; exit 1; }
[[ -n "$floor" ]] || { echo "fuzz.$name: no floor in $floors"; exit 1; }
echo "fuzz.$name: coverage $cov edges (floor $floor)"
if (( cov < floor )); then echo "fuzz.$name: coverage $cov is below its floor $floor"; exit 1; fi

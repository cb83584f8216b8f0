#!/usr/bin/env bash
# make fuzz FUZZ_SECONDS=N (docs/hardening.md): every libFuzzer target of fuzz/ for N seconds
# on a work copy of its seed corpus (fuzz/corpus/<target> plus the project's own files of that
# format), with its dictionary, AddressSanitizer and UndefinedBehaviorSanitizer, a 10 s
# per-input timeout and a 1 GiB allocation limit. Prints the executions of each target; a
# crash, hang, leak, sanitizer report or over-allocation fails the run and leaves the input
# in fuzz-out/<target>/.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/sanitizers/common.sh
SECONDS_EACH="${FUZZ_SECONDS:-60}"
OUT="${FUZZ_OUT:-fuzz-out}"
TARGETS=(scene procthor dataset config results tpm_samples tpm_checkpoint protocol)

configure_asan
cmake --build "$ASAN_DIR" -j"$JOBS" --target "${TARGETS[@]/%/_fuzzer}"

# The project's own files that seed each corpus besides fuzz/corpus/<target>.
declare -A EXTRA=(
  [config]="configs/sonar.yaml configs/perception.yaml configs/perception-real.yaml"
  [tpm_checkpoint]="models/tpm/tpm.pt"
)
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$SUPP/lsan.supp:print_suppressions=0"
rm -rf "$OUT"
printf '%-16s %12s %10s\n' target executions seconds
status=0
for t in "${TARGETS[@]}"; do
  work="$OUT/$t"
  mkdir -p "$work/corpus"
  cp fuzz/corpus/"$t"/* "$work/corpus/" 2>/dev/null || true
  for f in ${EXTRA[$t]:-}; do cp "$f" "$work/corpus/"; done
  start=$(date +%s)
  if ! "$ASAN_DIR/bin/${t}_fuzzer" -max_total_time="$SECONDS_EACH" -timeout=10 -rss_limit_mb=2560 \
      -malloc_limit_mb=1024 -dict="fuzz/dict/$t.dict" -print_final_stats=1 \
      -artifact_prefix="$work/" "$work/corpus" >"$work/log.txt" 2>&1; then
    status=1
    echo "fuzz: $t failed; the input and log are in $work/" >&2
    grep -E "ERROR|SUMMARY|==[0-9]+==" "$work/log.txt" | head -5 >&2 || true
  fi
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log.txt" | tail -1)
  printf '%-16s %12s %10s\n' "$t" "${runs:-?}" "$(( $(date +%s) - start ))"
done
exit "$status"

#!/usr/bin/env bash
# Fuzzes every parser of untrusted input with libFuzzer (docs/fuzzing.md): builds the fuzz targets
# of fuzz/ with clang-14 and ASan + UBSan in build-fuzz (a build of its own, the libraries
# instrumented too), then runs each target for N seconds on a copy of its seed corpus, up to
# nproc targets at a time. Exits 1 if any target crashes, leaks, hangs or runs out of memory, and
# prints the reproducer file. Only reads fuzz/corpus; new inputs stay under build-fuzz.
#
#   scripts/fuzz.sh [--seconds N] [--only TARGET]...   (default 60 s per target, every target)
#
# FUZZ_BUILD_DIR overrides build-fuzz. DROPD_BUILD_LOCK=<file> holds that flock(1) lock during the
# build step only (so a shared machine never runs two builds at once, while fuzzing runs unlocked).
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=60
only=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="${2:?--seconds needs a number}"; shift 2 ;;
    --seconds=*) seconds="${1#--seconds=}"; shift ;;
    --only) only+=("${2:?--only needs a target name}"); shift 2 ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "fuzz.sh: unknown argument '$1' (try --help)" >&2; exit 2 ;;
  esac
done
if ! [[ "$seconds" =~ ^[1-9][0-9]*$ ]]; then
  echo "fuzz.sh: --seconds must be a positive integer, got '$seconds'" >&2
  exit 2
fi

./scripts/install_deps.sh
BUILD_DIR="${FUZZ_BUILD_DIR:-build-fuzz}"
start=$(date +%s)

# The instrumented build is the one scripts/sanitize.sh runs the tests in (a second call builds
# nothing new); only the fuzz targets and what they need are built here.
./scripts/clang_asan_build.sh dropd_fuzzers
built=$(date +%s)
echo "fuzz.sh: build took $((built - start)) s"

targets=()
for source in fuzz/*_fuzzer.cc; do
  name=$(basename "$source" _fuzzer.cc)
  if [ ${#only[@]} -eq 0 ] || [[ " ${only[*]} " == *" $name "* ]]; then targets+=("$name"); fi
done
[ ${#targets[@]} -gt 0 ] || { echo "fuzz.sh: no target matches ${only[*]}" >&2; exit 2; }

# One target: fresh corpus copy, artifacts in their own folder, the log kept for the summary.
fuzz_one() {
  local name=$1 work="$BUILD_DIR/fuzz-runs/$1"
  rm -rf "$work"
  mkdir -p "$work/corpus" "$work/artifacts"
  cp fuzz/corpus/"$name"/* "$work/corpus/"
  local rc=0
  ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=0" \
  UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
    "$BUILD_DIR/fuzz/${name}_fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -max_len=8192 -print_final_stats=1 -artifact_prefix="$work/artifacts/" "$work/corpus" \
      >"$work/log.txt" 2>&1 || rc=$?
  echo "$rc" >"$work/rc"
}

failed=0
running=0
for name in "${targets[@]}"; do
  fuzz_one "$name" &  # its exit status is read back from $work/rc below
  running=$((running + 1))
  if [ "$running" -ge "$(nproc)" ]; then wait -n || true; running=$((running - 1)); fi
done
wait || true

for name in "${targets[@]}"; do
  work="$BUILD_DIR/fuzz-runs/$name"
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log.txt" | tail -1)
  corpus=$(find "$work/corpus" -type f | wc -l)
  artifacts=$(find "$work/artifacts" -type f | sort)
  rc=$(cat "$work/rc" 2>/dev/null || echo "?")
  if [ "$rc" != 0 ] || [ -n "$artifacts" ]; then
    failed=1
    echo "fuzz.sh: $name FAILED (exit $rc) after ${runs:-?} runs (log: $work/log.txt)"
    grep -m1 -E "ERROR: |runtime error|terminate called|fuzz invariant" "$work/log.txt" || true
    for file in $artifacts; do
      echo "  reproducer: $file"
      echo "  rerun:      $BUILD_DIR/fuzz/${name}_fuzzer $file"
    done
  else
    echo "fuzz.sh: $name ok: ${runs:-?} runs in ${seconds} s, corpus ${corpus} inputs"
  fi
done
echo "fuzz.sh: total $(( $(date +%s) - start )) s (build $((built - start)) s)"
exit "$failed"

#!/usr/bin/env bash
# Runs the whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer: memory errors,
# leaks and undefined behaviour abort the test that hits them. The build is the clang-14 one that
# scripts/fuzz.sh uses too (scripts/clang_asan_build.sh, build-fuzz), so CI compiles the
# instrumented project once; the fuzz seed corpora replay as ctest tests (fuzz_replay.*) under the
# sanitizers too. Extra arguments go to ctest, e.g. a subset:
#
#   scripts/sanitize.sh                                  # every test
#   scripts/sanitize.sh -R '^(Tracker|LocalMapper)'
#
# Left out by default (SANITIZE_EXCLUDE, a ctest -E regex, replaces the list):
#  * the libtorch "NeedsALibtorchBuild" tests: this build has no libtorch on purpose (they fail
#    under CI=true to catch a normal build without it; scripts/test.sh runs them);
#  * the long end-to-end runs (each 4-80 s in the release build): under ASan + UBSan + coverage at
#    -O1, Eigen/Ceres-heavy code runs about 100x slower and a 4 s release test passed 600 s
#    (measured 2026-12-17); also the Slurm cluster, speed-benchmark, live-run and model-resize runs
#    (2026-12-18), the motion-check and streamed-run-output runs (stop 13), the depth_every run
#    (2026-12-25). Every layer keeps its unit and short end-to-end tests in the run.
# SANITIZE_BUDGET_S=N stops the test run after N seconds (ctest killed, exit 124), so CI cannot
# overrun its time limit on a slow machine.
# For a g++ sanitizer build instead: BUILD_DIR=build-asan scripts/build.sh -DDROPD_SANITIZE=ON.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install_deps.sh
start=$(date +%s)
./scripts/clang_asan_build.sh
BUILD_DIR="${FUZZ_BUILD_DIR:-build-fuzz}"
echo "sanitize.sh: build took $(( $(date +%s) - start )) s"
export DROPD_CACHE="${DROPD_CACHE:-$PWD/$BUILD_DIR/cache}"
# Leaks in third-party libraries we do not build (scripts/lsan.supp: OpenCV, libusb/libdc1394) are
# not ours; full malloc stacks so that the suppressions match frames of the third-party library.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1:fast_unwind_on_malloc=0}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$PWD/scripts/lsan.supp:print_suppressions=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
cd "$BUILD_DIR"
default_exclude='NeedsALibtorchBuild|StructuredDepthTest|StructuredDepthRunTest|MotionCheckRunTest|RunOutputsTest|LoopCloserTest\.(VerifiedLoop|PlantedFalse)|SlamSystemTest|MultiMapTest|DemoCommandTest|PhotoPlaceRecognitionTest|SuiteBenchmarkTest\.TinySuite|DynamicMasksRunTest|RelocalisationTest|ReportRunTest|BenchCommandTest\.TumBench|BatchCommandTest|ImageFolderRunTest|InstallTest|PythonTest|ViewerRunTest|SpeedBenchmarkTest\.(RunsTwo|RealModels)|LiveRunTest\.(SlowTracking|Cli)|SlurmBatchCommandTest|DepthEveryRunTest|YoloResizerTest\.(InMemory|EqualsThePython)|SystemTest\.(TracksTheSequence|SequentialRuns|SavedMaps)'
budget=()
if [ -n "${SANITIZE_BUDGET_S:-}" ]; then budget=(timeout --signal=TERM "$SANITIZE_BUDGET_S"); fi
set +e
"${budget[@]}" ctest --output-on-failure --parallel "$(nproc)" --timeout 1800 \
  -E "${SANITIZE_EXCLUDE:-$default_exclude}" "$@" 2>&1 | tee ctest-sanitize.log
rc=${PIPESTATUS[0]}
set -e
# Name the findings, so a CI log says at once whether a failure is a sanitizer report.
grep -E "ERROR: (AddressSanitizer|LeakSanitizer)|runtime error:" ctest-sanitize.log | sort | uniq -c || true
[ "$rc" = 124 ] && echo "sanitize.sh: stopped after the ${SANITIZE_BUDGET_S} s budget"
echo "sanitize.sh: total $(( $(date +%s) - start )) s"
exit "$rc"

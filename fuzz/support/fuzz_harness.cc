#include "fuzz/support/fuzz_harness.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstdlib>

namespace dropd::fuzz {
namespace {

FuzzOutcome& Outcome() {
  static FuzzOutcome outcome;
  return outcome;
}

}  // namespace

const FuzzOutcome& LastOutcome() { return Outcome(); }

void FuzzRequire(bool condition, const char* what) {
  if (condition) return;
  std::fprintf(stderr, "fuzz invariant violated: %s\n", what);
  std::abort();
}

namespace detail {

void BeginInput() {
  static const bool silenced = [] {
    // Warnings about odd but accepted input are the common case under fuzzing; printing them
    // would cost more time than parsing. Set DROPD_FUZZ_LOGS=1 to see them when reproducing.
    if (std::getenv("DROPD_FUZZ_LOGS") == nullptr) spdlog::set_level(spdlog::level::off);
    return true;
  }();
  (void)silenced;
}

void RecordAccepted() { Outcome() = {true, ""}; }

void RecordRejected(const char* message) { Outcome() = {false, message}; }

}  // namespace detail
}  // namespace dropd::fuzz

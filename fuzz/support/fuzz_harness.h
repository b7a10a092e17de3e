#pragma once

// What every fuzz target shares. DropD's contract for untrusted input is: either the parser
// returns a value that satisfies its documented invariants, or it throws one of the dropd::Error
// exceptions (InputError, ConfigError, ModelError) with a message. RunParser turns that contract
// into what a fuzzer can see: a dropd::Error is a normal rejection, any other exception escapes
// (std::terminate, a crash to libFuzzer), and FuzzRequire aborts when a returned value breaks an
// invariant. The outcome of the last input is kept for the replay driver, which prints it and
// checks the accept/reject expectation that a seed's file name states.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace dropd::fuzz {

struct FuzzOutcome {
  bool accepted = false;
  std::string message;  // the dropd::Error's what() when rejected
};

// Runs `parse` (a callable without arguments) under the contract above.
template <typename Parse>
void RunParser(Parse&& parse);

// The outcome of the last RunParser call.
const FuzzOutcome& LastOutcome();

// Aborts with `what` on stderr unless `condition` holds: a parser returned an invalid value.
void FuzzRequire(bool condition, const char* what);

// The fuzz input as text / bytes.
inline std::string_view AsText(const uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

namespace detail {
void BeginInput();  // once per process: silences the library's logs (they would flood the fuzzer)
void RecordAccepted();
void RecordRejected(const char* message);
}  // namespace detail

}  // namespace dropd::fuzz

#include "dropd/core/errors.h"

namespace dropd::fuzz {

template <typename Parse>
void RunParser(Parse&& parse) {
  detail::BeginInput();
  try {
    parse();
  } catch (const dropd::Error& e) {
    detail::RecordRejected(e.what());
    return;
  }
  detail::RecordAccepted();
}

}  // namespace dropd::fuzz

// The replay driver of the normal (g++) build: runs a fuzz target's LLVMFuzzerTestOneInput over
// the files of its seed corpus without libFuzzer, so ctest replays every seed and every crash
// reproducer added to the corpus as a cheap regression test. Arguments are files or folders
// (every regular file inside, in name order). A seed named ok_* must be accepted and one named
// bad_* rejected, so the test also fails when a parser starts rejecting valid input or accepting
// broken input; other names (e.g. crash reproducers) only must not crash.

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz/support/fuzz_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size);

namespace {

std::vector<std::filesystem::path> InputFiles(int argc, char** argv) {
  std::vector<std::filesystem::path> files;
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path arg(argv[i]);
    if (!std::filesystem::is_directory(arg)) {
      files.push_back(arg);
      continue;
    }
    std::vector<std::filesystem::path> inside;
    for (const auto& entry : std::filesystem::directory_iterator(arg)) {
      if (entry.is_regular_file()) inside.push_back(entry.path());
    }
    std::sort(inside.begin(), inside.end());
    files.insert(files.end(), inside.begin(), inside.end());
  }
  return files;
}

// False (with a message) when the outcome contradicts the expectation in the file's name.
bool Replay(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "%s: cannot read\n", file.c_str());
    return false;
  }
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  const dropd::fuzz::FuzzOutcome& outcome = dropd::fuzz::LastOutcome();
  std::printf("%s: %s%s\n", file.filename().c_str(),
              outcome.accepted ? "accepted" : "rejected: ", outcome.message.c_str());
  const std::string name = file.filename().string();
  if (name.rfind("ok_", 0) == 0 && !outcome.accepted) {
    std::fprintf(stderr, "%s: expected to be accepted\n", file.c_str());
    return false;
  }
  if (name.rfind("bad_", 0) == 0 && outcome.accepted) {
    std::fprintf(stderr, "%s: expected to be rejected\n", file.c_str());
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::filesystem::path> files = InputFiles(argc, argv);
  if (files.empty()) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR_OR_FILE...  (no input files found)\n", argv[0]);
    return 1;
  }
  int failures = 0;
  for (const auto& file : files) failures += Replay(file) ? 0 : 1;
  std::printf("replayed %zu inputs, %d unexpected outcomes\n", files.size(), failures);
  return failures == 0 ? 0 : 1;
}

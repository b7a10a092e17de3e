// Fuzz target: place-recognition vocabularies (slam::Vocabulary::Load, read-only use of the slam
// layer). As for maps, the first byte picks the mode: even, the rest is a payload wrapped in a
// valid checksummed container; odd, the rest is the file as it is. An accepted vocabulary must
// quantise descriptors into words it has, so a malformed tree that slipped through shows up.

#include <string>

#include "dropd/slam/checksummed_file.h"
#include "dropd/slam/vocabulary.h"
#include "fuzz/support/fuzz_harness.h"
#include "fuzz/support/fuzz_input_file.h"

namespace {

// The file magic, private to vocabulary.cc; a format change there breaks the wrapped mode, which
// the ok_ seeds of the replay test then report.
constexpr std::string_view kVocabularyMagic = "DROPDVOC";

std::vector<dropd::slam::Descriptor> ProbeDescriptors() {
  std::vector<dropd::slam::Descriptor> probes(3);
  probes[1].words = {~0ull, ~0ull, ~0ull, ~0ull};
  probes[2].words = {0x5555555555555555ull, 0xaaaaaaaaaaaaaaaaull, 1ull, 0x8000000000000000ull};
  return probes;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const dropd::fuzz::FuzzInputFile input("vocabulary.dvoc");
  static const std::vector<dropd::slam::Descriptor> probes = ProbeDescriptors();
  const std::string bytes(dropd::fuzz::AsText(data + 1, size - 1));
  dropd::fuzz::RunParser([&] {
    if (data[0] % 2 == 0) {
      dropd::slam::WriteChecksummedFile(input.path(), kVocabularyMagic,
                                        dropd::slam::Vocabulary::kFormatVersion, bytes);
    } else {
      input.Write(bytes);
    }
    const dropd::slam::Vocabulary v = dropd::slam::Vocabulary::Load(input.path());
    for (const auto& d : probes) {
      const dropd::slam::WordId word = v.Quantize(d);
      dropd::fuzz::FuzzRequire(word < v.NumWords(), "descriptor quantised to an unknown word");
    }
    const dropd::slam::BowVector bow = v.Transform(probes);
    for (const auto& [word, weight] : bow) {
      dropd::fuzz::FuzzRequire(word < v.NumWords() && weight >= 0.0, "invalid bag of words");
    }
  });
  return 0;
}

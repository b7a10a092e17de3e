// Fuzz target: TUM file lists such as rgb.txt and depth.txt (io::ReadTimestampedList). Accepted
// entries must have finite, strictly increasing stamps and the line they came from.

#include <cmath>

#include "dropd/io/timestamped_list.h"
#include "fuzz/support/fuzz_harness.h"
#include "fuzz/support/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const dropd::fuzz::FuzzInputFile input("rgb.txt");
  dropd::fuzz::RunParser([&] {
    const auto entries =
        dropd::io::ReadTimestampedList(input.Write(dropd::fuzz::AsText(data, size)));
    dropd::fuzz::FuzzRequire(!entries.empty(), "accepted list is empty");
    for (std::size_t i = 0; i < entries.size(); ++i) {
      dropd::fuzz::FuzzRequire(std::isfinite(entries[i].timestamp), "accepted stamp not finite");
      dropd::fuzz::FuzzRequire(i == 0 || entries[i].timestamp > entries[i - 1].timestamp,
                               "accepted stamps are not strictly increasing");
      dropd::fuzz::FuzzRequire(entries[i].line > 0, "entry without a line number");
    }
  });
  return 0;
}

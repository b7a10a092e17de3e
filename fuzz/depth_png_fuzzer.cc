// Fuzz target: 16-bit depth PNGs (io::ReadDepthPng, OpenCV's decoder plus DropD's checks). An
// accepted image must be CV_32FC1 metres, finite and not negative (0 = no measurement).

#include <cmath>
#include <opencv2/core.hpp>

#include "dropd/io/depth_image.h"
#include "fuzz/support/fuzz_harness.h"
#include "fuzz/support/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const dropd::fuzz::FuzzInputFile input("depth.png");
  dropd::fuzz::RunParser([&] {
    const cv::Mat depth = dropd::io::ReadDepthPng(input.Write(dropd::fuzz::AsText(data, size)));
    dropd::fuzz::FuzzRequire(depth.type() == CV_32FC1 && !depth.empty(), "not a CV_32FC1 image");
    double min = 0.0;
    double max = 0.0;
    cv::minMaxLoc(depth, &min, &max);
    dropd::fuzz::FuzzRequire(min >= 0.0 && std::isfinite(max), "depth negative or not finite");
  });
  return 0;
}

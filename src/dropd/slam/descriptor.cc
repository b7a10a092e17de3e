#include "dropd/slam/descriptor.h"

#include <algorithm>
#include <cstring>

#include "dropd/core/assert.h"

namespace dropd::slam {

std::vector<Descriptor> DescriptorsFromMat(const cv::Mat& mat) {
  std::vector<Descriptor> out(mat.rows);
  if (mat.empty()) return out;
  DROPD_ASSERT(mat.type() == CV_8UC1 && mat.cols == 32, "descriptors must be N x 32 CV_8UC1");
  for (int r = 0; r < mat.rows; ++r) std::memcpy(out[r].words.data(), mat.ptr<uint8_t>(r), 32);
  return out;
}

cv::Mat DescriptorsToMat(const std::vector<Descriptor>& descriptors) {
  cv::Mat mat(static_cast<int>(descriptors.size()), 32, CV_8UC1);
  for (int r = 0; r < mat.rows; ++r) std::memcpy(mat.ptr<uint8_t>(r), descriptors[r].words.data(), 32);
  return mat;
}

Descriptor MedoidDescriptor(const std::vector<Descriptor>& descriptors) {
  DROPD_ASSERT(!descriptors.empty(), "medoid of an empty set");
  const std::size_t n = descriptors.size();
  if (n <= 2) return descriptors.front();
  std::vector<int> distances(n * n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const int d = HammingDistance(descriptors[i], descriptors[j]);
      distances[i * n + j] = d;
      distances[j * n + i] = d;
    }
  }
  int best_median = 257;
  std::size_t best = 0;
  std::vector<int> row(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::copy(distances.begin() + i * n, distances.begin() + (i + 1) * n, row.begin());
    std::nth_element(row.begin(), row.begin() + (n - 1) / 2, row.end());
    if (row[(n - 1) / 2] < best_median) {
      best_median = row[(n - 1) / 2];
      best = i;
    }
  }
  return descriptors[best];
}

}  // namespace dropd::slam

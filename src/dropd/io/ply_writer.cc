#include "dropd/io/ply_writer.h"

#include <sstream>

#include "dropd/io/atomic_file_writer.h"

namespace dropd::io {

void WritePly(const std::filesystem::path& path, const std::vector<ColoredPoint>& points) {
  std::ostringstream out(std::ios::binary);
  out << "ply\nformat binary_little_endian 1.0\ncomment written by DropD-SLAM\n"
      << "element vertex " << points.size() << "\n"
      << "property float x\nproperty float y\nproperty float z\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  for (const auto& p : points) {
    const float xyz[3] = {static_cast<float>(p.position.x()), static_cast<float>(p.position.y()),
                          static_cast<float>(p.position.z())};
    const unsigned char rgb[3] = {p.bgr[2], p.bgr[1], p.bgr[0]};
    out.write(reinterpret_cast<const char*>(xyz), sizeof(xyz));
    out.write(reinterpret_cast<const char*>(rgb), sizeof(rgb));
  }
  WriteFileAtomically(path, out.str(), /*binary=*/true);
}

}  // namespace dropd::io

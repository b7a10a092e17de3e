#include "dropd/app/frames_csv_writer.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include "dropd/core/errors.h"
#include "dropd/io/atomic_file_writer.h"

namespace dropd::app {
namespace {

// Columns before the timings, in file order.
constexpr const char* kBaseHeader =
    "index,timestamp,state,method,keypoints,removed_dynamic,without_depth,matches,inliers,"
    "keyframe,depth_scale,depth_sigma_factor,dropped_geometry,culled_dynamic_points,"
    "kept_static_instance,culled_instance_points";
constexpr std::size_t kBaseColumns = 16;
constexpr int kSecondsDecimals = 6;  // timestamps and depth scale factors
constexpr int kMsDecimals = 3;       // timings

std::vector<std::string> SplitCommas(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream s(line);
  std::string field;
  while (std::getline(s, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

std::string FormatMs(double ms) {
  std::ostringstream out;
  out << std::fixed;
  out.precision(kMsDecimals);
  out << ms;
  return out.str();
}

std::vector<std::string> SortedKeys(const std::map<std::string, double>& timings) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : timings) keys.push_back(key);
  return keys;  // std::map: already sorted
}

}  // namespace

FramesCsvWriter::FramesCsvWriter(std::filesystem::path path) : path_(std::move(path)) {}

std::string FramesCsvWriter::Header(const std::vector<std::string>& timing_keys) {
  std::string header = kBaseHeader;
  for (const auto& k : timing_keys) header += "," + k + "_ms";
  return header + "\n";
}

std::string FramesCsvWriter::Row(const FrameLog& f, const std::vector<std::string>& timing_keys) {
  std::ostringstream out;
  out << f.index << "," << std::fixed;
  out.precision(kSecondsDecimals);
  out << f.timestamp << "," << f.state << "," << f.method << "," << f.keypoints << ","
      << f.removed_dynamic << "," << f.without_depth << "," << f.matches << "," << f.inliers << ","
      << (f.keyframe ? 1 : 0) << "," << f.depth_scale << "," << f.depth_sigma_factor << ","
      << f.dropped_geometry << "," << f.culled_dynamic_points << "," << f.kept_static_instance
      << "," << f.culled_instance_points;
  out.precision(kMsDecimals);
  for (const auto& k : timing_keys) {
    const auto it = f.timings_ms.find(k);
    out << "," << (it == f.timings_ms.end() ? 0.0 : it->second);
  }
  out << "\n";
  return out.str();
}

void FramesCsvWriter::Append(const FrameLog& frame) {
  std::vector<std::string> keys = keys_;
  for (const auto& [key, value] : frame.timings_ms) {
    if (!std::binary_search(keys.begin(), keys.end(), key)) {
      keys.insert(std::upper_bound(keys.begin(), keys.end(), key), key);
    }
  }
  if (!started_) {
    keys_ = SortedKeys(frame.timings_ms);
    out_.open(path_, std::ios::out | std::ios::trunc);
    out_ << Header(keys_);
    started_ = true;
  } else if (keys != keys_) {
    Widen(keys);
  }
  out_ << Row(frame, keys_);
  out_.flush();
  if (!out_) throw InputError(path_.string(), "cannot write");
  ++rows_;
}

// Rewrites the rows on disk under the header with `keys`, then appends again. Values are copied
// as text, so the earlier rows keep their bytes; a new column gets what Row() writes for a
// missing module.
void FramesCsvWriter::Widen(const std::vector<std::string>& keys) {
  out_.close();
  spdlog::debug("{}: timing columns {} -> {}, rewriting {} rows", path_.string(), keys_.size(),
                keys.size(), rows_);
  std::ifstream in(path_);
  std::string line;
  if (!std::getline(in, line)) throw InputError(path_.string(), "cannot read back");
  std::map<std::string, std::size_t> column;  // timing key -> field index in the old rows
  for (std::size_t i = 0; i < keys_.size(); ++i) column[keys_[i]] = kBaseColumns + i;
  io::AtomicFileWriter writer(path_);
  writer.Write(Header(keys));
  const std::string missing = FormatMs(0.0);
  while (std::getline(in, line)) {
    const std::vector<std::string> fields = SplitCommas(line);
    if (fields.size() != kBaseColumns + keys_.size()) {
      throw InputError(path_.string(), "changed on disk while the run was writing it");
    }
    std::string row;
    for (std::size_t i = 0; i < kBaseColumns; ++i) row += (i == 0 ? "" : ",") + fields[i];
    for (const auto& k : keys) {
      const auto it = column.find(k);
      row += "," + (it == column.end() ? missing : fields[it->second]);
    }
    writer.Write(row + "\n");
  }
  in.close();
  writer.Commit();
  keys_ = keys;
  out_.open(path_, std::ios::out | std::ios::app);
}

void FramesCsvWriter::Finish() {
  if (!started_) {
    io::AtomicFileWriter writer(path_);
    writer.Write(Header({}));
    writer.Commit();
    started_ = true;
    return;
  }
  if (out_.is_open()) {
    out_.close();
    if (out_.fail()) throw InputError(path_.string(), "cannot write");
  }
}

}  // namespace dropd::app

#include "dropd/slam/map_serializer.h"

#include <spdlog/spdlog.h>

#include <unordered_set>

#include "dropd/core/errors.h"
#include "dropd/slam/binary_writer.h"
#include "dropd/slam/checksummed_file.h"
#include "dropd/slam/map_file_format.h"

namespace dropd::slam {
namespace {

using map_file::kNoId;

void WriteHeader(const MapFileInfo& info, BinaryWriter* out) {
  const PinholeCamera& c = info.camera;
  out->Put(static_cast<int32_t>(c.width()));
  out->Put(static_cast<int32_t>(c.height()));
  for (double v : {c.fx(), c.fy(), c.cx(), c.cy(), c.distortion().k1, c.distortion().k2,
                   c.distortion().p1, c.distortion().p2, c.distortion().k3}) {
    out->Put(v);
  }
  out->Put(static_cast<uint8_t>(info.depth_is_sensor ? 1 : 0));
  out->PutString(info.depth_source);
  out->Put(info.pyramid_scale_factor);
  out->Put(static_cast<uint32_t>(info.pyramid_levels));
  out->Put(info.grid_cell_px);
  out->Put(static_cast<int32_t>(info.covisibility_min_shared));
}

void WritePose(const Rigid3d& T, BinaryWriter* out) {
  const Quatd& q = T.rotation();
  for (double v : {q.w(), q.x(), q.y(), q.z()}) out->Put(v);
  out->PutVec3(T.translation());
}

void WriteKeyFrame(const KeyFrame& kf, const std::unordered_set<const KeyFrame*>& keyframes,
                   const std::unordered_set<const MapPoint*>& points, BinaryWriter* out) {
  out->Put(static_cast<uint64_t>(kf.id()));
  out->Put(static_cast<uint64_t>(kf.frame_id()));
  out->Put(kf.timestamp());
  WritePose(kf.T_cam_world(), out);
  out->Put(static_cast<uint8_t>(kf.is_origin() ? 1 : 0));
  out->Put(static_cast<int32_t>(kf.component()));
  const KeyFrame* parent = kf.parent();
  out->Put(parent != nullptr && keyframes.count(parent) > 0 ? static_cast<uint64_t>(parent->id())
                                                            : kNoId);
  const FeatureSet& f = kf.features();
  out->Put(static_cast<uint64_t>(f.size()));
  for (std::size_t i = 0; i < f.size(); ++i) {
    out->PutVec2(f.keypoints[i]);
    out->PutVec2(f.raw_keypoints[i]);
    out->Put(static_cast<int32_t>(f.levels[i]));
    out->Put(f.angles[i]);
    out->PutDescriptor(f.descriptors[i]);
    out->Put(f.depths[i]);
    out->PutBytes(&f.colors[i][0], 3);
    out->Put(kf.depths()[i]);
    // Only associations that the point confirms: both directions must agree when loading.
    const MapPoint* mp = kf.map_point(static_cast<int>(i));
    const bool linked =
        mp != nullptr && points.count(mp) > 0 && mp->IndexIn(&kf) == static_cast<int>(i);
    out->Put(linked ? static_cast<uint64_t>(mp->id()) : kNoId);
  }
  std::vector<uint64_t> loops;
  for (const KeyFrame* other : kf.loop_edges()) {
    if (keyframes.count(other) > 0) loops.push_back(other->id());
  }
  out->Put(static_cast<uint64_t>(loops.size()));
  for (uint64_t id : loops) out->Put(id);
}

void WritePoint(const MapPoint& mp, const std::unordered_set<const KeyFrame*>& keyframes,
                BinaryWriter* out) {
  out->Put(static_cast<uint64_t>(mp.id()));
  out->PutVec3(mp.position());
  out->PutDescriptor(mp.descriptor());
  const cv::Vec3b color = mp.color();
  out->PutBytes(&color[0], 3);
  std::vector<std::pair<uint64_t, uint32_t>> observations;
  for (const auto& [kf, index] : mp.observations()) {
    if (keyframes.count(kf) > 0) observations.emplace_back(kf->id(), static_cast<uint32_t>(index));
  }
  const KeyFrame* reference = mp.reference_keyframe();
  out->Put(reference != nullptr && keyframes.count(reference) > 0
               ? static_cast<uint64_t>(reference->id())
               : observations.front().first);
  out->Put(static_cast<uint64_t>(observations.size()));
  for (const auto& [id, index] : observations) {
    out->Put(id);
    out->Put(index);
  }
}

bool HasSavedObservation(const MapPoint& mp, const std::unordered_set<const KeyFrame*>& keyframes) {
  for (const auto& [kf, index] : mp.observations()) {
    if (keyframes.count(kf) > 0) return true;
  }
  return false;
}

}  // namespace

void MapLoadOptions::Check() const {
  if (!(max_intrinsics_difference_px >= 0.0)) {
    throw ConfigError("slam.map_file.max_intrinsics_difference_px", "must be >= 0");
  }
  if (!(max_distortion_difference >= 0.0)) {
    throw ConfigError("slam.map_file.max_distortion_difference", "must be >= 0");
  }
}

void SaveMap(const Map& map, const MapFileInfo& info, const std::filesystem::path& path) {
  BinaryWriter out;
  std::size_t num_keyframes = 0;
  std::size_t num_points = 0;
  {
    std::lock_guard lock(map.mutex());
    const std::vector<KeyFrame*> keyframes = map.KeyFrames();
    const std::unordered_set<const KeyFrame*> keyframe_set(keyframes.begin(), keyframes.end());
    std::vector<const MapPoint*> points;
    for (const MapPoint* mp : map.MapPoints()) {
      if (HasSavedObservation(*mp, keyframe_set)) points.push_back(mp);
    }
    const std::unordered_set<const MapPoint*> point_set(points.begin(), points.end());
    WriteHeader(info, &out);
    out.Put(static_cast<uint64_t>(keyframes.size()));
    for (const KeyFrame* kf : keyframes) WriteKeyFrame(*kf, keyframe_set, point_set, &out);
    out.Put(static_cast<uint64_t>(points.size()));
    for (const MapPoint* mp : points) WritePoint(*mp, keyframe_set, &out);
    num_keyframes = keyframes.size();
    num_points = points.size();
  }
  WriteChecksummedFile(path, map_file::kMagic, kMapFormatVersion, out.data());
  spdlog::info("map: saved {} keyframes and {} points to {} ({:.1f} MB)", num_keyframes, num_points,
               path.string(), out.size() / 1e6);
}

}  // namespace dropd::slam

// LoadMap: parse every record, validate the whole graph, and only then build the Map.

#include <spdlog/spdlog.h>

#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include "dropd/core/errors.h"
#include "dropd/slam/binary_reader.h"
#include "dropd/slam/checksummed_file.h"
#include "dropd/slam/map_file_format.h"
#include "dropd/slam/map_serializer.h"

namespace dropd::slam {
namespace {

using map_file::kNoId;

struct KeyFrameRecord {
  uint64_t id = 0;
  uint64_t frame_id = 0;
  double timestamp = 0.0;
  Rigid3d T_cam_world;
  bool origin = false;
  int component = 0;
  uint64_t parent = kNoId;
  std::shared_ptr<FeatureSet> features = std::make_shared<FeatureSet>();
  std::vector<double> depths;
  std::vector<uint64_t> point_ids;
  std::vector<uint64_t> loop_edges;
};

struct PointRecord {
  uint64_t id = 0;
  Vec3d position;
  Descriptor descriptor;
  cv::Vec3b color;
  uint64_t reference = kNoId;
  std::vector<std::pair<uint64_t, uint32_t>> observations;
};

bool Finite(const Vec2d& v) { return v.allFinite(); }

MapFileInfo ReadHeader(BinaryReader& in) {
  MapFileInfo info;
  const int width = in.Get<int32_t>();
  const int height = in.Get<int32_t>();
  double v[9];
  for (double& x : v) x = in.Get<double>();
  try {
    info.camera =
        PinholeCamera(width, height, v[0], v[1], v[2], v[3], {v[4], v[5], v[6], v[7], v[8]});
    info.camera.Check();
  } catch (const ConfigError& e) {
    in.Fail(std::string("invalid camera in map file: ") + e.what());
  }
  info.depth_is_sensor = in.Get<uint8_t>() != 0;
  info.depth_source = in.GetString(map_file::kMaxDepthSourceLength);
  info.pyramid_scale_factor = in.Get<double>();
  info.pyramid_levels = static_cast<int>(in.Get<uint32_t>());
  info.grid_cell_px = in.Get<double>();
  info.covisibility_min_shared = in.Get<int32_t>();
  if (!(info.pyramid_scale_factor > 1.0) || info.pyramid_levels < 1 ||
      info.pyramid_levels > map_file::kMaxPyramidLevels || !(info.grid_cell_px >= 1.0 && info.grid_cell_px <= 1024.0) ||
      info.covisibility_min_shared < 1) {
    in.Fail("invalid pyramid, grid or covisibility settings");
  }
  return info;
}

void CheckCamera(const PinholeCamera& saved, const PinholeCamera& expected, const MapLoadOptions& o,
                 const std::string& file) {
  const Distortion& a = saved.distortion();
  const Distortion& b = expected.distortion();
  const bool same = saved.width() == expected.width() && saved.height() == expected.height() &&
                    std::abs(saved.fx() - expected.fx()) <= o.max_intrinsics_difference_px &&
                    std::abs(saved.fy() - expected.fy()) <= o.max_intrinsics_difference_px &&
                    std::abs(saved.cx() - expected.cx()) <= o.max_intrinsics_difference_px &&
                    std::abs(saved.cy() - expected.cy()) <= o.max_intrinsics_difference_px &&
                    std::abs(a.k1 - b.k1) <= o.max_distortion_difference &&
                    std::abs(a.k2 - b.k2) <= o.max_distortion_difference &&
                    std::abs(a.p1 - b.p1) <= o.max_distortion_difference &&
                    std::abs(a.p2 - b.p2) <= o.max_distortion_difference &&
                    std::abs(a.k3 - b.k3) <= o.max_distortion_difference;
  if (!same) {
    throw InputError(file, "map was built with another camera (" + saved.ToString() +
                               ") than the one in use (" + expected.ToString() + ")");
  }
}

Rigid3d ReadPose(BinaryReader& in) {
  double q[4];
  for (double& x : q) x = in.Get<double>();
  const Vec3d t = in.GetVec3();
  const Quatd rotation(q[0], q[1], q[2], q[3]);
  if (!t.allFinite() || !rotation.coeffs().allFinite() || std::abs(rotation.norm() - 1.0) > 1e-6) {
    in.Fail("invalid keyframe pose");
  }
  return Rigid3d(rotation, t);
}

// Keypoints are image positions: undistortion moves them a little, never a whole image away.
bool NearImage(const Vec2d& p, const PinholeCamera& camera) {
  return Finite(p) && p.x() >= -camera.width() && p.x() <= 2.0 * camera.width() && p.y() >= -camera.height() &&
         p.y() <= 2.0 * camera.height();
}

void ReadFeatures(BinaryReader& in, const MapFileInfo& info, KeyFrameRecord* kf) {
  const std::size_t n = in.GetCount(map_file::kFeatureBytes, "keypoint");
  FeatureSet& f = *kf->features;
  for (std::size_t i = 0; i < n; ++i) {
    f.keypoints.push_back(in.GetVec2());
    f.raw_keypoints.push_back(in.GetVec2());
    f.levels.push_back(in.Get<int32_t>());
    f.angles.push_back(in.Get<float>());
    f.descriptors.push_back(in.GetDescriptor());
    f.depths.push_back(in.Get<double>());
    cv::Vec3b color;
    in.GetBytes(&color[0], 3);
    f.colors.push_back(color);
    kf->depths.push_back(in.Get<double>());
    kf->point_ids.push_back(in.Get<uint64_t>());
    if (!NearImage(f.keypoints.back(), info.camera) || !NearImage(f.raw_keypoints.back(), info.camera) ||
        f.levels.back() < 0 ||
        f.levels.back() >= info.pyramid_levels || !std::isfinite(f.angles.back()) ||
        !(f.depths.back() >= 0.0) || !std::isfinite(f.depths.back()) ||
        !(kf->depths.back() >= 0.0) || !std::isfinite(kf->depths.back())) {
      in.Fail("invalid keypoint " + std::to_string(i) + " of keyframe " + std::to_string(kf->id));
    }
  }
  f.grid = FeatureGrid(f.keypoints, info.camera.width(), info.camera.height(), info.grid_cell_px);
}

std::vector<KeyFrameRecord> ReadKeyFrames(BinaryReader& in, const MapFileInfo& info) {
  std::vector<KeyFrameRecord> keyframes(in.GetCount(map_file::kKeyFrameBytes, "keyframe"));
  for (std::size_t k = 0; k < keyframes.size(); ++k) {
    KeyFrameRecord& kf = keyframes[k];
    kf.id = in.Get<uint64_t>();
    if (k > 0 && kf.id <= keyframes[k - 1].id) in.Fail("keyframe ids are not increasing");
    kf.frame_id = in.Get<uint64_t>();
    kf.timestamp = in.Get<double>();
    kf.T_cam_world = ReadPose(in);
    kf.origin = in.Get<uint8_t>() != 0;
    kf.component = in.Get<int32_t>();
    if (kf.component < 0)
      in.Fail("keyframe " + std::to_string(kf.id) + " has a negative component");
    kf.parent = in.Get<uint64_t>();
    ReadFeatures(in, info, &kf);
    kf.loop_edges.resize(in.GetCount(sizeof(uint64_t), "loop edge"));
    for (uint64_t& id : kf.loop_edges) id = in.Get<uint64_t>();
  }
  return keyframes;
}

std::vector<PointRecord> ReadPoints(BinaryReader& in) {
  std::vector<PointRecord> points(in.GetCount(map_file::kPointBytes, "map point"));
  for (std::size_t p = 0; p < points.size(); ++p) {
    PointRecord& mp = points[p];
    mp.id = in.Get<uint64_t>();
    if (p > 0 && mp.id <= points[p - 1].id) in.Fail("map point ids are not increasing");
    mp.position = in.GetVec3();
    if (!mp.position.allFinite()) in.Fail("invalid position of map point " + std::to_string(mp.id));
    mp.descriptor = in.GetDescriptor();
    in.GetBytes(&mp.color[0], 3);
    mp.reference = in.Get<uint64_t>();
    mp.observations.resize(in.GetCount(map_file::kObservationBytes, "observation"));
    for (auto& [kf, index] : mp.observations) {
      kf = in.Get<uint64_t>();
      index = in.Get<uint32_t>();
    }
  }
  return points;
}

// Keyframe graph: parents and loop edges name saved keyframes, the tree has no cycle.
void ValidateKeyFrames(const std::vector<KeyFrameRecord>& keyframes, BinaryReader& in) {
  std::unordered_map<uint64_t, const KeyFrameRecord*> by_id;
  for (const auto& kf : keyframes) by_id[kf.id] = &kf;
  std::unordered_set<int> origins;
  for (const auto& kf : keyframes) {
    if (kf.origin && !origins.insert(kf.component).second) {
      in.Fail("component " + std::to_string(kf.component) + " has more than one origin keyframe");
    }
    if (kf.parent != kNoId && (kf.parent == kf.id || by_id.count(kf.parent) == 0)) {
      in.Fail("keyframe " + std::to_string(kf.id) + " has an unknown parent");
    }
    for (uint64_t other : kf.loop_edges) {
      if (other == kf.id || by_id.count(other) == 0) {
        in.Fail("keyframe " + std::to_string(kf.id) + " has a loop edge to an unknown keyframe");
      }
    }
  }
  for (const auto& kf : keyframes) {
    std::size_t steps = 0;
    for (uint64_t up = kf.parent; up != kNoId; up = by_id.at(up)->parent) {
      if (++steps > keyframes.size()) in.Fail("the spanning tree has a cycle");
    }
  }
}

// Every observation names a saved keyframe and keypoint, and is mirrored by that keypoint's
// association (and vice versa: the counts must match, each keypoint holding at most one point).
void ValidatePoints(const std::vector<PointRecord>& points,
                    const std::vector<KeyFrameRecord>& keyframes, BinaryReader& in) {
  std::unordered_map<uint64_t, const KeyFrameRecord*> by_id;
  std::size_t associations = 0;
  for (const auto& kf : keyframes) {
    by_id[kf.id] = &kf;
    for (uint64_t id : kf.point_ids) associations += id != kNoId;
  }
  std::size_t observations = 0;
  for (const auto& mp : points) {
    const std::string name = "map point " + std::to_string(mp.id);
    if (mp.observations.empty()) in.Fail(name + " has no observation");
    if (by_id.count(mp.reference) == 0) in.Fail(name + " has an unknown reference keyframe");
    std::unordered_set<uint64_t> seen;
    for (const auto& [kf_id, index] : mp.observations) {
      const auto it = by_id.find(kf_id);
      if (it == by_id.end()) in.Fail(name + " is observed by an unknown keyframe");
      if (!seen.insert(kf_id).second) in.Fail(name + " is observed twice by one keyframe");
      if (index >= it->second->point_ids.size() || it->second->point_ids[index] != mp.id) {
        in.Fail(name + " has an observation that its keyframe does not confirm");
      }
      ++observations;
    }
  }
  if (observations != associations) {
    in.Fail("keypoint associations and map point observations do not match");
  }
}

std::unique_ptr<Map> Build(const std::vector<KeyFrameRecord>& keyframes,
                           const std::vector<PointRecord>& points, const MapFileInfo& info) {
  auto map = std::make_unique<Map>();
  std::lock_guard lock(map->mutex());
  std::unordered_map<uint64_t, KeyFrame*> kfs;
  for (const auto& r : keyframes) {
    kfs[r.id] = map->RestoreKeyFrame(r.id, r.frame_id, r.timestamp, r.features, r.depths,
                                     r.T_cam_world, r.component, r.origin);
  }
  for (const auto& r : points) {
    MapPoint* mp = map->RestoreMapPoint(r.id, r.position, kfs.at(r.reference), r.color);
    mp->SetDescriptor(r.descriptor);
    for (const auto& [kf_id, index] : r.observations) {
      KeyFrame* kf = kfs.at(kf_id);
      mp->AddObservation(kf, static_cast<int>(index));
      kf->AddMapPoint(static_cast<int>(index), mp);
    }
  }
  for (const auto& r : keyframes) {
    if (r.parent != kNoId) kfs.at(r.id)->ChangeParent(kfs.at(r.parent));
    for (uint64_t other : r.loop_edges) kfs.at(r.id)->AddLoopEdge(kfs.at(other));
  }
  for (KeyFrame* kf : map->KeyFrames()) kf->UpdateConnections(info.covisibility_min_shared);
  const ScalePyramid pyramid(info.pyramid_scale_factor, info.pyramid_levels);
  for (MapPoint* mp : map->MapPoints()) mp->UpdateNormalAndDepth(pyramid);
  return map;
}

}  // namespace

LoadedMap LoadMap(const std::filesystem::path& path, const PinholeCamera& expected_camera,
                  const MapLoadOptions& options) {
  options.Check();
  const std::string payload = ReadChecksummedFile(path, map_file::kMagic, kMapFormatVersion, "map");
  BinaryReader in(payload, path.string());
  LoadedMap loaded;
  loaded.info = ReadHeader(in);
  CheckCamera(loaded.info.camera, expected_camera, options, path.string());
  const std::vector<KeyFrameRecord> keyframes = ReadKeyFrames(in, loaded.info);
  const std::vector<PointRecord> points = ReadPoints(in);
  if (in.remaining() != 0) in.Fail("unexpected bytes after the map points");
  ValidateKeyFrames(keyframes, in);
  ValidatePoints(points, keyframes, in);
  loaded.map = Build(keyframes, points, loaded.info);
  loaded.info.num_keyframes = keyframes.size();
  loaded.info.num_map_points = points.size();
  spdlog::info("map: loaded {} keyframes and {} points from {}", keyframes.size(), points.size(),
               path.string());
  return loaded;
}

}  // namespace dropd::slam

#pragma once

// A keyframe: a tracked frame promoted into the map. It owns the associations from its keypoints to
// map points, its place in the covisibility graph (keyframes sharing map points, weighted by the
// number shared), the spanning tree (parent = most covisible keyframe at insertion) and loop edges.
// Poses are stored as T_cam_world (for projection) with the inverse cached.
//
// Thread safety: like MapPoint, all access happens under Map::mutex().

#include <map>
#include <memory>
#include <set>
#include <vector>

#include "dropd/core/rigid3d.h"
#include "dropd/slam/feature_set.h"
#include "dropd/slam/keyframe_order.h"

namespace dropd::slam {

class MapPoint;

class KeyFrame {
 public:
  KeyFrame(std::size_t id, std::size_t frame_id, Timestamp timestamp,
           std::shared_ptr<const FeatureSet> features, std::vector<double> depths,
           const Rigid3d& T_cam_world);

  std::size_t id() const { return id_; }
  std::size_t frame_id() const { return frame_id_; }
  Timestamp timestamp() const { return timestamp_; }
  const FeatureSet& features() const { return *features_; }
  const std::shared_ptr<const FeatureSet>& feature_ptr() const { return features_; }
  std::size_t size() const { return features_->size(); }
  // Depth used for this keyframe's priors (measured depth after scale correction), 0 = none.
  const std::vector<double>& depths() const { return depths_; }
  // Per-keypoint sigma_d of those depths from the online reliability estimate
  // (depth_reliability_estimator.h); empty or 0 = the depth noise model's own.
  const std::vector<double>& depth_sigmas() const { return depth_sigmas_; }
  void SetDepthSigmas(std::vector<double> sigmas) { depth_sigmas_ = std::move(sigmas); }

  const Rigid3d& T_cam_world() const { return T_cam_world_; }
  const Rigid3d& T_world_cam() const { return T_world_cam_; }
  void SetPose(const Rigid3d& T_cam_world);
  // The pose even after culling: a bad keyframe is expressed relative to its parent at removal,
  // so frames tracked against it still get a pose that follows later corrections of the map.
  Rigid3d ResolvedT_cam_world() const;
  Vec3d camera_center() const { return T_world_cam_.translation(); }
  // The world rescaled by `scale` about its origin (slam/map_scale_anchor.h): the pose's and, for a
  // culled keyframe, the relative pose's translations scale with it.
  void ScaleTranslations(double scale);

  // Keypoint -> map point associations.
  MapPoint* map_point(int index) const { return map_points_[index]; }
  const std::vector<MapPoint*>& map_points() const { return map_points_; }
  void AddMapPoint(int index, MapPoint* point) { map_points_[index] = point; }
  void EraseMapPoint(int index) { map_points_[index] = nullptr; }
  void EraseMapPoint(const MapPoint* point);
  void ReplaceMapPoint(int index, MapPoint* point) { map_points_[index] = point; }
  // Number of good map points whose observation score (depth observations count 2) reaches
  // `min_observations`.
  int NumTrackedMapPoints(int min_observations) const;

  // Covisibility graph.
  void UpdateConnections(int min_shared_points);
  void AddConnection(KeyFrame* other, int weight);
  void EraseConnection(KeyFrame* other);
  std::vector<KeyFrame*> BestCovisibles(int n) const;
  std::vector<KeyFrame*> CovisiblesWithWeightAtLeast(int weight) const;
  const std::vector<KeyFrame*>& OrderedCovisibles() const { return ordered_covisibles_; }
  int Weight(KeyFrame* other) const;

  // Spanning tree and loop edges.
  KeyFrame* parent() const { return parent_; }
  const std::set<KeyFrame*, KeyFrameIdLess>& children() const { return children_; }
  void ChangeParent(KeyFrame* parent);
  void AddLoopEdge(KeyFrame* other);
  const std::set<KeyFrame*, KeyFrameIdLess>& loop_edges() const { return loop_edges_; }

  // Removes the keyframe from the graph: drops its observations, reconnects its children to
  // covisible keyframes of the tree. The origin keyframe is never removed.
  void SetBad();
  bool IsBad() const { return bad_; }
  // Protects a keyframe from culling while the loop closer works with it.
  void SetNotErase(bool not_erase) { not_erase_ = not_erase; }
  // The first keyframe of a map anchors its gauge and is never culled.
  void MarkOrigin() { origin_ = true; }
  void UnmarkOrigin() { origin_ = false; }  // after its map was merged into another
  bool is_origin() const { return origin_; }
  // Connected component ("sub-map"): a new one starts when tracking is lost for good; loop
  // closing merges components. Culled keyframes report their parent's component.
  int component() const { return component_; }
  void SetComponent(int component) { component_ = component; }
  int ResolvedComponent() const;

  // Indices of keypoints within `radius` px of (x, y), optionally restricted to pyramid levels.
  std::vector<int> FeaturesInArea(double x, double y, double radius, int min_level = -1,
                                  int max_level = -1) const;
  // Median depth of its map points in this camera (used for triangulation baselines).
  double SceneMedianDepth() const;

  // Loop-closing bookkeeping.
  std::size_t loop_query = static_cast<std::size_t>(-1);
  int loop_words = 0;
  double loop_score = 0.0;
  std::size_t local_ba_for_keyframe = static_cast<std::size_t>(-1);
  std::size_t fixed_ba_for_keyframe = static_cast<std::size_t>(-1);
  std::size_t fuse_target_for_keyframe = static_cast<std::size_t>(-1);

 private:
  void SortConnections();

  std::size_t id_;
  std::size_t frame_id_;
  Timestamp timestamp_;
  std::shared_ptr<const FeatureSet> features_;
  std::vector<double> depths_;
  std::vector<double> depth_sigmas_;
  Rigid3d T_cam_world_;
  Rigid3d T_world_cam_;
  std::vector<MapPoint*> map_points_;

  std::map<KeyFrame*, int, KeyFrameIdLess> connection_weights_;
  std::vector<KeyFrame*> ordered_covisibles_;
  std::vector<int> ordered_weights_;

  KeyFrame* parent_ = nullptr;
  Rigid3d T_cam_parent_;  // set when the keyframe is culled
  std::set<KeyFrame*, KeyFrameIdLess> children_;
  std::set<KeyFrame*, KeyFrameIdLess> loop_edges_;
  bool bad_ = false;
  bool not_erase_ = false;
  bool origin_ = false;
  int component_ = 0;
};

}  // namespace dropd::slam

#include "dropd/sim/scene.h"

#include <algorithm>

#include "dropd/core/assert.h"
#include "dropd/core/errors.h"
#include "dropd/sim/lighting_baker.h"

namespace dropd::sim {

int Scene::AddTexture(const cv::Mat& bgr, bool photo) {
  DROPD_ASSERT(!finalized_, "scene is finalised");
  DROPD_ASSERT(!bgr.empty() && bgr.type() == CV_8UC3, "textures are CV_8UC3");
  images_.push_back(bgr);
  photo_.push_back(photo);
  return static_cast<int>(images_.size()) - 1;
}

void Scene::AddObject(const std::vector<SurfacePolygon>& polygons) {
  DROPD_ASSERT(!finalized_, "scene is finalised");
  if (polygons.empty()) return;
  StaticObject object;
  object.first = static_polygons_.size();
  object.count = polygons.size();
  Vec3d lo = polygons.front().vertices[0];
  Vec3d hi = lo;
  for (const SurfacePolygon& p : polygons) {
    DROPD_ASSERT(p.material >= 0 && static_cast<std::size_t>(p.material) < images_.size(),
                 "polygon material must be a registered texture");
    for (int i = 0; i < p.num_vertices; ++i) {
      lo = lo.cwiseMin(p.vertices[i]);
      hi = hi.cwiseMax(p.vertices[i]);
    }
  }
  object.centre = 0.5 * (lo + hi);
  for (const SurfacePolygon& p : polygons) {
    for (int i = 0; i < p.num_vertices; ++i) {
      object.radius = std::max(object.radius, (p.vertices[i] - object.centre).norm());
    }
  }
  static_polygons_.insert(static_polygons_.end(), polygons.begin(), polygons.end());
  objects_.push_back(object);
}

void Scene::AddPerson(WalkingPerson person) {
  DROPD_ASSERT(!finalized_, "scene is finalised");
  people_.push_back(std::move(person));
}

void Scene::AddMovingObject(MovingObject object) {
  DROPD_ASSERT(!finalized_, "scene is finalised");
  for (const SurfacePolygon& p : object.body_polygons()) {
    DROPD_ASSERT(p.material >= 0 && static_cast<std::size_t>(p.material) < images_.size(),
                 "polygon material must be a registered texture");
  }
  movers_.push_back(std::move(object));
}

void Scene::AddInstance(const SceneInstance& info) {
  if (info.id == 0) throw ConfigError("sim.instances", "instance id 0 is reserved for background");
  for (const SceneInstance& existing : instances_) {
    if (existing.id == info.id) {
      throw ConfigError("sim.instances", "duplicate instance id " + std::to_string(info.id));
    }
  }
  instances_.push_back(info);
}

void Scene::SetInstanceClass(std::uint16_t id, int coco_class) {
  for (SceneInstance& instance : instances_) {
    if (instance.id == id) {
      instance.coco_class = coco_class;
      return;
    }
  }
  throw ConfigError("sim.instances", "no instance " + std::to_string(id));
}

void Scene::Finalize() {
  DROPD_ASSERT(!finalized_, "scene is finalised twice");
  // A texture can hold baked light only if exactly one static polygon and no person uses it.
  std::vector<int> uses(images_.size(), 0);
  std::vector<const SurfacePolygon*> user(images_.size(), nullptr);
  for (const SurfacePolygon& p : static_polygons_) {
    ++uses[p.material];
    user[p.material] = &p;
  }
  for (const WalkingPerson& person : people_) {
    for (int material : person.materials().limb) uses[material] += 2;
  }
  // A mover's faces change their orientation to the lights: never bake them.
  for (const MovingObject& mover : movers_) {
    for (const SurfacePolygon& p : mover.body_polygons()) uses[p.material] += 2;
  }
  prelit_.assign(images_.size(), false);
  textures_.reserve(images_.size());
  for (std::size_t m = 0; m < images_.size(); ++m) {
    if (uses[m] == 1) {
      textures_.emplace_back(BakeLighting(images_[m], *user[m], lighting_));
      prelit_[m] = true;
    } else {
      textures_.emplace_back(images_[m]);
    }
  }
  images_.clear();
  images_.shrink_to_fit();
  finalized_ = true;
}

void Scene::AppendDynamicPolygons(double t, std::vector<SurfacePolygon>* out) const {
  for (const WalkingPerson& person : people_) person.AppendPolygons(t, out);
  for (const MovingObject& mover : movers_) mover.AppendPolygons(t, out);
}

}  // namespace dropd::sim

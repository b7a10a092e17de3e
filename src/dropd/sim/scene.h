#pragma once

// Everything the renderer draws: textures, static objects (groups of polygons with a bounding
// sphere for frustum culling), people that move with time, the instance table and the lighting.
// A Scene is assembled (AddTexture, AddObject, AddPerson, ...) and then finalised once: Finalize()
// bakes the static lighting into every texture that a single static polygon uses and builds the mip
// chains. A finalised scene is immutable and is what the renderer accepts.

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "dropd/core/types.h"
#include "dropd/sim/lighting.h"
#include "dropd/sim/moving_object.h"
#include "dropd/sim/surface_polygon.h"
#include "dropd/sim/texture.h"
#include "dropd/sim/walking_person.h"

namespace dropd::sim {

struct SceneInstance {
  std::uint16_t id = 0;
  int coco_class = 0;  // COCO-80 contiguous id as YOLO reports it (0 = person)
  std::string name;
};

class Scene {
 public:
  struct StaticObject {
    std::size_t first = 0;  // range in static_polygons()
    std::size_t count = 0;
    Vec3d centre = Vec3d::Zero();
    double radius = 0.0;
  };

  // Registers an albedo image (CV_8UC3) and returns its material index. `photo` marks a real
  // photograph, whose pixels the renderer reports in RenderedFrame::photo.
  int AddTexture(const cv::Mat& bgr, bool photo = false);
  // One culling unit; its bounding sphere is computed from the polygons.
  void AddObject(const std::vector<SurfacePolygon>& polygons);
  void AddPerson(WalkingPerson person);
  // A rigid mover (crate, door, chair); its materials are lit per frame, never baked.
  void AddMovingObject(MovingObject object);
  // Throws ConfigError for a duplicate or zero id.
  void AddInstance(const SceneInstance& info);
  // Changes a registered instance's class (a person a segmenter misses); ConfigError if unknown.
  void SetInstanceClass(std::uint16_t id, int coco_class);
  void SetLighting(const Lighting& lighting) { lighting_ = lighting; }
  // Bakes lighting and builds the textures; further Add* calls are programmer errors.
  void Finalize();

  bool finalized() const { return finalized_; }
  const std::vector<Texture>& textures() const { return textures_; }
  // True if the material's texture already contains the lighting (static, used once).
  bool prelit(int material) const { return prelit_[static_cast<std::size_t>(material)]; }
  bool photo(int material) const { return photo_[static_cast<std::size_t>(material)]; }
  const std::vector<SurfacePolygon>& static_polygons() const { return static_polygons_; }
  const std::vector<StaticObject>& objects() const { return objects_; }
  const std::vector<WalkingPerson>& people() const { return people_; }
  const std::vector<MovingObject>& movers() const { return movers_; }
  const std::vector<SceneInstance>& instances() const { return instances_; }
  const Lighting& lighting() const { return lighting_; }

  // Polygons of every person and moving object at time t (seconds since the start of the sequence).
  void AppendDynamicPolygons(double t, std::vector<SurfacePolygon>* out) const;

 private:
  std::vector<cv::Mat> images_;
  std::vector<Texture> textures_;
  std::vector<bool> prelit_;
  std::vector<bool> photo_;
  std::vector<SurfacePolygon> static_polygons_;
  std::vector<StaticObject> objects_;
  std::vector<WalkingPerson> people_;
  std::vector<MovingObject> movers_;
  std::vector<SceneInstance> instances_;
  Lighting lighting_;
  bool finalized_ = false;
};

}  // namespace dropd::sim

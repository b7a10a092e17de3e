#pragma once

// Reads a TUM RGB-D sequence folder (and DropD's synthetic sequences, written in the same layout):
//   rgb.txt          required, "timestamp rgb/<t>.png" per line
//   depth.txt        optional, 16-bit depth PNGs, associated to RGB as TUM's associate.py does
//   groundtruth.txt  optional, exposed through GroundTruthPath()
//   calibration.yaml optional intrinsics (io/calibration_yaml.h); otherwise the TUM preset is
//                    guessed from the folder name (rgbd_dataset_freiburg1_* -> tum_fr1)
//   mask.txt         optional (simulator), 16-bit instance-id PNGs associated to RGB
//   instances.txt    optional (simulator), "instance_id coco_class_id [name]"
// Lists are parsed and associated in the constructor (bad lists throw InputError there); images
// are decoded lazily in Next(), and a frame whose files fail to decode is delivered with
// InputFrame::error set instead of throwing.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dropd/io/sequence_reader.h"

namespace dropd::io {

class TumRgbdReader : public SequenceReader {
 public:
  struct Options {
    double max_difference = 0.02;  // s; RGB<->depth/mask association window (associate.py)
    double offset = 0.0;           // s; added to depth timestamps before association
    double depth_factor = 5000.0;  // raw depth / factor = metres (TUM); calibration.yaml overrides
    bool load_depth = true;        // read depth.txt and decode depth maps when present
    bool require_depth = false;    // deliver only RGB frames with an associated depth map
    bool load_masks = true;        // read mask.txt / instances.txt when present
    // ConfigError naming "dataset.<field>".
    void Check() const;
  };

  // Throws InputError if the folder or rgb.txt is missing or a list is malformed, ConfigError for
  // invalid options or a bad calibration.yaml.
  explicit TumRgbdReader(const std::filesystem::path& dir);
  TumRgbdReader(const std::filesystem::path& dir, const Options& options);

  std::optional<InputFrame> Next() override;
  bool Seek(std::size_t index) override;
  std::optional<std::size_t> NumFrames() const override { return frames_.size(); }
  std::optional<PinholeCamera> Camera() const override { return camera_; }
  std::optional<std::filesystem::path> GroundTruthPath() const override { return groundtruth_; }
  bool HasDepth() const override { return has_depth_; }
  bool HasInstanceMasks() const override { return has_masks_; }
  std::optional<double> FrameRate() const override { return frame_rate_; }
  std::string Name() const override { return name_; }

  // Effective depth factor (Options::depth_factor unless calibration.yaml gives one).
  double depth_factor() const { return depth_factor_; }

 private:
  struct Entry {
    Timestamp timestamp = 0.0;
    std::filesystem::path image;
    std::optional<std::filesystem::path> depth;
    Timestamp depth_timestamp = 0.0;
    std::optional<std::filesystem::path> mask;
  };

  void LoadCalibration();
  void LoadFrames();
  void LoadMasks(std::vector<Entry>* entries);

  std::filesystem::path dir_;
  Options options_;
  std::string name_;
  double depth_factor_;
  std::optional<PinholeCamera> camera_;
  std::optional<double> frame_rate_;
  std::optional<std::filesystem::path> groundtruth_;
  std::vector<Entry> frames_;
  std::map<int, int> instance_classes_;
  bool has_depth_ = false;
  bool has_masks_ = false;
  std::size_t cursor_ = 0;
};

}  // namespace dropd::io

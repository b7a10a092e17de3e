#pragma once

// Writes a synthetic sequence in the TUM RGB-D layout, so every reader treats it like real data:
//   rgb/<t>.png (8-bit BGR), depth/<t>.png (16-bit, metres x depth_factor, 0 = invalid),
//   mask/<t>.png (16-bit instance ids, 0 = background), rgb.txt, depth.txt, mask.txt,
//   groundtruth.txt (TUM format, T_world_cam per frame), calibration.yaml, instances.txt.
// RGB, depth and mask of a frame share one timestamp. Files are written atomically (io layer).
// With photo_masks, photo/<t>.png (8-bit, 255 where the pixel sees a photograph) is written too:
// the simulated depth networks read it (SimulatedDepthEstimator), TUM readers ignore it.

#include <filesystem>
#include <vector>

#include "dropd/core/pinhole_camera.h"
#include "dropd/core/rigid3d.h"
#include "dropd/io/timestamped_list.h"
#include "dropd/io/trajectory.h"
#include "dropd/sim/rendered_frame.h"
#include "dropd/sim/scene.h"

namespace dropd::sim {

class SequenceWriter {
 public:
  struct Options {
    double depth_factor = 5000.0;  // raw depth units per metre (TUM)
    bool overwrite = false;        // replace an earlier sequence in the folder
    bool photo_masks = false;      // also write photo/<t>.png (RenderedFrame::photo)
    void Check() const;
  };

  // Creates the folder and its rgb/, depth/, mask/ subfolders. Throws InputError if the folder
  // exists and is not empty (unless overwrite, which removes an earlier sequence's files only).
  SequenceWriter(std::filesystem::path out_dir, const Options& options);

  // The constructor's check alone, without touching the folder: lets a caller fail before it
  // spends time building a scene.
  static void CheckOutputFolder(const std::filesystem::path& out_dir, bool overwrite);

  void WriteFrame(Timestamp timestamp, const RenderedFrame& frame, const Rigid3d& T_world_cam);
  // Writes the lists, groundtruth.txt, calibration.yaml and instances.txt.
  void Finish(const PinholeCamera& camera, double fps, const std::vector<SceneInstance>& instances);

  const std::filesystem::path& dir() const { return dir_; }
  std::size_t num_frames() const { return rgb_.size(); }

 private:
  void PrepareFolder();

  std::filesystem::path dir_;
  Options options_;
  std::vector<io::TimestampedEntry> rgb_;
  std::vector<io::TimestampedEntry> depth_;
  std::vector<io::TimestampedEntry> mask_;
  io::Trajectory groundtruth_;
};

}  // namespace dropd::sim

#pragma once

// A plain folder of images (png, jpg, jpeg, bmp; case-insensitive), e.g. frames exported from a
// phone or the rgb/ folder of a dataset. When every file stem is a number (1305031102.175304.png)
// the stems are the timestamps and frames are sorted by them; otherwise files are sorted by name in
// natural order (img2 before img10) and frame i gets timestamp i / fps. A calibration.yaml in the
// folder provides Camera().

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dropd/io/sequence_reader.h"

namespace dropd::io {

class ImageFolderReader : public SequenceReader {
 public:
  struct Options {
    double fps = 30.0;   // Hz; timestamps = index / fps when file names are not numbers
    void Check() const;  // ConfigError "dataset.fps"
  };

  // InputError if the folder does not exist, holds no images, or numeric stems repeat.
  explicit ImageFolderReader(const std::filesystem::path& dir);
  ImageFolderReader(const std::filesystem::path& dir, const Options& options);

  std::optional<InputFrame> Next() override;
  bool Seek(std::size_t index) override;
  std::optional<std::size_t> NumFrames() const override { return files_.size(); }
  std::optional<PinholeCamera> Camera() const override { return camera_; }
  std::optional<double> FrameRate() const override { return frame_rate_; }
  std::string Name() const override { return name_; }

  // True when the timestamps come from the file names.
  bool timestamps_from_names() const { return timestamps_from_names_; }

 private:
  std::filesystem::path dir_;
  Options options_;
  std::string name_;
  std::vector<std::filesystem::path> files_;
  std::vector<Timestamp> timestamps_;
  std::optional<PinholeCamera> camera_;
  std::optional<double> frame_rate_;
  bool timestamps_from_names_ = false;
  std::size_t cursor_ = 0;
};

// Natural order: digit runs compare as numbers ("frame2" < "frame10"), the rest byte-wise.
bool NaturalLess(const std::string& a, const std::string& b);

// True for the extensions ImageFolderReader reads.
bool IsImageFile(const std::filesystem::path& path);

}  // namespace dropd::io

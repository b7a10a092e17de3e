#pragma once

// The one interface every input source implements: TUM RGB-D folders, plain image folders, video
// files and cameras, and DropD's own synthetic sequences (which are written in the TUM layout).
// Readers deliver frames in time order. A frame that fails to decode is still delivered, with
// InputFrame::error set, so the pipeline can count it as lost and carry on.

#include <filesystem>
#include <optional>
#include <string>

#include "dropd/core/pinhole_camera.h"
#include "dropd/io/input_frame.h"

namespace dropd::io {

class SequenceReader {
 public:
  virtual ~SequenceReader() = default;

  // Next frame, or nullopt at the end of the sequence.
  virtual std::optional<InputFrame> Next() = 0;
  // Restart so that the next call to Next() returns frame `index`. Returns false if the source
  // cannot seek (live camera) or the index is out of range.
  virtual bool Seek(std::size_t index) = 0;

  // Number of frames if known in advance (not for cameras).
  virtual std::optional<std::size_t> NumFrames() const = 0;
  // Calibration known from the source itself (intrinsics file, dataset preset), if any.
  virtual std::optional<PinholeCamera> Camera() const { return std::nullopt; }
  // Ground-truth trajectory file (TUM format) if the source has one.
  virtual std::optional<std::filesystem::path> GroundTruthPath() const { return std::nullopt; }
  virtual bool HasDepth() const { return false; }
  virtual bool HasInstanceMasks() const { return false; }
  // Nominal frame rate in Hz if known.
  virtual std::optional<double> FrameRate() const { return std::nullopt; }
  virtual std::string Name() const = 0;
};

}  // namespace dropd::io

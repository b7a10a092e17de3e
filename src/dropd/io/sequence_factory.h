#pragma once

// Opens whatever a user names as input: a TUM RGB-D folder (has rgb.txt; also DropD's synthetic
// sequences), a folder of images, a video file, or a camera index such as "0". The options of
// every reader travel together, so the config holds one 'dataset' block (docs/configuration.md).

#include <memory>
#include <string>

#include "dropd/core/yaml_reader.h"
#include "dropd/io/image_folder_reader.h"
#include "dropd/io/sequence_reader.h"
#include "dropd/io/tum_rgbd_reader.h"
#include "dropd/io/video_reader.h"

namespace dropd::io {

struct SequenceOptions {
  TumRgbdReader::Options tum;
  ImageFolderReader::Options image_folder;
  VideoReader::Options video;
  void Check() const;
};

// Throws InputError naming `source` when it is none of the four kinds, and whatever the chosen
// reader throws for a malformed source.
std::unique_ptr<SequenceReader> OpenSequence(const std::string& source,
                                             const SequenceOptions& options = {});

// Fills SequenceOptions from the keys under `prefix` (default "dataset"): max_difference, offset,
// depth_factor, load_depth, require_depth, load_masks, fps, container_timestamps. Absent keys
// keep their defaults; ConfigError for wrong types and invalid values.
SequenceOptions ReadSequenceOptions(const YamlReader& yaml, const std::string& prefix = "dataset");

}  // namespace dropd::io

#pragma once

// Assembles a runnable DropD pipeline from a RunConfig: the input sequence and its camera, plus
// the perception modules, front end and SLAM back end of a TrackingPipeline (system layer), which
// dropd::System builds the same way for library users.

#include <memory>
#include <string>

#include "dropd/io/sequence_reader.h"
#include "dropd/system/run_config.h"
#include "dropd/system/tracking_pipeline.h"

namespace dropd::app {

class Pipeline {
 public:
  // Throws ConfigError / InputError / ModelError with a message naming what is wrong.
  explicit Pipeline(const RunConfig& config);

  io::SequenceReader& reader() { return *reader_; }
  const PinholeCamera& camera() const { return tracking_->camera(); }
  frontend::Frontend& frontend() { return tracking_->frontend(); }
  slam::SlamSystem& slam() { return tracking_->slam(); }
  const std::string& depth_name() const { return tracking_->depth_name(); }
  bool depth_is_sensor() const { return tracking_->depth_is_sensor(); }
  const std::string& segmenter_name() const { return tracking_->segmenter_name(); }

 private:
  std::unique_ptr<io::SequenceReader> reader_;
  std::unique_ptr<TrackingPipeline> tracking_;
};

}  // namespace dropd::app

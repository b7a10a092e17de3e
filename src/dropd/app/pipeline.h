#pragma once

// Assembles a runnable DropD pipeline from a RunConfig: the input sequence, its camera, the three
// perception modules (networks, sensor depth, or the simulator's depth model and ground-truth
// masks), the front end and the SLAM back end. The one place where the layers are wired together.

#include <memory>
#include <string>

#include "dropd/app/run_config.h"
#include "dropd/frontend/frontend.h"
#include "dropd/io/sequence_reader.h"
#include "dropd/slam/slam_system.h"

namespace dropd::app {

class Pipeline {
 public:
  // Throws ConfigError / InputError / ModelError with a message naming what is wrong.
  explicit Pipeline(const RunConfig& config);

  io::SequenceReader& reader() { return *reader_; }
  const PinholeCamera& camera() const { return camera_; }
  frontend::Frontend& frontend() { return *frontend_; }
  slam::SlamSystem& slam() { return *slam_; }
  const std::string& depth_name() const { return depth_name_; }
  bool depth_is_sensor() const { return depth_is_sensor_; }
  const std::string& segmenter_name() const { return segmenter_name_; }

 private:
  std::unique_ptr<io::SequenceReader> reader_;
  PinholeCamera camera_;
  std::unique_ptr<frontend::Frontend> frontend_;
  std::unique_ptr<slam::SlamSystem> slam_;
  std::string depth_name_;
  std::string segmenter_name_;
  bool depth_is_sensor_ = false;
};

}  // namespace dropd::app

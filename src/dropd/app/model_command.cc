// `dropd model resize-yolo`: writes a copy of DropD's YOLOv8/11-seg ONNX for another fixed input
// size (perception/yolo_resizer.h), the C++ replacement for scripts/resize_yolo_onnx.py. A run does
// not need it (segmentation.input_width/height rewrite the model in memory); it is for other tools,
// or to look at the rewritten graph. The summary goes to stdout.

#include <spdlog/spdlog.h>

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>

#include "dropd/app/commands.h"
#include "dropd/core/errors.h"
#include "dropd/core/resource_paths.h"
#include "dropd/core/stopwatch.h"
#include "dropd/io/atomic_file_writer.h"
#include "dropd/perception/yolo_resizer.h"

namespace dropd::app {
namespace {

struct ResizeYoloArgs {
  std::string input;  // empty: the shipped model under DROPD_MODELS
  std::string output;
  int size = 0;  // square shortcut for --width/--height
  perception::YoloResizeOptions resize;
};

std::filesystem::path InputModel(const std::string& input) {
  if (!input.empty()) return input;
  const auto shipped = FindModel(kYoloSegModel);
  if (!shipped) {
    throw ConfigError("--input",
                      std::string("no model given and DROPD_MODELS has no ") + kYoloSegModel);
  }
  return *shipped;
}

// The shared models folder is read-only for everyone; never write next to (or over) the source.
void CheckOutput(const std::filesystem::path& output, const std::filesystem::path& input) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path out_dir = fs::weakly_canonical(fs::absolute(output).parent_path(), ec);
  const fs::path in_dir = fs::weakly_canonical(fs::absolute(input).parent_path(), ec);
  if (out_dir == in_dir) {
    throw ConfigError("--output", "refusing to write " + output.string() +
                                      " next to the source model (models are shared, read-only)");
  }
}

int RunResizeYolo(ResizeYoloArgs args) {
  if (args.size > 0) args.resize.width = args.resize.height = args.size;
  args.resize.Check("--width", "--height");
  if (args.output.empty()) throw ConfigError("--output", "name the file to write");
  const std::filesystem::path input = InputModel(args.input);
  CheckOutput(args.output, input);
  const Stopwatch timer;
  const perception::YoloResizeResult result =
      perception::YoloResizer(args.resize).ResizeFile(input.string());
  const double rewrite_ms = timer.ElapsedMs();
  io::WriteFileAtomically(args.output, result.model, /*binary=*/true);
  std::cout << "input:   " << input.string() << "\n"
            << "output:  " << args.output << " (" << result.model.size() << " bytes)\n"
            << "resize:  " << result.Summary() << "\n"
            << std::fixed << std::setprecision(1) << "time:    " << rewrite_ms
            << " ms (read and rewrite)" << std::endl;
  return 0;
}

}  // namespace

void AddModelCommand(CLI::App& app, CommandRunner* runner) {
  auto* model = app.add_subcommand("model", "Model file tools");
  model->require_subcommand(1);
  auto args = std::make_shared<ResizeYoloArgs>();
  auto* resize = model->add_subcommand(
      "resize-yolo",
      "Write a copy of DropD's YOLO-seg ONNX for another input size (a run does this in memory "
      "when segmentation.input_width/height differ from the file's)");
  resize->add_option("--input", args->input, "Source ONNX (default: the shipped yolov8n-seg)");
  resize->add_option("--width", args->resize.width, "Network input width, a multiple of 32")
      ->capture_default_str();
  resize->add_option("--height", args->resize.height, "Network input height, a multiple of 32")
      ->capture_default_str();
  resize->add_option("--size", args->size, "Square size: sets --width and --height");
  resize->add_option("--output", args->output, "File to write")->required();
  resize->callback([args, runner] { *runner = [args] { return RunResizeYolo(*args); }; });
}

}  // namespace dropd::app

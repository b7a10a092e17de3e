// `dropd eval`: ATE and RPE of an estimated trajectory against ground truth, the numbers that
// evaluate_ate.py / evo report (docs/evaluation.md). Results go to stdout (a table, or one JSON
// object with --json); logs go to stderr. Bad input throws dropd::Error, which main() maps to
// exit code 2, and the plot is written last and atomically, so a failed run leaves no file.

#include <spdlog/spdlog.h>

#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "dropd/app/commands.h"
#include "dropd/core/errors.h"
#include "dropd/eval/ate.h"
#include "dropd/eval/rpe.h"
#include "dropd/eval/svg_plot.h"
#include "dropd/io/kitti_trajectory_io.h"
#include "dropd/io/tum_trajectory_io.h"

namespace dropd::app {
namespace {

struct EvalArgs {
  std::string gt;
  std::string est;
  std::string align = "se3";
  double max_diff = 0.02;  // evaluate_ate.py's default
  double offset = 0.0;
  std::string format = "tum";
  std::string gt_times;
  std::string est_times;
  bool json = false;
  std::string plot;
};

struct EvalReport {
  eval::AteResult ate;
  eval::RpeResult rpe_frame;
  eval::RpeResult rpe_second;
};

io::Trajectory ReadTrajectory(const std::string& path, const std::string& format,
                              const std::string& times) {
  io::Trajectory trajectory;
  if (format == "kitti") {
    trajectory = io::ReadKittiTrajectory(
        path, times.empty() ? std::nullopt : std::optional<std::filesystem::path>(times));
  } else {
    if (!times.empty())
      throw ConfigError("--gt-times/--est-times", "only used with --format kitti");
    trajectory = io::ReadTumTrajectory(path);
  }
  spdlog::info("read {} poses from {}", trajectory.size(), path);
  return trajectory;
}

EvalReport Evaluate(const EvalArgs& args, const io::Trajectory& gt, const io::Trajectory& est) {
  eval::AteOptions options;
  options.align = eval::ParseAlignment(args.align, "--align");
  options.max_difference = args.max_diff;
  options.offset = args.offset;
  EvalReport report;
  try {
    report.ate = eval::ComputeAte(gt, est, options);
  } catch (const InputError& e) {
    if (!e.file().empty()) throw;
    // The evaluator does not know the file names; the user needs them.
    throw InputError(args.est, std::string(e.what()) + " (ground truth '" + args.gt + "')");
  }
  // RPE on the aligned estimate: rotation and translation of the alignment cancel in relative
  // poses, its scale (Sim3) makes the estimate's steps metric, as evo_rpe -as does.
  eval::RpeOptions per_frame;
  report.rpe_frame = eval::ComputeRpe(report.ate.matched.gt, report.ate.est_aligned, per_frame);
  eval::RpeOptions per_second;
  per_second.unit = eval::RpeOptions::kSeconds;
  report.rpe_second = eval::ComputeRpe(report.ate.matched.gt, report.ate.est_aligned, per_second);
  if (report.rpe_second.pairs == 0) {
    spdlog::warn("matched trajectory spans less than 1 s: no RPE per second");
  }
  return report;
}

nlohmann::json ToJson(const EvalArgs& args, const EvalReport& r, std::size_t gt_poses,
                      std::size_t est_poses) {
  const auto& a = r.ate;
  const Quatd& q = a.alignment.rotation();
  const Vec3d& t = a.alignment.translation();
  nlohmann::json j = {{"gt", args.gt},
                      {"est", args.est},
                      {"format", args.format},
                      {"align", args.align},
                      {"max_diff", args.max_diff},
                      {"offset", args.offset},
                      {"gt_poses", gt_poses},
                      {"est_poses", est_poses},
                      {"pairs", a.pairs},
                      {"scale", a.scale},
                      {"ate_rmse", a.rmse},
                      {"ate_mean", a.mean},
                      {"ate_median", a.median},
                      {"ate_std", a.std},
                      {"ate_min", a.min},
                      {"ate_max", a.max},
                      {"rpe_pairs", r.rpe_frame.pairs},
                      {"rpe_trans_rmse", r.rpe_frame.translation.rmse},
                      {"rpe_trans_mean", r.rpe_frame.translation.mean},
                      {"rpe_trans_median", r.rpe_frame.translation.median},
                      {"rpe_trans_max", r.rpe_frame.translation.max},
                      {"rpe_rot_rmse_deg", r.rpe_frame.rotation_deg.rmse},
                      {"rpe_rot_mean_deg", r.rpe_frame.rotation_deg.mean},
                      {"rpe_rot_median_deg", r.rpe_frame.rotation_deg.median},
                      {"rpe_rot_max_deg", r.rpe_frame.rotation_deg.max},
                      {"rpe_pairs_per_second", r.rpe_second.pairs},
                      {"rpe_trans_rmse_per_second", r.rpe_second.translation.rmse},
                      {"rpe_trans_mean_per_second", r.rpe_second.translation.mean},
                      {"rpe_trans_median_per_second", r.rpe_second.translation.median},
                      {"rpe_trans_max_per_second", r.rpe_second.translation.max},
                      {"rpe_rot_rmse_deg_per_second", r.rpe_second.rotation_deg.rmse},
                      {"rpe_rot_mean_deg_per_second", r.rpe_second.rotation_deg.mean},
                      {"rpe_rot_median_deg_per_second", r.rpe_second.rotation_deg.median},
                      {"rpe_rot_max_deg_per_second", r.rpe_second.rotation_deg.max},
                      {"alignment",
                       {{"scale", a.alignment.scale()},
                        {"rotation_xyzw", {q.x(), q.y(), q.z(), q.w()}},
                        {"translation", {t.x(), t.y(), t.z()}}}}};
  return j;
}

std::string ToTable(const EvalArgs& args, const EvalReport& r, std::size_t est_poses) {
  std::ostringstream out;
  const auto row = [&](const std::string& name, double value, const char* unit) {
    out << std::left << std::setw(30) << name << std::right << std::setw(14) << std::fixed
        << std::setprecision(6) << value << " " << unit << "\n";
  };
  out << "estimate:   " << args.est << "\nground truth: " << args.gt << "\n"
      << "pairs:      " << r.ate.pairs << " of " << est_poses << " estimated poses matched\n"
      << "alignment:  " << args.align << " (scale " << std::fixed << std::setprecision(6)
      << r.ate.scale << ")\n";
  row("ATE rmse", r.ate.rmse, "m");
  row("ATE mean", r.ate.mean, "m");
  row("ATE median", r.ate.median, "m");
  row("ATE std", r.ate.std, "m");
  row("ATE min", r.ate.min, "m");
  row("ATE max", r.ate.max, "m");
  row("RPE 1 frame trans rmse", r.rpe_frame.translation.rmse, "m");
  row("RPE 1 frame rot rmse", r.rpe_frame.rotation_deg.rmse, "deg");
  row("RPE 1 s trans rmse", r.rpe_second.translation.rmse, "m");
  row("RPE 1 s rot rmse", r.rpe_second.rotation_deg.rmse, "deg");
  return out.str();
}

void WritePlot(const EvalArgs& args, const EvalReport& r) {
  std::vector<eval::TimedValue> errors;
  for (std::size_t i = 0; i < r.ate.errors.size(); ++i) {
    errors.push_back({r.ate.timestamps[i], r.ate.errors[i]});
  }
  eval::SvgPlotOptions options;
  std::ostringstream title;
  title << std::filesystem::path(args.est).filename().string() << ": ATE rmse " << std::fixed
        << std::setprecision(4) << r.ate.rmse << " m (" << args.align << ", " << r.ate.pairs
        << " pairs)";
  options.title = title.str();
  eval::WriteTrajectorySvg(args.plot, r.ate.matched.gt, r.ate.est_aligned, errors, options);
  spdlog::info("wrote plot {}", args.plot);
}

int RunEval(const EvalArgs& args) {
  const io::Trajectory gt = ReadTrajectory(args.gt, args.format, args.gt_times);
  const io::Trajectory est = ReadTrajectory(args.est, args.format, args.est_times);
  const EvalReport report = Evaluate(args, gt, est);
  if (!args.plot.empty()) WritePlot(args, report);
  if (args.json) {
    std::cout << ToJson(args, report, gt.size(), est.size()).dump(2) << std::endl;
  } else {
    std::cout << ToTable(args, report, est.size()) << std::flush;
  }
  return 0;
}

}  // namespace

void AddEvalCommand(CLI::App& app, CommandRunner* runner) {
  auto args = std::make_shared<EvalArgs>();
  auto* cmd = app.add_subcommand("eval",
                                 "Evaluate an estimated trajectory against ground truth "
                                 "(ATE and RPE, as evaluate_ate.py / evo)");
  cmd->add_option("--gt", args->gt, "Ground-truth trajectory file")->required();
  cmd->add_option("--est", args->est, "Estimated trajectory file")->required();
  cmd->add_option("--align", args->align, "Alignment of the estimate onto the ground truth")
      ->check(CLI::IsMember({"se3", "sim3", "none"}))
      ->capture_default_str();
  cmd->add_option("--max-diff", args->max_diff, "Max. timestamp difference for a pair [s]")
      ->capture_default_str();
  cmd->add_option("--offset", args->offset, "Time offset added to the estimate [s]")
      ->capture_default_str();
  cmd->add_option("--format", args->format, "Trajectory file format")
      ->check(CLI::IsMember({"tum", "kitti"}))
      ->capture_default_str();
  cmd->add_option("--gt-times", args->gt_times, "KITTI times file of the ground truth");
  cmd->add_option("--est-times", args->est_times, "KITTI times file of the estimate");
  cmd->add_flag("--json", args->json, "Print one JSON object instead of a table");
  cmd->add_option("--plot", args->plot, "Write an SVG plot (top view + error over time)");
  cmd->callback([runner, args] { *runner = [args] { return RunEval(*args); }; });
}

}  // namespace dropd::app

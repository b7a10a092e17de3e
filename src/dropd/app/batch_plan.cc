#include "dropd/app/batch_plan.h"

#include <yaml-cpp/yaml.h>

#include <regex>
#include <set>

#include "dropd/core/errors.h"
#include "dropd/core/regular_file.h"

namespace dropd::app {
namespace {

namespace fs = std::filesystem;

constexpr const char* kRepeatPrefix = "/run";

std::string Where(const fs::path& file, const YAML::Node& node) {
  return " at " + file.filename().string() + ":" + std::to_string(node.Mark().line + 1);
}

std::string Scalar(const fs::path& file, const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) throw ConfigError(key, "expected a single value" + Where(file, node));
  return node.as<std::string>();
}

fs::path ResolvePath(const fs::path& file, const std::string& value) {
  const fs::path p(value);
  return p.is_absolute() || value.empty() ? p : file.parent_path() / p;
}

// `flags: {depth: sensor, sequential: true}` -> {depth: sensor, sequential: true}; a run's flags
// replace the defaults' (a flag given twice is an error for `dropd run`).
void ReadFlags(const fs::path& file, const YAML::Node& flags, const std::string& key,
               std::map<std::string, std::string>* merged) {
  if (!flags) return;
  if (!flags.IsMap())
    throw ConfigError(key, "expected a map of dropd run flags" + Where(file, flags));
  for (const auto& kv : flags) {
    const std::string name = kv.first.as<std::string>();
    if (name == "out" || name == "dataset" || name == "config") {
      throw ConfigError(key + "." + name,
                        "set by the plan itself, not a flag" + Where(file, kv.first));
    }
    (*merged)[name] = Scalar(file, kv.second, key + "." + name);
  }
}

void AppendFlags(const std::map<std::string, std::string>& flags, std::vector<std::string>* args) {
  for (const auto& [name, value] : flags) {
    if (value == "true") {
      args->push_back("--" + name);
    } else if (value != "false") {
      args->insert(args->end(), {"--" + name, value});
    }
  }
}

void ReadOverrides(const fs::path& file, const YAML::Node& set, const std::string& key,
                   std::map<std::string, std::string>* overrides) {
  if (!set) return;
  if (!set.IsMap()) throw ConfigError(key, "expected a map of config keys" + Where(file, set));
  for (const auto& kv : set) {
    const std::string name = kv.first.as<std::string>();
    (*overrides)[name] = Scalar(file, kv.second, key + "." + name);
  }
}

int ReadRepeat(const fs::path& file, const YAML::Node& node, const std::string& key, int fallback) {
  if (!node) return fallback;
  int repeat = 0;
  try {
    repeat = node.as<int>();
  } catch (const YAML::Exception&) {
    throw ConfigError(key, "expected an integer" + Where(file, node));
  }
  if (repeat < 1) throw ConfigError(key, "must be >= 1" + Where(file, node));
  return repeat;
}

void CheckName(const fs::path& file, const YAML::Node& node, const std::string& name) {
  static const std::regex safe("^[A-Za-z0-9_.+-]+(/[A-Za-z0-9_.+-]+)*$");
  if (!std::regex_match(name, safe) || name.find("..") != std::string::npos) {
    throw ConfigError("runs.name",
                      "'" + name + "' is not a relative folder name" + Where(file, node));
  }
}

}  // namespace

std::string JobGroup(const std::string& job_name) {
  static const std::regex suffix("/run[0-9]+$");
  return std::regex_replace(job_name, suffix, "");
}

std::vector<BatchJob> ExpandRepeats(const BatchJob& job, int repeat, const fs::path& out_root) {
  std::vector<BatchJob> jobs;
  for (int k = 1; k <= repeat; ++k) {
    BatchJob copy = job;
    copy.name = repeat == 1 ? job.name : job.name + kRepeatPrefix + std::to_string(k);
    copy.out_dir = out_root / copy.name;
    jobs.push_back(std::move(copy));
  }
  return jobs;
}

std::vector<BatchJob> ReadBatchPlan(const fs::path& plan_file, const fs::path& out_root) {
  YAML::Node root;
  try {
    root = YAML::Load(ReadRegularFile(plan_file, kMaxConfigFileBytes));
  } catch (const YAML::Exception& e) {
    throw InputError(plan_file.string(), std::string("cannot read plan: ") + e.what());
  }
  if (!root.IsMap() || !root["runs"] || !root["runs"].IsSequence() || root["runs"].size() == 0) {
    throw ConfigError("runs", "a plan needs a non-empty list 'runs' in " + plan_file.string());
  }
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key != "runs" && key != "defaults")
      throw ConfigError(key, "unknown plan key" + Where(plan_file, kv.first));
  }
  const YAML::Node defaults = root["defaults"] ? root["defaults"] : YAML::Node(YAML::NodeType::Map);
  const int default_repeat = ReadRepeat(plan_file, defaults["repeat"], "defaults.repeat", 1);
  std::vector<BatchJob> jobs;
  std::set<std::string> names;
  int index = 0;
  for (const YAML::Node& run : root["runs"]) {
    ++index;
    const std::string key = "runs[" + std::to_string(index) + "]";
    if (!run.IsMap()) throw ConfigError(key, "expected a map" + Where(plan_file, run));
    for (const auto& kv : run) {
      static const std::set<std::string> known = {"name",  "dataset", "config",
                                                  "flags", "set",     "repeat"};
      if (!known.count(kv.first.as<std::string>())) {
        throw ConfigError(key + "." + kv.first.as<std::string>(),
                          "unknown key" + Where(plan_file, kv.first));
      }
    }
    if (!run["dataset"]) throw ConfigError(key + ".dataset", "required" + Where(plan_file, run));
    BatchJob job;
    job.name =
        run["name"] ? Scalar(plan_file, run["name"], key + ".name") : "run" + std::to_string(index);
    CheckName(plan_file, run, job.name);
    if (!names.insert(job.name).second)
      throw ConfigError(key + ".name", "duplicate name '" + job.name + "'");
    job.run_args = {
        "--dataset",
        ResolvePath(plan_file, Scalar(plan_file, run["dataset"], key + ".dataset")).string()};
    std::map<std::string, std::string> flags;
    ReadFlags(plan_file, defaults["flags"], "defaults.flags", &flags);
    ReadFlags(plan_file, run["flags"], key + ".flags", &flags);
    AppendFlags(flags, &job.run_args);
    const YAML::Node config = run["config"] ? run["config"] : defaults["config"];
    if (config)
      job.base_config = ResolvePath(plan_file, Scalar(plan_file, config, key + ".config"));
    ReadOverrides(plan_file, defaults["set"], "defaults.set", &job.overrides);
    ReadOverrides(plan_file, run["set"], key + ".set", &job.overrides);
    const int repeat = ReadRepeat(plan_file, run["repeat"], key + ".repeat", default_repeat);
    for (BatchJob& j : ExpandRepeats(job, repeat, out_root)) jobs.push_back(std::move(j));
  }
  return jobs;
}

}  // namespace dropd::app

// Fuzz target: the `dropd run` configuration file (LoadRunConfig, the one place configs are
// parsed: YamlReader plus every component's Options::Check). An accepted config must also turn
// into the JSON that metrics.json and the report store, and that JSON must serialise.

#include "dropd/system/run_config.h"
#include "fuzz/support/fuzz_harness.h"
#include "fuzz/support/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const dropd::fuzz::FuzzInputFile input("run.yaml");
  dropd::fuzz::RunParser([&] {
    const dropd::RunConfig config =
        dropd::LoadRunConfig(input.Write(dropd::fuzz::AsText(data, size)).string());
    const nlohmann::json json = dropd::RunConfigToJson(config);
    dropd::fuzz::FuzzRequire(json.is_object(), "config JSON is not an object");
    // metrics.json is written with dump(), which throws on strings that are not UTF-8.
    dropd::fuzz::FuzzRequire(!json.dump().empty(), "config JSON dumps to nothing");
  });
  return 0;
}

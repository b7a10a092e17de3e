// End to end through `dropd run` (issue 14): the first 60 frames of unlisted_movers, where a
// photo-textured cart 1.25 m in front of the camera holds most keypoints of the first frame and
// slides across the view, with exact depth and rendered masks (the cart has no class). Masks alone
// follow the cart from the first frame on; with the motion check (delayed first map, verified
// voters) the run must stay within a bound that the unchecked run misses, so the test fails when
// the check is switched off or loses the cart.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "app/dropd_cli.h"
#include "common/test_env.h"
#include "sim/photo_test_env.h"

namespace dropd {
namespace {

namespace fs = std::filesystem;
using dropd::testing::Quote;
using dropd::testing::ReadAll;

constexpr int kFrames = 60;

double RunSe3Ate(const fs::path& sequence, bool check, const fs::path& dir) {
  const fs::path out = dir / (check ? "run_on" : "run_off");
  const fs::path config = dir / (check ? "on.yaml" : "off.yaml");
  dropd::testing::WriteFile(config, std::string("slam: {motion_check: {enabled: ") +
                                        (check ? "true" : "false") + "}}\n");
  const auto r = dropd::testing::RunDropd(
      "run --dataset " + Quote(sequence.string()) +
          " --depth sensor --keypoints orb --masks gt --sequential --config " +
          Quote(config.string()) + " --out " + Quote(out.string()),
      dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto metrics = nlohmann::json::parse(ReadAll(out / "metrics.json"));
  return metrics["ate_se3"]["rmse"].get<double>();
}

TEST(MotionCheckRunTest, UnlistedCartDoesNotCarryTheCameraAwayWithTheCheck) {
  DROPD_REQUIRE_PHOTOS();
  const fs::path dir = dropd::testing::ScratchDir();
  const fs::path sequence = dir / "movers";
  const auto sim = dropd::testing::RunDropd("sim --scenario unlisted_movers --frames " +
                                                std::to_string(kFrames) + " --out " +
                                                Quote(sequence.string()),
                                            dir);
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const double on = RunSe3Ate(sequence, true, dir);
  const double off = RunSe3Ate(sequence, false, dir);
  std::printf("unlisted_movers %d frames: check on %.1f mm, off %.1f mm\n", kFrames, 1000 * on,
              1000 * off);
  // Measured (sequential, 640x480, 2026-12-18): on 18.8 mm, off 672.5 mm. The bound sits 3x
  // above the checked run; the reference scene without movers gives about 1 mm.
  constexpr double kBound = 0.06;
  EXPECT_LT(on, kBound);
  EXPECT_GT(off, kBound) << "the cart no longer hurts an unchecked run: the test lost its point";
}

}  // namespace
}  // namespace dropd

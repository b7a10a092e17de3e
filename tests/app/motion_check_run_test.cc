// End to end through `dropd run` (issue 14): the first 60 frames of unlisted_movers, where a
// photo-textured cart 1.25 m in front of the camera holds most keypoints of the first frame and
// slides across the view, with exact depth and rendered masks (the cart has no class). Masks alone
// follow the cart from the first frame on; with the motion check (delayed first map, verified
// voters, the movers' region carried and grown) the run must stay within a bound that the
// unchecked run misses, so the test fails when the check is switched off or loses the cart.

#include <utility>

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

// Simulates `frames` frames of unlisted_movers and runs them with the check on and off.
std::pair<double, double> RunOnAndOff(int frames) {
  const fs::path dir = dropd::testing::ScratchDir();
  const fs::path sequence = dir / "movers";
  const auto sim = dropd::testing::RunDropd("sim --scenario unlisted_movers --frames " +
                                                std::to_string(frames) + " --out " +
                                                Quote(sequence.string()),
                                            dir);
  EXPECT_EQ(sim.exit_code, 0) << sim.err;
  const double on = RunSe3Ate(sequence, true, dir);
  const double off = RunSe3Ate(sequence, false, dir);
  std::printf("unlisted_movers %d frames: check on %.1f mm, off %.1f mm\n", frames, 1000 * on,
              1000 * off);
  return {on, off};
}

TEST(MotionCheckRunTest, UnlistedCartDoesNotCarryTheCameraAwayWithTheCheck) {
  DROPD_REQUIRE_PHOTOS();
  const auto [on, off] = RunOnAndOff(60);
  // Measured (sequential, 640x480, 2026-12-18, stop 14): on 8.2 mm, off 672.5 mm. The bound sits
  // about 3x above the checked run; the reference scene without movers gives about 1 mm.
  constexpr double kBound = 0.025;
  EXPECT_LT(on, kBound);
  EXPECT_GT(off, kBound) << "the cart no longer hurts an unchecked run: the test lost its point";
}

TEST(MotionCheckRunTest, CheckHoldsWhenTheNearCartComesBackAtSpeed) {
  // Frames 110-140: the near cart re-enters the view at close to its top speed and covers more of
  // the image than the visible static scene; before stop 14 the checked run followed it there
  // (0.2-0.5 m). The first map's movers' region, voter-only vouching and depth-continuous growth
  // keep the cart's keypoints out of the keyframes, so its points cannot outvote the static map.
  DROPD_REQUIRE_PHOTOS();
  const auto [on, off] = RunOnAndOff(150);
  // Measured (sequential, 640x480, 2026-12-18, stop 14): on 6.6 mm, off 680.9 mm; before this
  // stop the checked 300-frame run was 0.45 m off at frame 130. The bound sits 3x above it.
  constexpr double kBound = 0.02;
  EXPECT_LT(on, kBound);
  EXPECT_GT(off, kBound) << "the cart no longer hurts an unchecked run: the test lost its point";
}

}  // namespace
}  // namespace dropd

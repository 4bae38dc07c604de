// The derived figures of stats.json (cycles_x_area, energy_x_delay, rays_per_joule,
// hit_disagree_rate) from the figures they combine, in a run with and without an error report.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "common/cli_util.h"

namespace raycross {
namespace {

using nlohmann::json;
using tb::run_raycross;
using tb::source_path;
using tb::TempDir;

json run_stats(const TempDir& tmp, const std::vector<std::string>& extra) {
  std::vector<std::string> args = {"run", "--config", source_path("configs/default.yaml"), "--out",
                                   (tmp / "out").string()};
  args.insert(args.end(), extra.begin(), extra.end());
  const tb::Outcome o = run_raycross(args, tmp);
  EXPECT_EQ(o.status, 0) << o.err;
  return json::parse(tb::slurp(tmp / "out" / "stats.json"));
}

TEST(DerivedFigures, AreTheProductsAndRatiosTheyName) {
  TempDir tmp;
  // bf16 on the 50-object scene's 16 x 12 view, every ray compared: some hits flip.
  const json s = run_stats(
      tmp, {"--scene", source_path("scenes/mixed50.yaml"), "--scene-set", "camera.width=16",
            "--scene-set", "camera.height=12", "--set", "clock_period_ns=2.5", "--set",
            "arith.format=bf16", "--set", "error.rays=all"});
  const json& built = s["resources"]["built"];
  const double cycles_per_ray = s["cycles"].get<double>() / 192.0;
  const double energy = built["energy_pj"].get<double>() / 192.0;
  EXPECT_DOUBLE_EQ(s["cycles_x_area"].get<double>(),
                   cycles_per_ray * built["area_um2"].get<double>());
  EXPECT_DOUBLE_EQ(s["energy_x_delay"].get<double>(), energy * cycles_per_ray * 2.5);
  EXPECT_DOUBLE_EQ(s["rays_per_joule"].get<double>(), 1e12 / energy);
  // Rays per joule and power: rays per second over watts.
  EXPECT_DOUBLE_EQ(s["rays_per_joule"].get<double>(),
                   s["rays_per_second"].get<double>() / s["power_w"].get<double>());
  const json& flips = s["error"]["total"]["hit_disagree"];
  EXPECT_EQ(s["error"]["total"]["rays"], 192);
  EXPECT_EQ(flips["of"], 192);
  EXPECT_DOUBLE_EQ(s["hit_disagree_rate"].get<double>(), flips["count"].get<double>() / 192.0);
}

TEST(DerivedFigures, NoFlipRateWithoutAnErrorReport) {
  TempDir tmp;
  const json s =
      run_stats(tmp, {"--scene", source_path("scenes/cube.yaml"), "--set", "error.rays=0"});
  ASSERT_TRUE(s.contains("hit_disagree_rate"));
  EXPECT_TRUE(s["hit_disagree_rate"].is_null());
  EXPECT_GT(s["cycles_x_area"].get<double>(), 0.0);
}

}  // namespace
}  // namespace raycross

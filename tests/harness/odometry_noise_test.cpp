// The odometry noise fit against readings drawn from the renderer's odometry model along a
// random path: it gives back the model's noise, and its systematic errors apart.

#include "omnipitch/harness/odometry_noise.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "omnipitch/common/units.hpp"
#include "omnipitch/sim/motion_sensors.hpp"
#include "test_paths.hpp"

using namespace omnipitch;
using Catch::Matchers::Contains;

namespace {

OdometryNoiseFit fitDrawn(const OdometryModel& model) {
  // 1000 frames of an omnidirectional robot whose speed, direction and turn change every
  // frame, independently (seeded): a noise per metre, per radian and per frame are told
  // apart only by frames that move and turn by different amounts.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Pose2> path = {Pose2()};
  for (int i = 0; i < 1000; ++i) {
    const double distance = 0.15 * unit(rng), direction = 2 * M_PI * unit(rng);
    const Pose2 step(distance * std::cos(direction), distance * std::sin(direction),
                     0.4 * (unit(rng) - 0.5));
    path.push_back(path.back() * step);
  }
  const std::vector<Pose2> motions = simulateOdometry(path, {}, model, 5);
  std::vector<std::optional<Pose2>> odometry(motions.begin(), motions.end());
  odometry.front().reset();
  const OdometryNoiseFit f = fitOdometryNoise(path, odometry);
  std::printf(
      "%d frames: %.4f m/m, %.4f rad/rad, %.4f rad/m, floors %.5f m %.5f rad; scale "
      "%.4f / %.4f, drift %.3f deg/m\n",
      f.frames, f.sigma_m_per_m, f.sigma_rad_per_rad, f.sigma_rad_per_m, f.floor_m, f.floor_rad,
      f.scale_x, f.scale_y, f.drift_rad_per_m * kDegPerRad);
  return f;
}

}  // namespace

TEST_CASE("the odometry noise fit gives back the noise the readings were drawn with") {
  OdometryModel model;
  model.translation_sigma_per_m = 0.03;
  model.rotation_sigma_per_rad = 0.03;
  model.rotation_sigma_per_m = 0.01;
  const OdometryNoiseFit f = fitDrawn(model);
  CHECK(f.frames == 1000);
  CHECK(f.sigma_m_per_m == Approx(0.03).epsilon(0.1));
  CHECK(f.sigma_rad_per_rad == Approx(0.03).epsilon(0.2));
  CHECK(f.sigma_rad_per_m == Approx(0.01).epsilon(0.2));
  CHECK(f.floor_m < 0.001);  // the model has none
  CHECK(f.scale_x == Approx(1.0).margin(0.01));
  CHECK(f.scale_y == Approx(1.0).margin(0.01));
  CHECK(std::abs(f.drift_rad_per_m * kDegPerRad) < 0.1);

  // A 10 % scale error and 0.5 degrees per metre of drift: found, taken out, and the same
  // noise left.
  model.scale_error = 0.1;
  model.drift_deg_per_m = 0.5;
  const OdometryNoiseFit biased = fitDrawn(model);
  CHECK(biased.scale_x == Approx(1.1).margin(0.01));
  CHECK(biased.scale_y == Approx(1.1).margin(0.01));
  CHECK(biased.drift_rad_per_m * kDegPerRad == Approx(0.5).margin(0.1));
  // The renderer draws 0.03 per true metre on the reported motion; taken back to the true
  // scale and counted per metre reported, that is 0.03 / 1.1^2.
  CHECK(biased.sigma_m_per_m == Approx(0.03 / (1.1 * 1.1)).epsilon(0.1));
  CHECK(biased.sigma_rad_per_m == Approx(0.01 / 1.1).epsilon(0.2));
}

TEST_CASE("the odometry noise fit refuses too few frames and truth out of order") {
  std::vector<Pose2> truth(5);
  std::vector<std::optional<Pose2>> odometry(5, Pose2());
  CHECK_THROWS_WITH(fitOdometryNoise(truth, odometry), Contains("expected 10 or more"));
  odometry.pop_back();
  CHECK_THROWS_WITH(fitOdometryNoise(truth, odometry), Contains("4 readings for 5 true poses"));
  const auto dir = test::scratchDir("odometry_noise");
  std::ofstream(dir / "truth.csv") << "frame,x_m,y_m,theta_deg\n0,0,0,0\n2,1,0,0\n";
  CHECK_THROWS_WITH(readTruthCsv((dir / "truth.csv").string()),
                    Contains("truth.csv: line 3: frame 2, expected 1"));
}

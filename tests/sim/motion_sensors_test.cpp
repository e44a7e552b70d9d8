// The simulated odometry and heading sensor against the true path they come from.

#include "omnipitch/sim/motion_sensors.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>

#include "omnipitch/sim/scene.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

namespace {

std::vector<Pose2> standardPath() {
  return loadScene(test::sourcePath("scenes/standard.json")).trajectory;
}

// The odometry chained from the first pose.
std::vector<Pose2> integrate(const Pose2& start, const std::vector<Pose2>& motions) {
  std::vector<Pose2> out = {start};
  for (std::size_t i = 1; i < motions.size(); ++i) out.push_back(out.back() * motions[i]);
  return out;
}

double pathLength(const std::vector<Pose2>& p) {
  double sum = 0;
  for (std::size_t i = 1; i < p.size(); ++i) sum += (p[i].t - p[i - 1].t).norm();
  return sum;
}

}  // namespace

TEST_CASE("noiseless odometry chains back into the true path, and a scale error scales it") {
  const std::vector<Pose2> path = standardPath();
  OdometryModel exact;
  exact.translation_sigma_per_m = exact.rotation_sigma_per_rad = exact.rotation_sigma_per_m = 0;
  const std::vector<Pose2> chained = integrate(path.front(), simulateOdometry(path, {}, exact, 1));
  REQUIRE(chained.size() == path.size());
  for (std::size_t i = 0; i < path.size(); i += 50) {
    CHECK((chained[i].t - path[i].t).norm() < 1e-9);
    CHECK(std::abs(wrapAngle(chained[i].theta - path[i].theta)) < 1e-9);
  }
  OdometryModel scaled = exact;
  scaled.scale_error = 0.1;
  const double reported =
      pathLength(integrate(path.front(), simulateOdometry(path, {}, scaled, 1)));
  CHECK(reported == Approx(1.1 * pathLength(path)).epsilon(1e-9));
}

TEST_CASE("odometry noise grows with the distance travelled and is seeded") {
  const std::vector<Pose2> path = standardPath();
  const OdometryModel model;  // 2 % per metre
  const std::vector<Pose2> a = simulateOdometry(path, {}, model, 5);
  const std::vector<Pose2> b = simulateOdometry(path, {}, model, 5);
  const std::vector<Pose2> c = simulateOdometry(path, {}, model, 6);
  CHECK(a[100].t == b[100].t);
  CHECK(a[100].t != c[100].t);
  // Per frame the translation error's spread is 2 % of the step (0.067 m at 2 m/s, 30 fps).
  std::vector<double> err;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Pose2 d = path[i - 1].inverse() * path[i];
    if (d.t.norm() > 0.05) err.push_back((a[i].t.x() - d.t.x()) / d.t.norm());
  }
  REQUIRE(err.size() > 300);
  const double mean = std::accumulate(err.begin(), err.end(), 0.0) / err.size();
  double var = 0;
  for (const double e : err) var += (e - mean) * (e - mean);
  CHECK(std::sqrt(var / err.size()) == Approx(0.02).epsilon(0.15));
}

TEST_CASE("a kidnap moves the rest of the path, and its frame's odometry reports no motion") {
  const std::vector<Pose2> path = standardPath();
  const Pose2 to(3.0, 2.0, -1.0);
  const std::vector<KidnapEvent> kidnaps = {{100, to}, {200, std::nullopt}};
  const std::vector<Pose2> moved = applyKidnaps(path, kidnaps);
  CHECK(moved[99].t == path[99].t);
  CHECK((moved[100].t - to.t).norm() < 1e-12);
  // Between the kidnaps the path keeps its shape: the same motion frame to frame.
  const Pose2 d_true = path[150].inverse() * path[151], d_moved = moved[150].inverse() * moved[151];
  CHECK((d_true.t - d_moved.t).norm() < 1e-9);
  // The mirrored kidnap: the twin of where it was.
  const Pose2 before = applyKidnaps(path, {{100, to}})[200];
  CHECK((moved[200].t + before.t).norm() < 1e-9);
  OdometryModel exact;
  exact.translation_sigma_per_m = exact.rotation_sigma_per_rad = exact.rotation_sigma_per_m = 0;
  const std::vector<Pose2> odo = simulateOdometry(moved, kidnaps, exact, 1);
  CHECK(odo[100].t.norm() == 0.0);
  CHECK(odo[200].t.norm() == 0.0);
  CHECK(odo[101].t.norm() > 0.01);
}

TEST_CASE("the heading sensor reads the true heading with its bias and noise") {
  const std::vector<Pose2> path = standardPath();
  const HeadingSensorModel model{3.0, 1.5};
  const std::vector<double> h = simulateHeading(path, model, 9);
  REQUIRE(h.size() == path.size());
  double sum = 0, sq = 0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const double e = wrapAngle(h[i] - path[i].theta) * 180 / M_PI;
    sum += e;
    sq += e * e;
  }
  const double mean = sum / path.size(), sd = std::sqrt(sq / path.size() - mean * mean);
  CHECK(mean == Approx(1.5).margin(0.3));
  CHECK(sd == Approx(3.0).epsilon(0.1));
}

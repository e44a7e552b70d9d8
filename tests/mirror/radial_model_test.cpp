// The radial model's pieces against independent references: the polynomial against the
// plain power sum, its slope and the tilt's Jacobians against central differences, the
// tilt against the exact ray turned by the rotation.

#include "omnipitch/mirror/radial_model.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <vector>

using namespace omnipitch;

namespace {

constexpr double kRoundingRel = 1e-12;  // sums of a dozen terms of size ~1: rounding only
// Central differences with step h: error ~h^2 f''' ~ 1e-10, and rounding ~1e-16/h.
constexpr double kStep = 1e-6;
constexpr double kDifferenceTol = 1e-7;

}  // namespace

TEST_CASE("the radial polynomial is the power sum, and its slope the derivative") {
  const std::vector<double> c = {0.02, 1.3, -0.4, 2.1, -3.0, 1.7, 0.25, -0.6, 0.9};
  const double x = GENERATE(0.0, 1e-9, 0.25, 0.5, 0.999, 1.0);
  INFO("x " << x);
  double sum = 0, power = 1;
  for (const double ck : c) {
    sum += ck * power;
    power *= x;
  }
  const RadialValue<double> r = radialPolynomial(c, x);
  CHECK(r.value == Approx(sum).epsilon(kRoundingRel).margin(kRoundingRel));
  const double dx =
      (radialPolynomial(c, x + kStep).value - radialPolynomial(c, x - kStep).value) / (2 * kStep);
  CHECK(r.slope == Approx(dx).margin(kDifferenceTol));
  // The constant term alone at x = 0, the coefficient sum at x = 1.
  if (x == 0.0) CHECK(r.value == c.front());
  if (x == 1.0) CHECK(r.slope == Approx(1.3 - 0.8 + 6.3 - 12 + 8.5 + 1.5 - 4.2 + 7.2));
  // Any container with size() and operator[]: an Eigen vector gives the same bits.
  const Eigen::VectorXd ce = Eigen::Map<const Eigen::VectorXd>(c.data(), c.size());
  CHECK(radialPolynomial(ce, x).value == r.value);
}

TEST_CASE("the tilt is the ray turned about the viewpoint, and its Jacobians the derivatives") {
  const double h = 0.6;
  const double ax = GENERATE(0.0, 0.02, -0.05), ay = GENERATE(0.0, 0.03, -0.01);
  const Eigen::Vector2d v =
      GENERATE(Eigen::Vector2d(1.5, 0.0), Eigen::Vector2d(-2.0, 3.0), Eigen::Vector2d(0.1, -0.2));
  INFO("tilt " << ax << ", " << ay << " at " << v.transpose());
  const TiltMap t = tiltMap(v, h, ax, ay);
  REQUIRE(t.ok);
  // The exact ray: from the viewpoint (0, 0, h) towards (v, 0), turned, meets z = 0.
  const Eigen::Vector3d ray =
      Eigen::AngleAxisd(ax, Eigen::Vector3d::UnitX()) *
      (Eigen::AngleAxisd(ay, Eigen::Vector3d::UnitY()) * Eigen::Vector3d(v.x(), v.y(), -h));
  const Eigen::Vector3d hit = Eigen::Vector3d(0, 0, h) + ray * (h / -ray.z());
  CHECK((t.q - hit.head<2>()).norm() < 1e-12);
  const std::optional<Eigen::Vector2d> q = tiltFloorPoint(v, h, tiltRotation(ax, ay));
  REQUIRE(q);
  CHECK((*q - t.q).norm() < 1e-12);
  for (int i = 0; i < 2; ++i) {
    Eigen::Vector2d e = Eigen::Vector2d::Zero();
    e[i] = kStep;
    const Eigen::Vector2d dv =
        (tiltMap(v + e, h, ax, ay).q - tiltMap(v - e, h, ax, ay).q) / (2 * kStep);
    CHECK((t.dq_dv.col(i) - dv).norm() < kDifferenceTol);
  }
  const Eigen::Vector2d dax =
      (tiltMap(v, h, ax + kStep, ay).q - tiltMap(v, h, ax - kStep, ay).q) / (2 * kStep);
  const Eigen::Vector2d day =
      (tiltMap(v, h, ax, ay + kStep).q - tiltMap(v, h, ax, ay - kStep).q) / (2 * kStep);
  CHECK((t.dq_dangles.col(0) - dax).norm() < kDifferenceTol);
  CHECK((t.dq_dangles.col(1) - day).norm() < kDifferenceTol);
}

TEST_CASE("no tilt is the identity, and a ray turned above the horizon meets no floor") {
  const TiltMap none = tiltMap({2.0, -1.0}, 0.0, 0.1, 0.1);
  CHECK(none.ok);
  CHECK(none.q == Eigen::Vector2d(2.0, -1.0));
  CHECK(none.dq_dv == Eigen::Matrix2d::Identity());
  // 30 m out at 0.6 m the ray is 1.1 degrees under the horizon: 5 degrees up lifts it over.
  const double up = 5.0 * M_PI / 180;
  CHECK_FALSE(tiltMap({30.0, 0.0}, 0.6, 0.0, -up).ok);
  CHECK_FALSE(tiltFloorPoint({30.0, 0.0}, 0.6, tiltRotation(0.0, -up)));
}

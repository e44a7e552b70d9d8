#include "omnipitch/calib/carpet.hpp"
#include "omnipitch/calib/center_fit.hpp"
#include "omnipitch/calib/distance_table.hpp"
#include "omnipitch/calib/ocam.hpp"

#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <fstream>

#include "omnipitch/common/json_reader.hpp"
#include "test_paths.hpp"

using namespace omnipitch;
using Catch::Matchers::Contains;

namespace {

std::string write(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path.string();
}

}  // namespace

TEST_CASE("an OCamCalib file in the toolbox's format gives the floor distances of its model") {
  const std::filesystem::path dir = test::scratchDir("ocam");
  // The layout of calib_results.txt as the toolbox writes it (comments, counts first).
  const std::string file =
      write(dir / "calib_results.txt",
            "#polynomial coefficients for the DIRECT mapping function "
            "(ocam_model.ss in MATLAB). These are used by cam2world\n\n"
            "3 -1.500000e+02 0.000000e+00 2.000000e-03 \n\n"
            "#polynomial coefficients for the inverse mapping function "
            "(ocam_model.invpol in MATLAB). These are used by world2cam\n\n"
            "4 250.1 120.5 10.2 1.3 \n\n"
            "#center: \"row\" and \"column\", starting from 0 (C convention)\n\n"
            "240.000000 320.000000\n\n"
            "#affine parameters \"c\", \"d\", \"e\"\n\n"
            "1.000000 0.000000 0.000000\n\n"
            "#image size: \"height\" and \"width\"\n\n"
            "480 640\n");
  const OcamModel m = readOcamModel(file);
  CHECK(m.pol.size() == 3);
  CHECK(m.xc == 240.0);
  CHECK(m.width == 640);
  constexpr double kHeight = 0.7;
  const CalibrationFit fit = ocamCalibration(m, kHeight, 8, 8.0);
  // The toolbox's center is (row, column); the calibration's is the pixel (u, v).
  CHECK(fit.calibration.center().x() == 320.0);
  CHECK(fit.calibration.center().y() == 240.0);
  REQUIRE(fit.calibration.imageSize());  // the toolbox's image size, as (width, height)
  CHECK(*fit.calibration.imageSize() == Eigen::Vector2i(640, 480));
  // z(rho) = -150 + 0.002 rho^2: a floor point at D = h rho / (150 - 0.002 rho^2).
  for (double r = 10; r <= fit.calibration.maxRadiusPx(); r += 10) {
    const double expected = kHeight * r / (150.0 - 0.002 * r * r);
    INFO("rho " << r);
    CHECK(*fit.calibration.distance(r) == Approx(expected).margin(0.01));
  }
  // The image's border (239 px below the center) cuts before 8 m of floor.
  CHECK(fit.calibration.maxRadiusPx() == Approx(239.0));

  const std::string cut = write(dir / "cut.txt", "3 -150 0 0.002\n4 1 2 3 4\n240 320\n");
  CHECK_THROWS_WITH(readOcamModel(cut), Contains("affine parameters") && Contains("missing"));
  const std::string bad_count =
      write(dir / "count.txt", "4 -150 0 0.002\n1 1\n240 320\n1 0 0\n480 640\n");
  CHECK_THROWS_WITH(readOcamModel(bad_count), Contains("direct polynomial"));
}

TEST_CASE("a per-pixel distance table gives radial samples, nan and inf no floor") {
  const std::filesystem::path dir = test::scratchDir("table");
  // 21 x 21, centered on image pixel (110, 60): 10 mm per pixel of radius.
  std::ostringstream t;
  for (int r = 0; r < 21; ++r) {
    for (int c = 0; c < 21; ++c) {
      const double rho = std::hypot(r - 10, c - 10);
      t << (r == 10 && c == 10 ? "-nan" : rho > 10 ? "inf" : std::to_string(10 * rho)) << " ";
    }
    t << "\n";
  }
  const std::string file = write(dir / "table.txt", t.str());
  const std::vector<RadialSample> s =
      readDistanceTable(file, std::nullopt, {110.0, 60.0}, 0.001, 10.0);
  CHECK(s.size() > 300);
  for (const RadialSample& x : s) CHECK(x.distance_m == Approx(0.01 * x.radius_px).margin(1e-9));
  const CalibrationFit fit = fitRadialCalibration(s, 1, {110.0, 60.0});
  CHECK(*fit.calibration.distance(5.0) == Approx(0.05).margin(1e-6));

  const std::string bad = write(dir / "bad.txt", "1 2 3\n4 x 6\n");
  CHECK_THROWS_WITH(readDistanceTable(bad, std::nullopt, {1, 1}, 0.001, 10),
                    Contains("line 2, column 2") && Contains("'x'"));
  const std::string ragged = write(dir / "ragged.txt", "1 2 3\n4 5\n");
  CHECK_THROWS_WITH(readDistanceTable(ragged, std::nullopt, {1, 1}, 0.001, 10),
                    Contains("line 2 has 2 numbers"));
}

TEST_CASE("the rings of a carpet image are found at their radii, struts and all") {
  cv::Mat img(201, 201, CV_8U, cv::Scalar(20));
  for (const int r : {30, 50, 70, 85})
    cv::circle(img, {100, 100}, r, cv::Scalar(230), 2, cv::LINE_AA);
  // Three dark struts from the center, as a mirror holder has.
  for (const double a : {0.3, 2.4, 4.5}) {
    cv::line(img, {100, 100}, {int(100 + 150 * std::cos(a)), int(100 + 150 * std::sin(a))},
             cv::Scalar(0), 8);
  }
  const std::vector<RadialSample> s =
      ringsFromCarpet(img, {100, 100}, {1.0, 2.0, 3.0, 4.0}, "carpet");
  REQUIRE(s.size() == 5);  // the center and the four rings
  CHECK(s[0].radius_px == 0.0);
  const double radii[] = {30, 50, 70, 85};
  for (int i = 0; i < 4; ++i) {
    CHECK(s[static_cast<std::size_t>(i + 1)].radius_px == Approx(radii[i]).margin(0.7));
    CHECK(s[static_cast<std::size_t>(i + 1)].distance_m == i + 1.0);
  }
  CHECK_THROWS_WITH(ringsFromCarpet(img, {100, 100}, {1, 2, 3, 4, 5, 6}, "carpet.png"),
                    Contains("carpet.png") && Contains("found 4 rings of 6"));
}

TEST_CASE("a carpet's rings traced ray by ray fix the center it was imaged about") {
  // Rings about (102.4, 98.3) drawn with a sub-pixel center (4 fractional bits), struts
  // across them; the search starts from the crop's middle, (100, 100), 2.9 px off.
  const Eigen::Vector2d truth(102.4375, 98.3125);
  cv::Mat img(201, 201, CV_8U, cv::Scalar(20));
  const cv::Point c16(static_cast<int>(truth.x() * 16), static_cast<int>(truth.y() * 16));
  for (const double r : {30.0, 50.0, 70.0, 85.0})
    cv::circle(img, c16, static_cast<int>(r * 16), cv::Scalar(230), 3, cv::LINE_AA, 4);
  for (const double a : {0.3, 2.4, 4.5}) {
    cv::line(img, {102, 98}, {int(102 + 150 * std::cos(a)), int(98 + 150 * std::sin(a))},
             cv::Scalar(0), 8);
  }
  const std::vector<double> rings = {1.0, 2.0, 3.0, 4.0};
  Eigen::Vector2d center(100.0, 100.0);
  std::size_t traced = 0;
  for (int pass = 0; pass < 3; ++pass) {
    const std::vector<PixelSample> points = ringPointsFromCarpet(img, center, rings, "carpet");
    traced = points.size();
    center = fitRadialCalibrationAndCenter(points, 3, center).fit.calibration.center();
  }
  CHECK((center - truth).norm() < 0.05);
  // About the right center, most of the 720 rays of every ring, the struts' excepted.
  CHECK(traced > 4 * 600);
}

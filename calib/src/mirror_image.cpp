#include "omnipitch/calib/mirror_image.hpp"

#include <ceres/ceres.h>
#include <opencv2/imgproc.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "omnipitch/common/error.hpp"
#include "solver_options.hpp"

namespace omnipitch {
namespace {

// A rim is where this many samples in a row (one a pixel) are mostly live, scanning
// inward: a few live pixels of noise outside the mirror do not make one.
constexpr int kRunPx = 8;
constexpr int kRunLive = 6;
constexpr double kOnRimScales = 3.0;  // a rim point within this many loss scales counts
constexpr double kBorderPx = 2.0;     // a rim point this near the frame's border is the border
constexpr int kEnvelopeRounds = 10;   // refits that drop the points inside the circle, at most

// The frames' temporal grey range, median-filtered, thresholded: 255 where live.
cv::Mat liveMask(const std::vector<cv::Mat>& frames, double* threshold) {
  cv::Mat lo, hi;
  for (const cv::Mat& f : frames) {
    cv::Mat grey;
    if (f.channels() == 3)
      cv::cvtColor(f, grey, cv::COLOR_BGR2GRAY);
    else
      grey = f;
    if (lo.empty()) {
      lo = grey.clone();
      hi = grey.clone();
    } else {
      cv::min(lo, grey, lo);
      cv::max(hi, grey, hi);
    }
  }
  cv::Mat range = hi - lo, smooth, live;
  cv::medianBlur(range, smooth, 5);
  // Otsu's threshold splits the strongly moving pixels (lines, robots passing) from the
  // rest; the rim's surroundings (walls far away) move less, so the threshold is Otsu's
  // again within that rest: the static pixels apart from the weakly moving ones. On the
  // lab's frames 60 and then 23 grey levels; at 60 whole sectors of the rim were lost.
  cv::Mat scratch;
  const double strong = cv::threshold(smooth, scratch, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  std::vector<std::uint8_t> rest;
  for (int v = 0; v < smooth.rows; ++v) {
    const std::uint8_t* row = smooth.ptr<std::uint8_t>(v);
    for (int u = 0; u < smooth.cols; ++u)
      if (row[u] <= strong) rest.push_back(row[u]);
  }
  *threshold =
      cv::threshold(cv::Mat(rest, false), scratch, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  cv::threshold(smooth, live, *threshold, 255, cv::THRESH_BINARY);
  return live;
}

// Scanning inward along the ray from `center` at `angle`: the rim's radius, none when the
// ray finds no run of live samples.
std::optional<double> rimAlong(const cv::Mat& live, const Eigen::Vector2d& center, double angle) {
  const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
  const double reach = std::hypot(live.cols, live.rows);
  const auto isLive = [&](double r) {
    const Eigen::Vector2d p = center + r * dir;
    const int u = static_cast<int>(std::lround(p.x())), v = static_cast<int>(std::lround(p.y()));
    return u >= 0 && v >= 0 && u < live.cols && v < live.rows && live.at<std::uint8_t>(v, u) != 0;
  };
  int run_live = 0;
  std::vector<bool> window;
  for (int r = static_cast<int>(reach); r >= 0; --r) {
    window.push_back(isLive(r));
    if (window.back()) ++run_live;
    if (static_cast<int>(window.size()) > kRunPx) {
      if (window[window.size() - 1 - kRunPx]) --run_live;
    }
    // The run's outermost live sample is the rim, where the mirror's content begins: at
    // its outer edge, half a pixel beyond its center.
    if (static_cast<int>(window.size()) >= kRunPx && run_live >= kRunLive) {
      for (std::size_t j = window.size() - kRunPx; j < window.size(); ++j) {
        if (window[j]) return r + static_cast<double>(window.size() - 1 - j) + 0.5;
      }
    }
  }
  return std::nullopt;
}

struct CircleResidual {
  Eigen::Vector2d point;
  template <typename T>
  bool operator()(const T* center, const T* radius, T* residual) const {
    const T du = T(point.x()) - center[0], dv = T(point.y()) - center[1];
    residual[0] = sqrt(du * du + dv * dv) - radius[0];
    return true;
  }
};

// The circle through `points`: Kasa's algebraic fit to start, then the geometric one
// under a Cauchy loss.
void fitCircleOnce(const std::vector<Eigen::Vector2d>& points, double loss_px,
                   Eigen::Vector2d* center, double* radius) {
  // x^2 + y^2 + D x + E y + F = 0, linear in D, E, F.
  Eigen::MatrixXd a(points.size(), 3);
  Eigen::VectorXd b(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    a.row(static_cast<Eigen::Index>(i)) << points[i].x(), points[i].y(), 1.0;
    b[static_cast<Eigen::Index>(i)] = -points[i].squaredNorm();
  }
  const Eigen::Vector3d def = a.colPivHouseholderQr().solve(b);
  *center = -0.5 * def.head<2>();
  *radius = std::sqrt(std::max(0.0, center->squaredNorm() - def.z()));

  ceres::Problem problem;
  for (const Eigen::Vector2d& p : points) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<CircleResidual, 1, 2, 1>(new CircleResidual{p}),
        new ceres::CauchyLoss(loss_px), center->data(), radius);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(denseSolverOptions(), &problem, &summary);
}

// The rim's circle. A ray's rim point is never beyond the rim, but short of it where the
// content near the rim does not change between the frames (a wall seen from every pose
// alike): the points more than kOnRimScales loss scales inside the circle are dropped and
// the circle fitted again, until none is.
void fitCircle(std::vector<Eigen::Vector2d> points, double loss_px, Eigen::Vector2d* center,
               double* radius) {
  for (int round = 0; round < kEnvelopeRounds; ++round) {
    fitCircleOnce(points, loss_px, center, radius);
    const auto inside = [&](const Eigen::Vector2d& p) {
      return (p - *center).norm() - *radius < -kOnRimScales * loss_px;
    };
    const std::size_t before = points.size();
    points.erase(std::remove_if(points.begin(), points.end(), inside), points.end());
    if (points.size() == before || points.size() < 8) break;
  }
}

}  // namespace

void MirrorImageOptions::check() const {
  if (rays < 16 || rays > 100000)
    throw InputError("mirror image: rays must be in [16, 100000], got " + std::to_string(rays));
  if (!(loss_px > 0) || !std::isfinite(loss_px))
    throw InputError("mirror image: loss_px must be positive, got " + std::to_string(loss_px));
  if (passes < 1 || passes > 10)
    throw InputError("mirror image: passes must be in [1, 10], got " + std::to_string(passes));
}

MirrorImage findMirrorImage(const std::vector<cv::Mat>& frames, const MirrorImageOptions& o) {
  o.check();
  if (frames.size() < 2)
    throw InputError("mirror image: needs two frames or more taken at different poses, got " +
                     std::to_string(frames.size()));
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const cv::Mat& f = frames[i];
    if (f.empty() || f.depth() != CV_8U || (f.channels() != 1 && f.channels() != 3))
      throw InputError("mirror image: frame " + std::to_string(i) +
                       " is not an 8-bit grey or BGR image");
    if (f.size() != frames.front().size() || f.channels() != frames.front().channels())
      throw InputError("mirror image: frame " + std::to_string(i) +
                       " differs in size or channels from frame 0");
  }
  MirrorImage out;
  const cv::Mat live = liveMask(frames, &out.live_threshold);
  Eigen::Vector2d center(0.5 * (live.cols - 1), 0.5 * (live.rows - 1));
  double radius = 0;
  std::vector<Eigen::Vector2d> rim;
  for (int pass = 0; pass < o.passes; ++pass) {
    rim.clear();
    for (int k = 0; k < o.rays; ++k) {
      const double angle = 2 * M_PI * k / o.rays;
      const std::optional<double> r = rimAlong(live, center, angle);
      if (!r) continue;
      const Eigen::Vector2d p = center + *r * Eigen::Vector2d(std::cos(angle), std::sin(angle));
      // Where the mirror's image runs past the frame's border the ray finds the border.
      if (p.x() < kBorderPx || p.y() < kBorderPx || p.x() > live.cols - 1 - kBorderPx ||
          p.y() > live.rows - 1 - kBorderPx)
        continue;
      rim.push_back(p);
    }
    if (static_cast<int>(rim.size()) < o.rays / 4) {
      throw InputError("mirror image: " + std::to_string(rim.size()) + " of " +
                       std::to_string(o.rays) +
                       " rays find a rim: nothing moves between the frames, or the mirror "
                       "fills the image");
    }
    fitCircle(rim, o.loss_px, &center, &radius);
  }
  out.center_px = center;
  out.rim_radius_px = radius;
  out.rays = o.rays;
  double sum2 = 0;
  for (const Eigen::Vector2d& p : rim) {
    const double d = (p - center).norm() - radius;
    if (std::abs(d) > kOnRimScales * o.loss_px) continue;
    ++out.rays_on_rim;
    sum2 += d * d;
  }
  out.rms_px = out.rays_on_rim > 0 ? std::sqrt(sum2 / out.rays_on_rim) : 0.0;
  return out;
}

}  // namespace omnipitch

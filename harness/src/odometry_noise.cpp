#include "omnipitch/harness/odometry_noise.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include "omnipitch/common/csv.hpp"
#include "omnipitch/common/error.hpp"
#include "omnipitch/common/units.hpp"

namespace omnipitch {
namespace {

// One frame's motion: how far it went and turned, and the reading's errors.
struct Step {
  double distance = 0, turn = 0;
  double error_m2 = 0;  // squared translation error, both axes
  double error_rad = 0;
};

// The minimum of `cost` over parameters in [1e-6, 1] each: a log grid, then twice a finer
// one around the best; zero is tried too for those in `can_be_zero` (and kept if best).
template <std::size_t N>
std::array<double, N> searchLogGrid(const std::function<double(const std::array<double, N>&)>& cost,
                                    const std::array<bool, N>& can_be_zero) {
  constexpr int kSteps = 24;
  std::array<std::vector<double>, N> candidates;
  for (std::size_t k = 0; k < N; ++k) {
    if (can_be_zero[k]) candidates[k].push_back(0.0);
    for (int i = 0; i <= kSteps; ++i)
      candidates[k].push_back(std::exp(std::log(1e-6) * (1.0 - double(i) / kSteps)));
  }
  std::array<double, N> best{};
  double step_log = -std::log(1e-6) / kSteps;
  for (int pass = 0; pass < 3; ++pass) {
    double best_cost = std::numeric_limits<double>::infinity();
    std::array<std::size_t, N> index{};
    for (;;) {
      std::array<double, N> p{};
      for (std::size_t k = 0; k < N; ++k) p[k] = candidates[k][index[k]];
      if (const double c = cost(p); c < best_cost) {
        best_cost = c;
        best = p;
      }
      std::size_t k = 0;
      for (; k < N; ++k) {
        if (++index[k] < candidates[k].size()) break;
        index[k] = 0;
      }
      if (k == N) break;
    }
    // The next pass: a step's width either side of the best, in tenths.
    for (std::size_t k = 0; k < N; ++k) {
      candidates[k].clear();
      if (best[k] <= 0) {
        candidates[k].push_back(0.0);
        continue;
      }
      for (int i = -10; i <= 10; ++i)
        candidates[k].push_back(best[k] * std::exp(step_log * i / 10.0));
    }
    step_log /= 10.0;
  }
  return best;
}

}  // namespace

OdometryNoiseFit fitOdometryNoise(const std::vector<Pose2>& truth,
                                  const std::vector<std::optional<Pose2>>& odometry) {
  if (truth.size() != odometry.size())
    throw InputError("odometry noise: " + std::to_string(odometry.size()) + " readings for " +
                     std::to_string(truth.size()) + " true poses");
  // The true and the reported motion of every frame with both.
  std::vector<std::pair<Pose2, Pose2>> motions;
  for (std::size_t i = 1; i < truth.size(); ++i) {
    if (odometry[i]) motions.emplace_back(truth[i - 1].inverse() * truth[i], *odometry[i]);
  }
  OdometryNoiseFit fit;
  fit.frames = static_cast<int>(motions.size());
  if (fit.frames < 10)
    throw InputError("odometry noise: " + std::to_string(fit.frames) +
                     " frames with a reading and a true motion; expected 10 or more");
  // The systematic part first: per axis, reported = scale * true; the heading's error per
  // metre reported.
  double xx = 0, xt = 0, yy = 0, yt = 0, drift_num = 0, drift_den = 0;
  for (const auto& [d, o] : motions) {
    xx += o.x() * d.x();
    xt += d.x() * d.x();
    yy += o.y() * d.y();
    yt += d.y() * d.y();
    const double distance = o.t.norm();
    drift_num += wrapAngle(o.theta - d.theta) * distance;
    drift_den += distance * distance;
  }
  fit.scale_x = xt > 0 ? xx / xt : 1.0;
  fit.scale_y = yt > 0 ? yy / yt : 1.0;
  fit.drift_rad_per_m = drift_den > 0 ? drift_num / drift_den : 0.0;
  // What is left is the noise, against the motion as the tracker predicts it.
  std::vector<Step> steps;
  for (const auto& [d, o] : motions) {
    const double distance = o.t.norm();
    const Eigen::Vector2d corrected(o.x() / fit.scale_x, o.y() / fit.scale_y);
    Step s;
    s.distance = distance;
    s.turn = std::abs(wrapAngle(o.theta));
    s.error_m2 = (corrected - d.t).squaredNorm();
    s.error_rad = wrapAngle(o.theta - fit.drift_rad_per_m * distance - d.theta);
    steps.push_back(s);
  }

  // Negative log-likelihood of Gaussian errors of variance v (translation: two axes).
  const auto translation = [&](const std::array<double, 2>& p) {
    double c = 0;
    for (const Step& s : steps) {
      const double v = p[0] * p[0] + p[1] * p[1] * s.distance * s.distance;
      c += s.error_m2 / (2 * v) + std::log(v);
    }
    return c;
  };
  const std::array<double, 2> t = searchLogGrid<2>(translation, {false, true});
  fit.floor_m = t[0];
  fit.sigma_m_per_m = t[1];
  const auto rotation = [&](const std::array<double, 3>& p) {
    double c = 0;
    for (const Step& s : steps) {
      const double sd = p[1] * s.turn + p[2] * s.distance;
      const double v = p[0] * p[0] + sd * sd;
      c += s.error_rad * s.error_rad / (2 * v) + 0.5 * std::log(v);
    }
    return c;
  };
  const std::array<double, 3> r = searchLogGrid<3>(rotation, {false, true, true});
  fit.floor_rad = r[0];
  fit.sigma_rad_per_rad = r[1];
  fit.sigma_rad_per_m = r[2];
  return fit;
}

std::vector<Pose2> readTruthCsv(const std::string& path) {
  const CsvFile f = readCsv(path);
  const std::size_t frame = f.column("frame"), x = f.column("x_m"), y = f.column("y_m"),
                    theta = f.column("theta_deg");
  std::vector<Pose2> poses;
  for (const CsvFile::Row& row : f.rows) {
    if (row.cells.size() < f.header.size())
      throw InputError(f.where(row.line) + ": " + std::to_string(row.cells.size()) +
                       " cells, the header has " + std::to_string(f.header.size()));
    const double index = f.number(row.line, row.cells[frame], "frame");
    if (index != static_cast<double>(poses.size()))
      throw InputError(f.where(row.line) + ": frame " + row.cells[frame] + ", expected " +
                       std::to_string(poses.size()) + " (the frames in order from 0)");
    poses.emplace_back(f.number(row.line, row.cells[x], "x_m"),
                       f.number(row.line, row.cells[y], "y_m"),
                       f.number(row.line, row.cells[theta], "theta_deg") * kRadPerDeg);
  }
  return poses;
}

}  // namespace omnipitch

#include "omnipitch/sim/motion_sensors.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "omnipitch/common/random.hpp"

namespace omnipitch {
namespace {

// Streams apart from the renderer's (which uses the seed itself).
constexpr std::uint64_t kOdometryStream = 0x6f646f6d65747279ULL;
constexpr std::uint64_t kHeadingStream = 0x68656164696e6721ULL;

}  // namespace

std::vector<Pose2> applyKidnaps(std::vector<Pose2> path, const std::vector<KidnapEvent>& kidnaps) {
  std::vector<KidnapEvent> sorted = kidnaps;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const KidnapEvent& a, const KidnapEvent& b) { return a.frame < b.frame; });
  for (const KidnapEvent& k : sorted) {
    if (k.frame < 0 || k.frame >= static_cast<int>(path.size())) continue;
    const std::size_t from = static_cast<std::size_t>(k.frame);
    if (k.to) {
      // The rest of the path, moved rigidly so that it starts at `to`.
      const Pose2 moved = *k.to * path[from].inverse();
      for (std::size_t i = from; i < path.size(); ++i) path[i] = moved * path[i];
    } else {
      for (std::size_t i = from; i < path.size(); ++i) path[i] = path[i].centerTwin();
    }
  }
  return path;
}

std::vector<Pose2> simulateOdometry(const std::vector<Pose2>& path,
                                    const std::vector<KidnapEvent>& kidnaps,
                                    const OdometryModel& model, std::uint64_t seed) {
  std::mt19937_64 rng(seed ^ kOdometryStream);
  std::vector<Pose2> out;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const bool carried = std::any_of(kidnaps.begin(), kidnaps.end(), [&](const KidnapEvent& k) {
      return k.frame == static_cast<int>(i);
    });
    if (i == 0 || carried) {
      out.emplace_back();
      continue;
    }
    const Pose2 d = path[i - 1].inverse() * path[i];
    const double distance = d.t.norm(), turn = std::abs(wrapAngle(d.theta));
    double scale = 1.0 + model.scale_error;
    for (const OdometryModel::Slip& s : model.slips) {
      if (static_cast<int>(i) >= s.frame && static_cast<int>(i) < s.frame + s.frames)
        scale *= s.scale;
    }
    const double st = model.translation_sigma_per_m * distance;
    const double sr = model.rotation_sigma_per_rad * turn + model.rotation_sigma_per_m * distance;
    // Draw all three every frame, so that a reading does not shift the stream of the next.
    const double nx = standardNormal(rng), ny = standardNormal(rng), nt = standardNormal(rng);
    out.emplace_back(scale * d.x() + st * nx, scale * d.y() + st * ny,
                     d.theta + model.drift_deg_per_m * kRadPerDeg * distance + sr * nt);
  }
  return out;
}

std::vector<double> simulateHeading(const std::vector<Pose2>& path, const HeadingSensorModel& model,
                                    std::uint64_t seed) {
  std::mt19937_64 rng(seed ^ kHeadingStream);
  std::vector<double> out;
  for (const Pose2& p : path) {
    out.push_back(
        wrapAngle(p.theta + (model.bias_deg + model.sigma_deg * standardNormal(rng)) * kRadPerDeg));
  }
  return out;
}

}  // namespace omnipitch

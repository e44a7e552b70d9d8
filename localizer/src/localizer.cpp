#include "omnipitch/localizer/localizer.hpp"

#include <chrono>

namespace omnipitch {
namespace {

using Clock = std::chrono::steady_clock;

// Runs f and adds its milliseconds to *ms.
template <typename F>
auto timed(double* ms, F f) {
  const auto t0 = Clock::now();
  auto result = f();
  *ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return result;
}

LocalizerOptions withField(LocalizerOptions o, const FieldSpec& field) {
  o.circle.radius_m = field.center_circle_radius_m;
  return o;
}

}  // namespace

Localizer::Localizer(Rectifier rectifier, const FieldSpec& field, cv::Mat search_mask,
                     LocalizerOptions options)
    : rectifier_(std::move(rectifier)),
      options_(withField(std::move(options), field)),
      detector_(options_.canny, std::move(search_mask)) {
  options_.chains.check();
  options_.segments.check();
  options_.hough.check();
  options_.principal.check();
  options_.circle.check();
  options_.pose.check();
}

Localization Localizer::localize(const cv::Mat& frame) const {
  Localization r;
  r.edges = timed(&r.ms.canny, [&] { return detector_.detect(frame); });
  r.device = r.edges.device;
  r.chains = timed(&r.ms.chains, [&] { return parseEdgeChains(r.edges.edges, options_.chains); });
  r.segments = timed(&r.ms.segments, [&] { return segmentChains(r.chains, options_.segments); });
  r.rectified = timed(&r.ms.rectify, [&] { return rectifySegments(r.segments, rectifier_); });
  r.hough = timed(&r.ms.hough, [&] { return filterSegments(r.rectified, options_.hough); });
  r.principal =
      timed(&r.ms.principal, [&] { return findPrincipalAngles(r.hough.kept, options_.principal); });
  r.circle = timed(&r.ms.circle,
                   [&] { return findCenterCircle(r.hough.kept, r.segments, options_.circle); });
  r.estimate = timed(&r.ms.pose,
                     [&] { return poseFromCircle(r.hough, r.principal, r.circle, options_.pose); });
  if (!r.estimate.ok && r.hough.kept.size() < 4) r.estimate.reason = "too few segments";
  return r;
}

}  // namespace omnipitch

#include "omnipitch/localizer/rectification.hpp"

namespace omnipitch {

Rectifier Rectifier::fromCalibration(const RadialCalibration& calibration) {
  return Rectifier(
      [calibration](const Eigen::Vector2d& px) { return calibration.pixelToFloor(px); },
      [calibration](const Eigen::Vector2d& p) { return calibration.floorToPixel(p); });
}

Rectifier Rectifier::fromCamera(const OmniCamera& camera) {
  return Rectifier([camera](const Eigen::Vector2d& px) { return camera.pixelToFloor(px); },
                   [camera](const Eigen::Vector2d& p) { return camera.floorToPixel(p); });
}

RectifiedSegments rectifySegments(const LineSegments& segments, const Rectifier& rectifier) {
  RectifiedSegments out;
  out.segments.reserve(segments.segments.size());
  for (std::size_t i = 0; i < segments.segments.size(); ++i) {
    const ImageSegment& s = segments.segments[i];
    const std::optional<Eigen::Vector2d> a = rectifier.toFloor(s.a_px);
    const std::optional<Eigen::Vector2d> b = rectifier.toFloor(s.b_px);
    if (!a || !b) {
      ++out.dropped_unmapped;
      continue;
    }
    out.segments.push_back({*a, *b, static_cast<int>(i)});
  }
  return out;
}

}  // namespace omnipitch

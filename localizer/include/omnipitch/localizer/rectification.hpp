#pragma once
// Stage 3 (paper Sec. III-C): segment end points -> floor points in the robot frame. The
// paper's rectification is the radial polynomial calibration (mirror/radial_calibration.hpp);
// the exact camera model can stand in, e.g. to separate calibration error from the rest.

#include <Eigen/Core>

#include <functional>
#include <optional>
#include <vector>

#include "omnipitch/localizer/line_segments.hpp"
#include "omnipitch/mirror/omni_camera.hpp"
#include "omnipitch/mirror/radial_calibration.hpp"

namespace omnipitch {

/// A pixel -> floor map (robot frame, metres) and its inverse; none where they have no
/// answer.
class Rectifier {
 public:
  using Map = std::function<std::optional<Eigen::Vector2d>(const Eigen::Vector2d&)>;

  /// The paper's way: the radial polynomial. Copies the calibration.
  static Rectifier fromCalibration(const RadialCalibration& calibration);
  /// The exact camera model (closed form, or exact reflection for a non-ideal mounting).
  static Rectifier fromCamera(const OmniCamera& camera);

  std::optional<Eigen::Vector2d> toFloor(const Eigen::Vector2d& pixel) const { return map_(pixel); }
  /// The pixel that sees a floor point (robot frame).
  std::optional<Eigen::Vector2d> toPixel(const Eigen::Vector2d& p_on_floor) const {
    return inverse_(p_on_floor);
  }

 private:
  Rectifier(Map map, Map inverse) : map_(std::move(map)), inverse_(std::move(inverse)) {}
  Map map_, inverse_;
};

struct FloorSegment {
  Eigen::Vector2d a_m;  // end points on the floor, robot frame
  Eigen::Vector2d b_m;
  int image_segment;  // index into LineSegments::segments (chain order kept)
};

struct RectifiedSegments {
  std::vector<FloorSegment> segments;
  int dropped_unmapped = 0;  // an end point outside the rectifier's range (diagnostics)
};

RectifiedSegments rectifySegments(const LineSegments& segments, const Rectifier& rectifier);

}  // namespace omnipitch

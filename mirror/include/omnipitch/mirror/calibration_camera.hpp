#pragma once
// A team's calibration as a camera to render through: each pixel sees along the ray from
// a viewpoint at `viewpoint_height_m` above the floor through the floor point the
// calibration gives it (RadialCalibration::pixelToFloor, its tilt included). The floor is
// then exactly where the calibration puts it, and what stands on it is seen from that
// viewpoint: the single viewpoint that a radial calibration implies. Pixels outside the
// calibration's radii see nothing (the calibration says nothing of them), nor does any
// pixel see above the horizon. The renderer's cube (objects) is then exact too: every ray
// starts at the viewpoint.

#include "omnipitch/mirror/camera_model.hpp"
#include "omnipitch/mirror/radial_calibration.hpp"

namespace omnipitch {

class CalibrationCamera : public CameraModel {
 public:
  /// Throws InputError unless the height is finite and > 0 and the image (width x height,
  /// 1 .. 16384 each) holds the calibration's center. `rim_radius_px`: where the mirror's
  /// image ends (what the sensor's vignetting is relative to; `calib bootstrap` finds it),
  /// 0: the calibration's reach.
  CalibrationCamera(RadialCalibration calibration, double viewpoint_height_m, int width, int height,
                    double rim_radius_px = 0);

  const RadialCalibration& calibration() const { return calibration_; }
  std::string kind() const override { return "calibration"; }
  int width() const override { return width_; }
  int height() const override { return height_; }
  Eigen::Vector2d center() const override { return calibration_.center(); }
  Eigen::Vector3d viewpoint() const override { return {0.0, 0.0, height_m_}; }
  double rimRadiusPx() const override { return rim_radius_px_; }
  bool isRadial() const override { return !calibration_.tilt().has_value(); }
  std::optional<Ray> backProject(const Eigen::Vector2d& pixel) const override;
  std::optional<Eigen::Vector2d> floorToPixel(const Eigen::Vector2d& p_on_floor) const override {
    return calibration_.floorToPixel(p_on_floor);
  }

 private:
  RadialCalibration calibration_;
  double height_m_;
  int width_, height_;
  double rim_radius_px_;
};

}  // namespace omnipitch

#pragma once
// Stage 0 of the localizer: Canny edges of an omni frame, inside the mirror's useful
// annulus only. Two backends run the same OpenCV call: cv::Canny on a cv::Mat (CPU) and
// on a cv::UMat (OpenCV's OpenCL path, the GPU backend of the reference paper). OpenCV
// falls back to the CPU silently when no OpenCL device is there; the result says which
// device really ran.

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <string>

namespace omnipitch {

enum class CannyBackend { kCpu, kOpenCl };

/// "cpu" or "opencl"; parseCannyBackend throws InputError for anything else.
const char* cannyBackendName(CannyBackend backend);
CannyBackend parseCannyBackend(const std::string& name);

struct CannyOptions {
  CannyBackend backend = CannyBackend::kCpu;
  double blur_sigma_px = 1.0;   // Gaussian smoothing before Canny, pixels (0: none)
  double low_threshold = 40.0;  // hysteresis thresholds on the L2 gradient, 8-bit grey units
  double high_threshold = 100.0;
  // When true, the thresholds come from the frame: high = high_factor x the median
  // gradient magnitude inside the search mask, low = low_factor x high.
  bool thresholds_from_image = false;
  double high_factor = 4.0;
  double low_factor = 0.4;

  /// Throws InputError naming the field and the value.
  void check() const;
};

struct EdgeImage {
  cv::Mat edges;       // CV_8U, 255 on an edge, 0 elsewhere (and outside the mask)
  std::string device;  // what ran Canny: "cpu", or the OpenCL device's name
  double low_threshold;
  double high_threshold;
};

class EdgeDetector {
 public:
  /// `search_mask`: CV_8U, non-zero where edges are wanted (the mirror's useful annulus);
  /// empty for the whole frame.
  EdgeDetector(const CannyOptions& options, cv::Mat search_mask);

  /// Edges of a BGR or grey 8-bit frame of the mask's size. Throws InputError
  /// for another size or type.
  EdgeImage detect(const cv::Mat& frame) const;

  const CannyOptions& options() const { return options_; }
  /// The search mask (empty: the whole frame).
  const cv::Mat& mask() const { return mask_; }

 private:
  CannyOptions options_;
  cv::Mat mask_;
};

/// The OpenCL device OpenCV would use, or "" when OpenCL cannot run here.
std::string openClDeviceName();

/// CV_8U mask of the annulus inner_px <= |pixel - center| <= outer_px.

cv::Mat annulusMask(cv::Size size, const Eigen::Vector2d& center_px, double inner_px,
                    double outer_px);

}  // namespace omnipitch

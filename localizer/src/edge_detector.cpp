#include "omnipitch/localizer/edge_detector.hpp"

#include <opencv2/core/ocl.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <sstream>
#include <vector>

#include "omnipitch/common/error.hpp"

namespace omnipitch {
namespace {

[[noreturn]] void bad(const char* field, double value, const char* expected) {
  std::ostringstream s;
  s << "Canny option '" << field << "' = " << value << ": expected " << expected;
  throw InputError(s.str());
}

// Median of the L2 gradient magnitude (Sobel 3x3) inside the mask.
double medianGradient(const cv::Mat& grey, const cv::Mat& mask) {
  cv::Mat gx, gy, mag;
  cv::Sobel(grey, gx, CV_32F, 1, 0, 3);
  cv::Sobel(grey, gy, CV_32F, 0, 1, 3);
  cv::magnitude(gx, gy, mag);
  std::vector<float> values;
  values.reserve(static_cast<std::size_t>(mag.total()));
  for (int v = 0; v < mag.rows; ++v) {
    const float* m = mag.ptr<float>(v);
    const std::uint8_t* k = mask.empty() ? nullptr : mask.ptr<std::uint8_t>(v);
    for (int u = 0; u < mag.cols; ++u) {
      if (k == nullptr || k[u]) values.push_back(m[u]);
    }
  }
  if (values.empty()) return 0.0;
  auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

}  // namespace

const char* cannyBackendName(CannyBackend backend) {
  return backend == CannyBackend::kCpu ? "cpu" : "opencl";
}

CannyBackend parseCannyBackend(const std::string& name) {
  if (name == "cpu") return CannyBackend::kCpu;
  if (name == "opencl") return CannyBackend::kOpenCl;
  throw InputError("Canny backend '" + name + "': expected cpu or opencl");
}

void CannyOptions::check() const {
  if (!(blur_sigma_px >= 0.0)) bad("blur_sigma_px", blur_sigma_px, ">= 0");
  if (!thresholds_from_image) {
    if (!(low_threshold > 0.0)) bad("low_threshold", low_threshold, "> 0");
    if (!(high_threshold >= low_threshold))
      bad("high_threshold", high_threshold, ">= low_threshold");
  } else {
    if (!(high_factor > 0.0)) bad("high_factor", high_factor, "> 0");
    if (!(low_factor > 0.0 && low_factor <= 1.0)) bad("low_factor", low_factor, "in (0, 1]");
  }
}

EdgeDetector::EdgeDetector(const CannyOptions& options, cv::Mat search_mask)
    : options_(options), mask_(std::move(search_mask)) {
  options_.check();
  if (!mask_.empty() && mask_.type() != CV_8U) throw InputError("search mask must be CV_8U");
}

EdgeImage EdgeDetector::detect(const cv::Mat& frame) const {
  if (frame.depth() != CV_8U || (frame.channels() != 1 && frame.channels() != 3)) {
    throw InputError("edge detection needs an 8-bit grey or BGR frame");
  }
  if (!mask_.empty() && frame.size() != mask_.size()) {
    std::ostringstream s;
    s << "frame is " << frame.cols << "x" << frame.rows << " but the search mask is " << mask_.cols
      << "x" << mask_.rows;
    throw InputError(s.str());
  }
  EdgeImage out;
  out.low_threshold = options_.low_threshold;
  out.high_threshold = options_.high_threshold;
  const auto thresholds = [&](const cv::Mat& grey) {
    if (!options_.thresholds_from_image) return;
    out.high_threshold = std::max(1.0, options_.high_factor * medianGradient(grey, mask_));
    out.low_threshold = options_.low_factor * out.high_threshold;
  };

  if (options_.backend == CannyBackend::kOpenCl) {
    cv::ocl::setUseOpenCL(true);
    cv::UMat u_frame = frame.getUMat(cv::ACCESS_READ), u_grey, u_edges;
    if (frame.channels() == 3) {
      cv::cvtColor(u_frame, u_grey, cv::COLOR_BGR2GRAY);
    } else {
      u_frame.copyTo(u_grey);
    }
    if (options_.blur_sigma_px > 0)
      cv::GaussianBlur(u_grey, u_grey, cv::Size(0, 0), options_.blur_sigma_px);
    if (options_.thresholds_from_image) thresholds(u_grey.getMat(cv::ACCESS_READ).clone());
    cv::Canny(u_grey, u_edges, out.low_threshold, out.high_threshold, 3, true);
    u_edges.copyTo(out.edges);
    out.device = cv::ocl::useOpenCL() ? openClDeviceName()
                                      : std::string("cpu (no OpenCL device: OpenCV fell back)");
  } else {
    cv::Mat grey;
    if (frame.channels() == 3) {
      cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    } else {
      grey = frame;
    }
    if (options_.blur_sigma_px > 0)
      cv::GaussianBlur(grey, grey, cv::Size(0, 0), options_.blur_sigma_px);
    thresholds(grey);
    cv::Canny(grey, out.edges, out.low_threshold, out.high_threshold, 3, true);
    out.device = "cpu";
  }
  // Edges only inside the annulus; the mask is applied after Canny so that its own border
  // makes no edges.
  if (!mask_.empty()) out.edges.setTo(0, mask_ == 0);
  return out;
}

std::string openClDeviceName() {
  if (!cv::ocl::haveOpenCL()) return "";
  cv::ocl::setUseOpenCL(true);
  if (!cv::ocl::useOpenCL()) return "";
  const cv::ocl::Device& d = cv::ocl::Device::getDefault();
  if (d.empty()) return "";
  return "opencl: " + d.name() + " (" + d.vendorName() + ")";
}

cv::Mat annulusMask(cv::Size size, const Eigen::Vector2d& center_px, double inner_px,
                    double outer_px) {
  cv::Mat mask(size, CV_8U, cv::Scalar(0));
  for (int v = 0; v < size.height; ++v) {
    std::uint8_t* row = mask.ptr<std::uint8_t>(v);
    for (int u = 0; u < size.width; ++u) {
      const double r = (Eigen::Vector2d(u, v) - center_px).norm();
      row[u] = (r >= inner_px && r <= outer_px) ? 255 : 0;
    }
  }
  return mask;
}

}  // namespace omnipitch

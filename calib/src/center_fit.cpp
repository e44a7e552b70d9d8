#include "omnipitch/calib/center_fit.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "omnipitch/common/error.hpp"
#include "omnipitch/mirror/radial_model.hpp"

namespace omnipitch {

std::vector<RadialSample> radialSamples(const std::vector<PixelSample>& samples,
                                        const Eigen::Vector2d& center_px) {
  std::vector<RadialSample> out;
  out.reserve(samples.size());
  for (const PixelSample& s : samples)
    out.push_back({(s.pixel_px - center_px).norm(), s.distance_m});
  return out;
}

CenterFit fitRadialCalibrationAndCenter(const std::vector<PixelSample>& samples, int degree,
                                        const Eigen::Vector2d& center_guess_px,
                                        double max_shift_px) {
  int iterations = 0;
  bool converged = false;
  double last_step = 0.0;
  // Validates the samples and the degree, and starts the coefficients.
  CalibrationFit fit =
      fitRadialCalibration(radialSamples(samples, center_guess_px), degree, center_guess_px);
  const double scale = fit.calibration.maxRadiusPx();
  Eigen::Vector2d center = center_guess_px;
  Eigen::VectorXd coeffs =
      Eigen::Map<const Eigen::VectorXd>(fit.calibration.coefficients().data(), degree + 1);
  const int n = static_cast<int>(samples.size());
  const int params = degree + 3;  // center u, v, then the coefficients
  Eigen::VectorXd residual(n), weight(n);
  std::vector<double> abs_residual(static_cast<std::size_t>(n));
  constexpr int kMaxIterations = 30;
  for (int it = 0; it < kMaxIterations; ++it) {
    iterations = it + 1;
    // Residuals and their robust scale at the current estimate.
    Eigen::MatrixXd jac(n, params);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d offset = samples[i].pixel_px - center;
      const double rho = offset.norm(), x = rho / scale;
      const auto [value, slope] = radialPolynomial(coeffs, x);  // D(x) and dD/dx
      double power = 1.0;
      for (int k = 0; k <= degree; ++k, power *= x) jac(i, 2 + k) = power;  // dD/dc_k
      residual[i] = value - samples[i].distance_m;
      // d rho / d center = -offset / rho; none at the center itself.
      const Eigen::Vector2d d_center =
          rho > 1e-12 ? Eigen::Vector2d(-slope / scale * offset / rho) : Eigen::Vector2d::Zero();
      jac(i, 0) = d_center.x();
      jac(i, 1) = d_center.y();
      abs_residual[static_cast<std::size_t>(i)] = std::abs(residual[i]);
    }
    std::nth_element(abs_residual.begin(), abs_residual.begin() + n / 2, abs_residual.end());
    const double sigma = std::max(1e-3, 1.4826 * abs_residual[static_cast<std::size_t>(n / 2)]);
    const double c = 4.685 * sigma;
    for (int i = 0; i < n; ++i) {
      const double u = residual[i] / c;
      weight[i] = std::abs(u) < 1.0 ? (1 - u * u) * (1 - u * u) : 0.0;
    }
    const Eigen::VectorXd sw = weight.cwiseSqrt();
    const Eigen::VectorXd step =
        (sw.asDiagonal() * jac).colPivHouseholderQr().solve(-(sw.cwiseProduct(residual)));
    if (!step.allFinite()) break;
    center += step.head<2>();
    coeffs += step.tail(degree + 1);
    if ((center - center_guess_px).norm() > max_shift_px) {
      std::ostringstream msg;
      msg << "calibration center: the fit moved it more than " << max_shift_px
          << " px from the guess (" << center_guess_px.x() << ", " << center_guess_px.y()
          << "): the samples do not fix a center";
      throw InputError(msg.str());
    }
    last_step = step.head<2>().norm();
    if (step.head<2>().norm() < 1e-4) {
      converged = true;
      break;
    }
  }
  std::vector<PixelSample> kept;
  for (int i = 0; i < n; ++i) {
    if (weight[i] > 0.0) kept.push_back(samples[i]);
  }
  return CenterFit{fitRadialCalibration(radialSamples(kept, center), degree, center),
                   iterations,
                   converged,
                   last_step,
                   samples.size() - kept.size(),
                   center - center_guess_px};
}

}  // namespace omnipitch

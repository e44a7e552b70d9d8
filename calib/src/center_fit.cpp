#include "omnipitch/calib/center_fit.hpp"

#include <ceres/ceres.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "omnipitch/common/error.hpp"
#include "omnipitch/common/statistics.hpp"
#include "omnipitch/mirror/radial_model.hpp"
#include "solver_options.hpp"

namespace omnipitch {
namespace {

constexpr double kTukeyC = 4.685;       // robust sigmas: 95 % efficiency on normal residuals
constexpr double kMadToSigma = 1.4826;  // a normal distribution's sigma per median |r|
constexpr double kMinSigmaM = 1e-3;     // the scale's floor: a table's millimetre rounding
constexpr int kMaxRounds = 30;
constexpr double kConvergedPx = 1e-4;

}  // namespace

std::vector<RadialSample> radialSamples(const std::vector<PixelSample>& samples,
                                        const Eigen::Vector2d& center_px) {
  std::vector<RadialSample> out;
  out.reserve(samples.size());
  for (const PixelSample& s : samples)
    out.push_back({(s.pixel_px - center_px).norm(), s.distance_m});
  return out;
}

namespace {

// One sample's residual D(|p - center|) - d (metres) with its Jacobian. Blocks: the center
// (2), the coefficients (degree + 1). Written out: Ceres' automatic derivatives of the same
// residual (DynamicAutoDiffCostFunction) took the lab's table of 93 020 samples from 2.3 s
// to 7.4 s.
class SampleResidual final : public ceres::CostFunction {
 public:
  SampleResidual(const PixelSample& sample, double scale, int coefficients)
      : sample_(sample), scale_(scale) {
    set_num_residuals(1);
    *mutable_parameter_block_sizes() = {2, coefficients};
  }

  bool Evaluate(double const* const* blocks, double* residual, double** jacobians) const override {
    const int n = parameter_block_sizes()[1];
    const Eigen::Vector2d offset = sample_.pixel_px - Eigen::Vector2d(blocks[0][0], blocks[0][1]);
    const double rho = offset.norm(), x = rho / scale_;
    const RadialValue<double> d =
        radialPolynomial(Eigen::Map<const Eigen::VectorXd>(blocks[1], n), x);
    residual[0] = d.value - sample_.distance_m;
    if (jacobians == nullptr) return true;
    if (jacobians[0]) {
      // d rho / d center = -offset / rho; none at the center itself.
      const Eigen::Vector2d g =
          rho > 1e-12 ? Eigen::Vector2d(-d.slope / scale_ * offset / rho) : Eigen::Vector2d::Zero();
      jacobians[0][0] = g.x();
      jacobians[0][1] = g.y();
    }
    if (jacobians[1]) {
      double power = 1.0;
      for (int k = 0; k < n; ++k, power *= x) jacobians[1][k] = power;
    }
    return true;
  }

 private:
  PixelSample sample_;
  double scale_;
};

double residualAt(const PixelSample& s, const Eigen::Vector2d& center,
                  const Eigen::VectorXd& coeffs, double scale) {
  return radialPolynomial(coeffs, (s.pixel_px - center).norm() / scale).value - s.distance_m;
}

}  // namespace

CenterFit fitRadialCalibrationAndCenter(const std::vector<PixelSample>& samples, int degree,
                                        const Eigen::Vector2d& center_guess_px,
                                        double max_shift_px) {
  // Validates the samples and the degree, and starts the coefficients.
  const CalibrationFit first =
      fitRadialCalibration(radialSamples(samples, center_guess_px), degree, center_guess_px);
  const double scale = first.calibration.maxRadiusPx();
  Eigen::Vector2d center = center_guess_px;
  Eigen::VectorXd coeffs =
      Eigen::Map<const Eigen::VectorXd>(first.calibration.coefficients().data(), degree + 1);
  const std::size_t n = samples.size();
  CenterFit out{first, 0, false, 0.0, 0, {0, 0}};
  // The biweight's scale from the residuals at the estimate so far, then the fit at that
  // scale; again, until the center stays.
  const auto tukeyScale = [&] {
    std::vector<double> abs_residual(n);
    for (std::size_t i = 0; i < n; ++i)
      abs_residual[i] = std::abs(residualAt(samples[i], center, coeffs, scale));
    return kTukeyC * std::max(kMinSigmaM, kMadToSigma * quantile(abs_residual, 0.5));
  };
  double c = tukeyScale();
  for (int round = 0; round < kMaxRounds; ++round) {
    out.iterations = round + 1;
    ceres::Problem problem;
    ceres::TukeyLoss* loss = new ceres::TukeyLoss(c);  // the problem owns it
    for (const PixelSample& s : samples) {
      problem.AddResidualBlock(new SampleResidual(s, scale, degree + 1), loss, center.data(),
                               coeffs.data());
    }
    const Eigen::Vector2d before = center;
    ceres::Solver::Summary summary;
    ceres::Solve(denseSolverOptions(), &problem, &summary);
    if ((center - center_guess_px).norm() > max_shift_px) {
      std::ostringstream msg;
      msg << "calibration center: the fit moved it more than " << max_shift_px
          << " px from the guess (" << center_guess_px.x() << ", " << center_guess_px.y()
          << "): the samples do not fix a center";
      throw InputError(msg.str());
    }
    out.last_step_px = (center - before).norm();
    c = tukeyScale();
    if (out.last_step_px < kConvergedPx) {
      out.converged = true;
      break;
    }
  }
  std::vector<PixelSample> kept;
  for (const PixelSample& s : samples) {
    if (std::abs(residualAt(s, center, coeffs, scale)) < c) kept.push_back(s);
  }
  out.fit = fitRadialCalibration(radialSamples(kept, center), degree, center);
  out.dropped = samples.size() - kept.size();
  out.shift_px = center - center_guess_px;
  return out;
}

}  // namespace omnipitch

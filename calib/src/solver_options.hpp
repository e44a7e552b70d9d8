#pragma once
// Private to calib: what every fit asks of Ceres, once.

#include <ceres/ceres.h>

namespace omnipitch {

/// A small dense least-squares problem: dense QR, one thread (several threads sum the cost
/// in a varying order, and a calibration must be the same bytes every run), no logging.
inline ceres::Solver::Options denseSolverOptions() {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.num_threads = 1;
  o.logging_type = ceres::SILENT;
  return o;
}

}  // namespace omnipitch

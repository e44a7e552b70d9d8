#pragma once
// Private to calib: what every fit asks of Ceres, once.

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <algorithm>
#include <mutex>

namespace omnipitch {

/// A small dense least-squares problem: dense QR, one thread (several threads sum the cost
/// in a varying order, and a calibration must be the same bytes every run), no logging.
/// Ceres logs a step its linear solver could not take as a glog warning on stderr ("Linear
/// solver failure": 65 lines on the lab's bootstrap); the Levenberg-Marquardt damping then
/// grows and the step is tried again, so it is the method at work, not a fault, and glog's
/// warnings are turned off (its errors still show).
inline ceres::Solver::Options denseSolverOptions() {
  static std::once_flag quiet;
  std::call_once(quiet,
                 [] { FLAGS_minloglevel = std::max(FLAGS_minloglevel, google::GLOG_ERROR); });
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.num_threads = 1;
  o.logging_type = ceres::SILENT;
  return o;
}

}  // namespace omnipitch

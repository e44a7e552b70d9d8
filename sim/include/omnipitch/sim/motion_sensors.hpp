#pragma once
// What a robot's other sensors say, simulated from the true path: wheel odometry and an
// absolute heading sensor, and the events that take a robot off its path (a kidnap: carried
// to another pose). Scene keys `odometry`, `heading_sensor` and `events`; see
// scenes/README.md.

#include <cstdint>
#include <optional>
#include <vector>

#include "omnipitch/field/pose2.hpp"

namespace omnipitch {

/// Wheel odometry: per frame the motion since the previous frame in that frame's robot
/// frame, with errors that grow with the motion.
struct OdometryModel {
  double translation_sigma_per_m = 0.02;  // noise, per metre travelled (each axis)
  double rotation_sigma_per_rad = 0.02;   // noise, per radian turned
  double rotation_sigma_per_m = 0.005;    // heading noise, radians per metre travelled
  double scale_error = 0.0;      // systematic: the translation reported is (1 + e) times the true
  double drift_deg_per_m = 0.0;  // systematic: the heading reported drifts this much per metre
  struct Slip {
    int frame = 0, frames = 1;  // from this frame, for this many
    double scale = 1.5;         // the wheels spin: the translation reported is this many times
  };
  std::vector<Slip> slips;
};

/// An absolute heading sensor (a compass, an IMU's yaw aligned once): the true heading
/// plus a constant bias and Gaussian noise.
struct HeadingSensorModel {
  double sigma_deg = 2.0;
  double bias_deg = 0.0;
};

/// At `frame` the robot is carried: to `to`, or, without one, onto the mirrored pose on the
/// other half (the center twin), where it sees almost the same image. From there it goes
/// on along the rest of its path, moved with it.
struct KidnapEvent {
  int frame = 0;
  std::optional<Pose2> to;
};

/// `path` with the kidnaps applied, in frame order.
std::vector<Pose2> applyKidnaps(std::vector<Pose2> path, const std::vector<KidnapEvent>& kidnaps);

/// The odometry of a robot along `path` (after kidnaps): one motion per frame, frame 0's
/// and each kidnap frame's none (carried, the wheels did not turn). Seeded: the same seed
/// gives the same readings.
std::vector<Pose2> simulateOdometry(const std::vector<Pose2>& path,
                                    const std::vector<KidnapEvent>& kidnaps,
                                    const OdometryModel& model, std::uint64_t seed);

/// The heading sensor's reading at each pose of `path`, radians, wrapped.
std::vector<double> simulateHeading(const std::vector<Pose2>& path, const HeadingSensorModel& model,
                                    std::uint64_t seed);

}  // namespace omnipitch

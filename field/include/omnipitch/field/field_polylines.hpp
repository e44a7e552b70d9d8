#pragma once
// The field's lines as polylines of field points: what plots, overlays and point samplers
// draw or walk along.

#include <Eigen/Core>

#include <vector>

#include "omnipitch/field/field_model.hpp"

namespace omnipitch {

/// The field's lines along their centerlines as polylines of field points, in pieces at
/// most `step_m` long (arcs in at least 64); a mark (a spot) as its lone center point.
std::vector<std::vector<Eigen::Vector2d>> fieldPolylines(const FieldModel& field, double step_m);

}  // namespace omnipitch

#include "omnipitch/field/field_polylines.hpp"

#include <algorithm>
#include <cmath>
#include <variant>

namespace omnipitch {

std::vector<std::vector<Eigen::Vector2d>> fieldPolylines(const FieldModel& field, double step_m) {
  std::vector<std::vector<Eigen::Vector2d>> out;
  for (const LineElement& e : field.elements()) {
    std::vector<Eigen::Vector2d>& line = out.emplace_back();
    if (const auto* s = std::get_if<Segment>(&e.shape)) {
      const int n = std::max(1, static_cast<int>(std::ceil((s->b - s->a).norm() / step_m)));
      for (int i = 0; i <= n; ++i) line.push_back(s->a + (s->b - s->a) * (double(i) / n));
    } else if (const auto* a = std::get_if<Arc>(&e.shape)) {
      const int n =
          std::max(64, static_cast<int>(std::ceil(std::abs(a->sweep_rad) * a->radius_m / step_m)));
      for (int i = 0; i <= n; ++i) {
        const double phi = a->start_rad + a->sweep_rad * i / n;
        line.push_back(a->center + a->radius_m * Eigen::Vector2d(std::cos(phi), std::sin(phi)));
      }
    } else {
      line.push_back(std::get<Disk>(e.shape).center);
    }
  }
  return out;
}

}  // namespace omnipitch

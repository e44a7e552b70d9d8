#include "omnipitch/localizer/line_hypotheses.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <variant>

#include "omnipitch/common/error.hpp"
#include "omnipitch/common/units.hpp"

namespace omnipitch {
namespace {

// A model line along one axis: its offset across the axis and its extent along it.
struct AxisLine {
  double offset;
  double from, to;
};

// The model's straight lines along the field's x axis (axis 0) or y axis (axis 1).
std::vector<AxisLine> modelLines(const FieldModel& model, int axis) {
  std::vector<AxisLine> out;
  const int across = 1 - axis;
  for (const LineElement& e : model.elements()) {
    const auto* s = std::get_if<Segment>(&e.shape);
    if (s == nullptr || std::abs(s->a[across] - s->b[across]) > 1e-9) continue;
    out.push_back(
        {s->a[across], std::min(s->a[axis], s->b[axis]), std::max(s->a[axis], s->b[axis])});
  }
  return out;
}

// The vote over (t_x, t_y): strips are added to two difference arrays, one along the rows
// of cells (strips along x) and one down the columns (strips along y), summed once at the
// end. Both are row-major, so the sum is one pass over the rows.
class Vote {
 public:
  Vote(double half_x, double half_y, double bin)
      : half_x_(half_x),
        half_y_(half_y),
        bin_(bin),
        nx_(static_cast<int>(std::ceil(2 * half_x / bin))),
        ny_(static_cast<int>(std::ceil(2 * half_y / bin))),
        rows_(static_cast<std::size_t>(nx_ + 1) * static_cast<std::size_t>(ny_), 0.0f),
        cols_(static_cast<std::size_t>(ny_ + 1) * static_cast<std::size_t>(nx_), 0.0f) {}

  // Along x (axis 0): t_y in [across0, across1], t_x in [along0, along1]; along y the
  // other way round.
  void strip(int axis, double across0, double across1, double along0, double along1, float w) {
    const int n_across = axis == 0 ? ny_ : nx_, n_along = axis == 0 ? nx_ : ny_;
    const double h_across = axis == 0 ? half_y_ : half_x_, h_along = axis == 0 ? half_x_ : half_y_;
    const int a0 = std::max(0, cell(across0, h_across)),
              a1 = std::min(n_across - 1, cell(across1, h_across));
    const int b0 = std::max(0, cell(along0, h_along)),
              b1 = std::min(n_along - 1, cell(along1, h_along));
    if (a0 > a1 || b0 > b1) return;
    for (int a = a0; a <= a1; ++a) {
      if (axis == 0) {
        const std::size_t row = static_cast<std::size_t>(a) * static_cast<std::size_t>(nx_ + 1);
        rows_[row + static_cast<std::size_t>(b0)] += w;
        rows_[row + static_cast<std::size_t>(b1) + 1] -= w;
      } else {
        cols_[index(a, b0)] += w;
        cols_[index(a, b1 + 1)] -= w;
      }
    }
  }

  // The summed vote, row-major (t_y rows, t_x columns).
  std::vector<float> total() const {
    std::vector<float> v(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_));
    std::vector<float> down(static_cast<std::size_t>(nx_), 0.0f);  // the columns' running sums
    for (int y = 0; y < ny_; ++y) {
      const float* row = &rows_[static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_ + 1)];
      float run = 0.0f;
      for (int x = 0; x < nx_; ++x) {
        run += row[x];
        down[static_cast<std::size_t>(x)] += cols_[index(x, y)];
        v[index(x, y)] = run + down[static_cast<std::size_t>(x)];
      }
    }
    return v;
  }

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) +
           static_cast<std::size_t>(x);
  }
  Eigen::Vector2d center(double x, double y) const {
    return {(x + 0.5) * bin_ - half_x_, (y + 0.5) * bin_ - half_y_};
  }

 private:
  int cell(double t, double half) const { return static_cast<int>(std::floor((t + half) / bin_)); }

  double half_x_, half_y_, bin_;
  int nx_, ny_;
  std::vector<float> rows_;  // ny rows of nx + 1
  std::vector<float> cols_;  // ny + 1 rows of nx
};

// The largest vote and the first cell that holds it in row-major order, as
// std::max_element finds it. Each row's maximum is kept, so that after a peak's
// neighbourhood is cleared only its rows are searched again.
class Peaks {
 public:
  Peaks(const std::vector<float>& total, int nx, int ny)
      : total_(total), nx_(static_cast<std::size_t>(nx)), row_max_(static_cast<std::size_t>(ny)) {
    for (int y = 0; y < ny; ++y) update(y);
  }
  // Row `y` of the vote changed.
  void update(int y) {
    const float* row = rowStart(static_cast<std::size_t>(y));
    row_max_[static_cast<std::size_t>(y)] = *std::max_element(row, row + nx_);
  }
  float value() const { return *std::max_element(row_max_.begin(), row_max_.end()); }
  std::size_t index() const {
    const std::size_t y = static_cast<std::size_t>(
        std::max_element(row_max_.begin(), row_max_.end()) - row_max_.begin());
    const float* row = rowStart(y);
    return y * nx_ + static_cast<std::size_t>(std::find(row, row + nx_, row_max_[y]) - row);
  }

 private:
  const float* rowStart(std::size_t y) const { return total_.data() + y * nx_; }

  const std::vector<float>& total_;
  std::size_t nx_;
  std::vector<float> row_max_;
};

}  // namespace

void LineHypothesisOptions::check() const {
  std::ostringstream s;
  if (!(angle_tolerance_deg > 0 && angle_tolerance_deg < 45))
    s << "'angle_tolerance_deg' = " << angle_tolerance_deg << ": expected (0, 45)";
  else if (!(bin_m > 0))
    s << "'bin_m' = " << bin_m << ": expected > 0";
  else if (!(match_m >= 0))
    s << "'match_m' = " << match_m << ": expected >= 0";
  else if (peaks_per_heading < 1)
    s << "'peaks_per_heading' = " << peaks_per_heading << ": expected >= 1";
  else if (!(min_peak_separation_m >= 0))
    s << "'min_peak_separation_m' = " << min_peak_separation_m << ": expected >= 0";
  if (!s.str().empty()) throw InputError("line hypothesis option " + s.str());
}

std::vector<Pose2> lineHypotheses(const std::vector<HoughSegment>& kept,
                                  const PrincipalAngles& principal, const FieldModel& model,
                                  const LineHypothesisOptions& options) {
  options.check();
  std::vector<Pose2> out;
  if (!principal.ok) return out;
  const FieldSpec& f = model.spec();
  // The robot stands on the field or its border.
  const double half_x = f.length_m / 2 + f.border_m + options.match_m;
  const double half_y = f.width_m / 2 + f.border_m + options.match_m;
  const std::vector<AxisLine> lines[2] = {modelLines(model, 0), modelLines(model, 1)};
  const double tol = std::sin(options.angle_tolerance_deg * kRadPerDeg);
  const double m = options.match_m;
  for (const double quarter : {0.0, M_PI / 2}) {
    // The heading that turns the principal direction onto the field's x or y axis.
    const double theta = wrapAngle(quarter - principal.angle_rad);
    const PointMap rotation(Pose2(0.0, 0.0, theta));
    Vote vote(half_x, half_y, options.bin_m);
    for (const HoughSegment& s : kept) {
      const Eigen::Vector2d a = rotation(s.floor.a_m), b = rotation(s.floor.b_m);
      const Eigen::Vector2d d = (b - a) / s.length_m;
      for (int axis = 0; axis < 2; ++axis) {
        const int across = 1 - axis;
        if (std::abs(d[across]) > tol) continue;
        const double seen = 0.5 * (a[across] + b[across]);
        const double lo = std::min(a[axis], b[axis]), hi = std::max(a[axis], b[axis]);
        for (const AxisLine& l : lines[axis]) {
          vote.strip(axis, l.offset - seen - m, l.offset - seen + m, l.from - lo - m, l.to - hi + m,
                     static_cast<float>(s.length_m));
        }
      }
    }
    std::vector<float> total = vote.total();
    Peaks peaks(total, vote.nx(), vote.ny());
    const int sep = static_cast<int>(std::ceil(options.min_peak_separation_m / options.bin_m));
    for (int k = 0; k < options.peaks_per_heading; ++k) {
      const float peak = peaks.value();
      if (peak <= 0.0f) break;
      const std::size_t at = peaks.index();
      const int px = static_cast<int>(at % static_cast<std::size_t>(vote.nx()));
      const int py = static_cast<int>(at / static_cast<std::size_t>(vote.nx()));
      // The middle of the peak's plateau (strips agree over a match-wide area).
      double sx = 0, sy = 0, n = 0;
      for (int y = std::max(0, py - sep); y <= std::min(vote.ny() - 1, py + sep); ++y) {
        for (int x = std::max(0, px - sep); x <= std::min(vote.nx() - 1, px + sep); ++x) {
          if (total[vote.index(x, y)] >= peak) {
            sx += x;
            sy += y;
            n += 1;
          }
        }
      }
      const Eigen::Vector2d t = vote.center(sx / n, sy / n);
      out.emplace_back(t.x(), t.y(), theta);
      for (int y = std::max(0, py - sep); y <= std::min(vote.ny() - 1, py + sep); ++y) {
        for (int x = std::max(0, px - sep); x <= std::min(vote.nx() - 1, px + sep); ++x)
          total[vote.index(x, y)] = 0.0f;
        peaks.update(y);
      }
    }
  }
  return out;
}

}  // namespace omnipitch

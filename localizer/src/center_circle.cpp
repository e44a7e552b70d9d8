#include "omnipitch/localizer/center_circle.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace omnipitch {

void CenterCircleOptions::check() const {
  std::ostringstream s;
  if (!(radius_m > 0))
    s << "'radius_m' = " << radius_m << ": expected > 0";
  else if (!(radius_tolerance_m > 0))
    s << "'radius_tolerance_m' = " << radius_tolerance_m << ": expected > 0";
  else if (!(min_normal_angle_deg >= 0 && min_normal_angle_deg < 90))
    s << "'min_normal_angle_deg' = " << min_normal_angle_deg << ": expected [0, 90)";
  else if (!(vote_radius_m > 0))
    s << "'vote_radius_m' = " << vote_radius_m << ": expected > 0";
  else if (min_votes < 1)
    s << "'min_votes' = " << min_votes << ": expected >= 1";
  if (!s.str().empty()) throw std::invalid_argument("center circle option " + s.str());
}

CenterCircle findCenterCircle(const std::vector<HoughSegment>& kept, const LineSegments& image,
                              const CenterCircleOptions& options) {
  options.check();
  CenterCircle out;
  const double min_sin = std::sin(options.min_normal_angle_deg * M_PI / 180.0);
  // Candidates and the pair of kept segments that made each.
  std::vector<std::pair<std::size_t, std::size_t>> makers;
  for (std::size_t i = 0; i + 1 < kept.size(); ++i) {
    for (std::size_t j = i + 1;
         j < kept.size() && j <= i + static_cast<std::size_t>(options.max_pair_gap); ++j) {
      const ImageSegment& s1 =
          image.segments[static_cast<std::size_t>(kept[i].floor.image_segment)];
      const ImageSegment& s2 =
          image.segments[static_cast<std::size_t>(kept[j].floor.image_segment)];
      // Neighbours: pieces of one chain that follow each other (kept segments stay in
      // chain order; a piece the noise filter dropped may lie between them).
      if (s1.chain != s2.chain || s2.first < s1.last) break;
      const FloorSegment& f1 = kept[i].floor;
      const FloorSegment& f2 = kept[j].floor;
      const Eigen::Vector2d m1 = 0.5 * (f1.a_m + f1.b_m), m2 = 0.5 * (f2.a_m + f2.b_m);
      const Eigen::Vector2d d1 = (f1.b_m - f1.a_m).normalized(),
                            d2 = (f2.b_m - f2.a_m).normalized();
      // Normals n = (-d.y, d.x); solve m1 + t1 n1 = m2 + t2 n2.
      const Eigen::Vector2d n1(-d1.y(), d1.x()), n2(-d2.y(), d2.x());
      const double cross = n1.x() * n2.y() - n1.y() * n2.x();
      if (std::abs(cross) < min_sin) continue;
      const Eigen::Vector2d dm = m2 - m1;
      const double t1 = (dm.x() * n2.y() - dm.y() * n2.x()) / cross;
      const Eigen::Vector2d c = m1 + t1 * n1;
      if (std::abs((c - m1).norm() - options.radius_m) > options.radius_tolerance_m) continue;
      if (std::abs((c - m2).norm() - options.radius_m) > options.radius_tolerance_m) continue;
      out.candidates.push_back(c);
      makers.emplace_back(i, j);
    }
  }

  // Voting: the candidate with the most candidates within the vote radius.
  int best = -1, best_votes = 0;
  const double r2 = options.vote_radius_m * options.vote_radius_m;
  for (std::size_t i = 0; i < out.candidates.size(); ++i) {
    int votes = 0;
    for (const Eigen::Vector2d& c : out.candidates)
      votes += (c - out.candidates[i]).squaredNorm() <= r2 ? 1 : 0;
    if (votes > best_votes) {
      best_votes = votes;
      best = static_cast<int>(i);
    }
  }
  if (best < 0) return out;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> points;
  for (std::size_t i = 0; i < out.candidates.size(); ++i) {
    if ((out.candidates[i] - out.candidates[static_cast<std::size_t>(best)]).squaredNorm() > r2)
      continue;
    mean += out.candidates[i];
    for (const std::size_t k : {makers[i].first, makers[i].second}) {
      points.push_back(kept[k].floor.a_m);
      points.push_back(kept[k].floor.b_m);
    }
  }
  out.votes = best_votes;
  out.center_m = mean / best_votes;
  out.ok = best_votes >= options.min_votes;

  if (options.refine && out.ok) {
    // Gauss-Newton on sum (|p - c| - R)^2 over the voters' end points.
    Eigen::Vector2d c = out.center_m;
    for (int it = 0; it < 10; ++it) {
      Eigen::Matrix2d jtj = Eigen::Matrix2d::Zero();
      Eigen::Vector2d jtr = Eigen::Vector2d::Zero();
      for (const Eigen::Vector2d& p : points) {
        const Eigen::Vector2d d = c - p;
        const double n = d.norm();
        if (n < 1e-9) continue;
        const Eigen::Vector2d j = d / n;
        jtj += j * j.transpose();
        jtr += j * (n - options.radius_m);
      }
      const Eigen::Vector2d step = jtj.ldlt().solve(-jtr);
      if (!step.allFinite()) break;
      c += step;
      if (step.norm() < 1e-9) break;
    }
    double ss = 0.0;
    for (const Eigen::Vector2d& p : points) ss += std::pow((p - c).norm() - options.radius_m, 2);
    out.fit_rms_m = std::sqrt(ss / static_cast<double>(points.size()));
    // Keep the refinement only if it stays within the cluster it came from.
    if ((c - out.center_m).norm() <= options.vote_radius_m) out.center_m = c;
  }
  return out;
}

}  // namespace omnipitch

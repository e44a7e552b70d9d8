#include "omnipitch/localizer/center_circle.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <sstream>

#include "omnipitch/common/error.hpp"
#include "omnipitch/common/units.hpp"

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
  else if (min_cluster_votes < 1 || min_cluster_votes > min_votes)
    s << "'min_cluster_votes' = " << min_cluster_votes << ": expected [1, min_votes]";
  else if (max_clusters < 1)
    s << "'max_clusters' = " << max_clusters << ": expected >= 1";
  if (!s.str().empty()) throw InputError("center circle option " + s.str());
}

namespace {

// Gauss-Newton on sum (|p - c| - R)^2 over the voters' end points, kept only if it stays
// within the cluster it came from.
void refineCenter(const std::vector<Eigen::Vector2d>& points, const CenterCircleOptions& options,
                  CircleCluster* cluster) {
  Eigen::Vector2d c = cluster->center_m;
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
  cluster->fit_rms_m = std::sqrt(ss / static_cast<double>(points.size()));
  if ((c - cluster->center_m).norm() <= options.vote_radius_m) cluster->center_m = c;
}

}  // namespace

CenterCircle findCenterCircle(const std::vector<HoughSegment>& kept, const LineSegments& image,
                              const CenterCircleOptions& options) {
  options.check();
  CenterCircle out;
  const double min_sin = std::sin(options.min_normal_angle_deg * kRadPerDeg);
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

  // Voting: the candidate with the most candidates within the vote radius wins; its
  // cluster is set aside and the vote repeats on the rest for the next hypothesis.
  const double r2 = options.vote_radius_m * options.vote_radius_m;
  std::vector<bool> used(out.candidates.size(), false);
  while (static_cast<int>(out.clusters.size()) < options.max_clusters) {
    int best = -1, best_votes = 0;
    for (std::size_t i = 0; i < out.candidates.size(); ++i) {
      if (used[i]) continue;
      int votes = 0;
      for (std::size_t k = 0; k < out.candidates.size(); ++k)
        votes += !used[k] && (out.candidates[k] - out.candidates[i]).squaredNorm() <= r2 ? 1 : 0;
      if (votes > best_votes) {
        best_votes = votes;
        best = static_cast<int>(i);
      }
    }
    if (best < 0 || best_votes < options.min_cluster_votes) break;
    const Eigen::Vector2d seed = out.candidates[static_cast<std::size_t>(best)];
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    std::vector<Eigen::Vector2d> points;
    for (std::size_t i = 0; i < out.candidates.size(); ++i) {
      if (used[i] || (out.candidates[i] - seed).squaredNorm() > r2) continue;
      used[i] = true;
      mean += out.candidates[i];
      for (const std::size_t k : {makers[i].first, makers[i].second}) {
        points.push_back(kept[k].floor.a_m);
        points.push_back(kept[k].floor.b_m);
      }
    }
    CircleCluster cluster;
    cluster.votes = best_votes;
    cluster.center_m = mean / best_votes;
    if (options.refine) refineCenter(points, options, &cluster);
    out.clusters.push_back(cluster);
  }
  if (!out.clusters.empty()) {
    out.center_m = out.clusters.front().center_m;
    out.votes = out.clusters.front().votes;
    out.fit_rms_m = out.clusters.front().fit_rms_m;
  }
  out.ok = out.votes >= options.min_votes;
  return out;
}

}  // namespace omnipitch

#include "sample_tables.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <utility>

namespace omnipitch {

int cubeFace(const Eigen::Vector3f& d, float* s, float* t) {
  const Eigen::Vector3f a = d.cwiseAbs();
  int axis = 0;
  if (a.y() >= a.x() && a.y() >= a.z())
    axis = 1;
  else if (a.z() >= a.x() && a.z() >= a.y())
    axis = 2;
  const bool negative = d[axis] < 0;
  const float ma = a[axis];
  float sc = 0, tc = 0;
  switch (2 * axis + (negative ? 1 : 0)) {
    case 0:
      sc = -d.z();
      tc = -d.y();
      break;
    case 1:
      sc = d.z();
      tc = -d.y();
      break;
    case 2:
      sc = d.x();
      tc = d.z();
      break;
    case 3:
      sc = d.x();
      tc = -d.z();
      break;
    case 4:
      sc = d.x();
      tc = -d.y();
      break;
    default:
      sc = -d.x();
      tc = -d.y();
      break;
  }
  *s = 0.5f * (sc / ma + 1.0f);
  *t = 0.5f * (tc / ma + 1.0f);
  return 2 * axis + (negative ? 1 : 0);
}

SampleTables::SampleTables(const CameraModel& camera, int supersample, int face_px)
    : width_(camera.width() * supersample),
      height_(camera.height() * supersample),
      rays_(static_cast<std::size_t>(width_) * height_ * 4, 0.0f),
      floor_(static_cast<std::size_t>(width_) * height_ * 4, 0.0f) {
  const int sw = width_, sh = height_, ss = supersample;
  // Per sample, rows in OpenCV order: its ray, and where the ray meets the floor.
  std::vector<float>& ray_table = rays_;
  std::vector<Eigen::Vector2d> floor_points(static_cast<std::size_t>(sw) * sh);
  std::vector<float> floor_dist(static_cast<std::size_t>(sw) * sh, -1.0f);
  std::array<std::array<float, 4>, 6> box;
  for (auto& b : box) b = {1e9f, 1e9f, -1e9f, -1e9f};
  const Eigen::Vector3d viewpoint = camera.viewpoint();
  // The warp's disk (kWarpDiskVertex): around the image center, out to the farthest
  // sample that sees the mirror, one sample more.
  disk_center_ = (camera.center().array() + 0.5) * ss;
  disk_radius_ = 0.0;
  for (int j = 0; j < sh; ++j) {
    for (int i = 0; i < sw; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * sw + i;
      const Eigen::Vector2d px((i + 0.5) / ss - 0.5, (j + 0.5) / ss - 0.5);
      const std::optional<Ray> ray = camera.backProject(px);
      if (!ray) continue;
      disk_radius_ =
          std::max(disk_radius_, (Eigen::Vector2d(i + 0.5, j + 0.5) - disk_center_).norm() + 1.0);
      const Eigen::Vector3f d = ray->direction.cast<float>();
      ray_table[4 * k + 0] = d.x();
      ray_table[4 * k + 1] = d.y();
      ray_table[4 * k + 2] = d.z();
      ray_table[4 * k + 3] = 1.0f;
      if (ray->direction.z() < 0.0) {  // exact floor hit, also for a non-ideal mounting
        const Eigen::Vector3d hit =
            ray->origin - ray->origin.z() / ray->direction.z() * ray->direction;
        floor_points[k] = hit.head<2>();
        floor_dist[k] = static_cast<float>((hit - viewpoint).norm());
      }
      float s = 0, t = 0;
      auto& b = box[static_cast<std::size_t>(cubeFace(d, &s, &t))];
      b = {std::min(b[0], s), std::min(b[1], t), std::max(b[2], s), std::max(b[3], t)};
    }
  }
  // The floor table: point, distance, and the sample's footprint on the floor (the
  // largest step to a neighbouring sample that also sees the floor).
  std::vector<float>& floor_table = floor_;
  for (int j = 0; j < sh; ++j) {
    for (int i = 0; i < sw; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * sw + i;
      if (floor_dist[k] < 0) continue;
      double footprint = 0.0;
      for (const auto& [di, dj] :
           {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
        const int ni = i + di, nj = j + dj;
        if (ni < 0 || nj < 0 || ni >= sw || nj >= sh) continue;
        const std::size_t n = static_cast<std::size_t>(nj) * sw + ni;
        if (floor_dist[n] >= 0)
          footprint = std::max(footprint, (floor_points[n] - floor_points[k]).norm());
      }
      floor_table[4 * k + 0] = static_cast<float>(floor_points[k].x());
      floor_table[4 * k + 1] = static_cast<float>(floor_points[k].y());
      floor_table[4 * k + 2] = floor_dist[k];
      floor_table[4 * k + 3] = static_cast<float>(footprint);
    }
  }
  for (int f = 0; f < 6; ++f) {
    const auto& b = box[static_cast<std::size_t>(f)];
    FaceUse& u = faces_[static_cast<std::size_t>(f)];
    u.used = b[0] <= b[2];
    if (!u.used) continue;
    u.x0 = std::max(0, static_cast<int>(std::floor(b[0] * face_px)) - kMarginTexels);
    u.y0 = std::max(0, static_cast<int>(std::floor(b[1] * face_px)) - kMarginTexels);
    u.x1 = std::min(face_px, static_cast<int>(std::ceil(b[2] * face_px)) + kMarginTexels);
    u.y1 = std::min(face_px, static_cast<int>(std::ceil(b[3] * face_px)) + kMarginTexels);
  }
}

}  // namespace omnipitch

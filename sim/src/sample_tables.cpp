#include "sample_tables.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <utility>

namespace omnipitch {

const std::array<CubeFaceAxes, 6>& cubeFaceAxes(bool fitted) {
  // right = axis x up, as glm::lookAt's camera x (CubePass draws each face so).
  const auto faces = [](const std::array<Eigen::Vector3f, 6>& ups) {
    const Eigen::Vector3f x = Eigen::Vector3f::UnitX(), y = Eigen::Vector3f::UnitY(),
                          z = Eigen::Vector3f::UnitZ();
    const std::array<Eigen::Vector3f, 6> axes = {x, -x, y, -y, z, -z};
    std::array<CubeFaceAxes, 6> out;
    for (std::size_t f = 0; f < 6; ++f) out[f] = {axes[f], axes[f].cross(ups[f]), ups[f]};
    return out;
  };
  const Eigen::Vector3f y = Eigen::Vector3f::UnitY(), z = Eigen::Vector3f::UnitZ();
  static const std::array<CubeFaceAxes, 6> cube_map = faces({-y, -y, z, -z, -y, -y});
  static const std::array<CubeFaceAxes, 6> elevation_rows = faces({z, z, z, z, y, y});
  return fitted ? elevation_rows : cube_map;
}

int cubeFace(const Eigen::Vector3f& d, bool fitted, float* s, float* t) {
  const Eigen::Vector3f a = d.cwiseAbs();
  int axis = 0;
  if (a.y() >= a.x() && a.y() >= a.z())
    axis = 1;
  else if (a.z() >= a.x() && a.z() >= a.y())
    axis = 2;
  const int face = 2 * axis + (d[axis] < 0 ? 1 : 0);
  const CubeFaceAxes& f = cubeFaceAxes(fitted)[static_cast<std::size_t>(face)];
  const float ma = a[axis];
  *s = 0.5f * (d.dot(f.right) / ma + 1.0f);
  *t = 0.5f * (d.dot(f.up) / ma + 1.0f);
  return face;
}

SampleTables::SampleTables(const CameraModel& camera, int supersample, int face_px, bool fitted)
    : width_(camera.width() * supersample),
      height_(camera.height() * supersample),
      fitted_(fitted),
      rays_(static_cast<std::size_t>(width_) * height_ * 4, 0.0f),
      floor_(static_cast<std::size_t>(width_) * height_ * 4, 0.0f) {
  const int sw = width_, sh = height_, ss = supersample;
  // Per sample, rows in OpenCV order: its ray, and where the ray meets the floor.
  std::vector<float>& ray_table = rays_;
  std::vector<Eigen::Vector2d> floor_points(static_cast<std::size_t>(sw) * sh);
  std::vector<float> floor_dist(static_cast<std::size_t>(sw) * sh, -1.0f);
  // Each sample's face (-1: no mirror) and where on it, for the faces' sizes and rectangles.
  std::vector<int> face_of(static_cast<std::size_t>(sw) * sh, -1);
  std::vector<Eigen::Vector2f> face_st(static_cast<std::size_t>(sw) * sh);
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
      face_of[k] = cubeFace(d, fitted, &s, &t);
      face_st[k] = {s, t};
      auto& b = box[static_cast<std::size_t>(face_of[k])];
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
  // Each face's finest steps along s and t: per sample whose right and lower neighbours
  // fall on its face too, the larger of the two steps along each (an image ring crosses
  // the face's axes at any angle; one of the two steps follows each axis; a sample at the
  // rim with one neighbour left would take its radial step for the azimuth's), the
  // smallest of those over the face.
  std::array<Eigen::Vector2f, 6> finest;
  finest.fill(Eigen::Vector2f::Ones());
  for (int j = 0; fitted && j + 1 < sh; ++j) {
    for (int i = 0; i + 1 < sw; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * sw + i;
      const std::size_t right = k + 1, below = k + static_cast<std::size_t>(sw);
      const int f = face_of[k];
      if (f < 0 || face_of[right] != f || face_of[below] != f) continue;
      const Eigen::Vector2f step = (face_st[right] - face_st[k])
                                       .cwiseAbs()
                                       .cwiseMax((face_st[below] - face_st[k]).cwiseAbs());
      Eigen::Vector2f& m = finest[static_cast<std::size_t>(f)];
      m = m.cwiseMin(step.cwiseMax(1e-6f));
    }
  }
  constexpr double kStepTexels = 64.0;
  const auto texels = [&](float finest_step) {
    if (!fitted) return face_px;
    const double need = kStepTexels * std::ceil(1.0 / finest_step / kStepTexels);
    return static_cast<int>(std::min<double>(face_px, std::max(kStepTexels, need)));
  };
  for (int f = 0; f < 6; ++f) {
    const auto& b = box[static_cast<std::size_t>(f)];
    FaceUse& u = faces_[static_cast<std::size_t>(f)];
    u.used = b[0] <= b[2];
    if (!u.used) continue;
    u.width = texels(finest[static_cast<std::size_t>(f)].x());
    u.height = texels(finest[static_cast<std::size_t>(f)].y());
    layer_width_ = std::max(layer_width_, u.width);
    layer_height_ = std::max(layer_height_, u.height);
    u.x0 = std::max(0, static_cast<int>(std::floor(b[0] * u.width)) - kMarginTexels);
    u.y0 = std::max(0, static_cast<int>(std::floor(b[1] * u.height)) - kMarginTexels);
    u.x1 = std::min(u.width, static_cast<int>(std::ceil(b[2] * u.width)) + kMarginTexels);
    u.y1 = std::min(u.height, static_cast<int>(std::ceil(b[3] * u.height)) + kMarginTexels);
  }
  // A camera whose samples see no mirror still gets layers GL can make (nothing drawn).
  layer_width_ = std::max(layer_width_, static_cast<int>(kStepTexels));
  layer_height_ = std::max(layer_height_, static_cast<int>(kStepTexels));
}

}  // namespace omnipitch

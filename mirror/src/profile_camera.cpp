#include "omnipitch/mirror/profile_camera.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/common/units.hpp"

namespace omnipitch {
namespace {

// Rows of a profile without a closed form, out to this share beyond the rim (Newton's
// steps may look past it).
constexpr int kTableRows = 4096;
constexpr double kTableReach = 1.1;
constexpr int kMaxSolveSteps = 200;
constexpr double kSolveToleranceM = 1e-15;
// Slack on the rim tests so that a pixel exactly on the rim survives a round trip.
constexpr double kRimSlack = 1e-12;

[[noreturn]] void badField(const std::string& field, double value, const char* expected) {
  std::ostringstream s;
  s << "field '" << field << "' = " << value << ": expected " << expected;
  throw InputError(s.str());
}

void positiveField(const std::string& field, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) badField(field, value, "a finite number > 0");
}

const char* const kShapes[] = {"hyperbolic",  "parabolic",           "spherical", "conical",
                               "equiangular", "constant_resolution", "table"};

// Reflects the unit direction `u` about the surface of slope `s` (dh/dr), in the (r, z) plane.
Eigen::Vector2d reflect(const Eigen::Vector2d& u, double s) {
  const Eigen::Vector2d n = Eigen::Vector2d(-s, 1.0).normalized();
  return u - 2.0 * u.dot(n) * n;
}

// The slope a designed mirror needs at (r, h): the one that sends the camera's ray through
// the point to the floor point at metres_per_px times its image radius.
double constantResolutionSlope(const ProfileCameraSpec& c, double r, double h) {
  // Robot-frame heights: the vertex at vertex_height_m; the pinhole vertex_distance_m below.
  const Eigen::Vector2d p(r, c.vertex_height_m + h);
  Eigen::Vector2d u;
  double radius_px;
  if (c.orthographic) {
    u = {0.0, 1.0};
    radius_px = c.px_per_m * r;
  } else {
    const Eigen::Vector2d from_pinhole(r, c.vertex_distance_m + h);
    u = from_pinhole.normalized();
    radius_px = c.focal_px * r / from_pinhole.y();
  }
  const Eigen::Vector2d floor(c.profile.metres_per_px * radius_px, 0.0);
  const Eigen::Vector2d o = (floor - p).normalized();
  const Eigen::Vector2d n = u - o;  // the normal bisects the reversed ray and the reflection
  return -n.x() / n.y();
}

}  // namespace

void ProfileCameraSpec::check() const {
  const MirrorProfileSpec& p = profile;
  if (std::find(std::begin(kShapes), std::end(kShapes), p.shape) == std::end(kShapes))
    throw InputError("field 'profile.shape' = \"" + p.shape +
                     "\": expected hyperbolic, parabolic, spherical, conical, equiangular, "
                     "constant_resolution or table");
  positiveField("rim_radius_m", rim_radius_m);
  positiveField("vertex_height_m", vertex_height_m);
  if (p.shape == "hyperbolic") {
    positiveField("profile.a_m", p.a_m);
    positiveField("profile.b_m", p.b_m);
  } else if (p.shape == "parabolic") {
    positiveField("profile.p_m", p.p_m);
  } else if (p.shape == "spherical") {
    positiveField("profile.radius_m", p.radius_m);
    if (!(p.radius_m > rim_radius_m))
      badField("profile.radius_m", p.radius_m, "more than rim_radius_m");
  } else if (p.shape == "conical") {
    if (!(p.half_angle_rad > 0.0 && p.half_angle_rad < M_PI / 2))
      badField("profile.half_angle_deg", p.half_angle_rad * kDegPerRad, "0 < angle < 90");
  } else if (p.shape == "equiangular") {
    if (!(p.gain > 0.0 && p.gain <= 50.0)) badField("profile.gain", p.gain, "0 < gain <= 50");
    if (orthographic)
      throw InputError(
          "field 'projection': the equiangular shape is defined about a pinhole (perspective)");
  } else if (p.shape == "constant_resolution") {
    positiveField("profile.metres_per_px", p.metres_per_px);
  } else {
    if (p.rows.size() < 3)
      badField("profile.rows", static_cast<double>(p.rows.size()), "at least 3 rows [r, h]");
    if (!(p.rows[0].x() == 0.0 && p.rows[0].y() == 0.0))
      throw InputError("field 'profile.rows': the first row must be [0, 0] (the vertex)");
    for (std::size_t i = 1; i < p.rows.size(); ++i) {
      if (!(p.rows[i].x() > p.rows[i - 1].x()) || !std::isfinite(p.rows[i].y()))
        badField("profile.rows[" + std::to_string(i) + "].r", p.rows[i].x(),
                 "ascending radii, finite heights");
    }
    if (!(p.rows.back().x() >= rim_radius_m))
      badField("profile.rows", p.rows.back().x(), "rows out to rim_radius_m at least");
  }
  if (orthographic) {
    positiveField("px_per_m", px_per_m);
  } else {
    positiveField("focal_px", focal_px);
    positiveField("vertex_distance_m", vertex_distance_m);
    if (!(vertex_distance_m < vertex_height_m))
      badField("vertex_distance_m", vertex_distance_m,
               "less than vertex_height_m (the pinhole above the floor)");
  }
  if (width <= 0 || width > 16384) badField("width", width, "a pixel count 1 .. 16384");
  if (height <= 0 || height > 16384) badField("height", height, "a pixel count 1 .. 16384");
  if (!(cx >= -0.5 && cx <= width - 0.5)) badField("cx", cx, "a column inside the image");
  if (!(cy >= -0.5 && cy <= height - 0.5)) badField("cy", cy, "a row inside the image");
}

ProfileCameraSpec profileCameraSpecFromJson(const nlohmann::json& json, const std::string& source) {
  JsonObjectReader r(json, source);
  ProfileCameraSpec s;
  s.name = r.string("name", "");
  {
    JsonObjectReader p = r.object("profile");
    MirrorProfileSpec& m = s.profile;
    m.shape = p.string("shape");
    if (std::find(std::begin(kShapes), std::end(kShapes), m.shape) == std::end(kShapes))
      p.fail("shape",
             "expected hyperbolic, parabolic, spherical, conical, equiangular, "
             "constant_resolution or table, got \"" +
                 m.shape + "\"");
    if (m.shape == "hyperbolic") {
      m.a_m = p.number("a_m");
      m.b_m = p.number("b_m");
    } else if (m.shape == "parabolic") {
      m.p_m = p.number("p_m");
    } else if (m.shape == "spherical") {
      m.radius_m = p.number("radius_m");
    } else if (m.shape == "conical") {
      m.half_angle_rad = p.number("half_angle_deg") / kDegPerRad;
    } else if (m.shape == "equiangular") {
      m.gain = p.number("gain");
    } else if (m.shape == "constant_resolution") {
      m.metres_per_px = p.number("metres_per_px");
    } else if (m.shape == "table") {
      const nlohmann::json& rows = p.raw("rows");
      if (!rows.is_array()) p.fail("rows", "expected an array of [r, h] rows, metres");
      for (const nlohmann::json& row : rows) {
        if (!row.is_array() || row.size() != 2 || !row[0].is_number() || !row[1].is_number())
          p.fail("rows", "expected rows of two numbers [r, h], metres");
        m.rows.emplace_back(row[0].get<double>(), row[1].get<double>());
      }
    }
    p.finish();
  }
  s.rim_radius_m = r.number("rim_radius_m");
  s.vertex_height_m = r.number("vertex_height_m");
  const std::string projection = r.string("projection", "perspective");
  if (projection != "perspective" && projection != "orthographic")
    r.fail("projection", "expected perspective or orthographic, got \"" + projection + "\"");
  s.orthographic = projection == "orthographic";
  if (s.orthographic) {
    s.px_per_m = r.number("px_per_m");
  } else {
    const MirrorProfileSpec& m = s.profile;
    // A hyperbolic mirror's pinhole belongs at its outer focus unless said otherwise.
    const double focus = m.shape == "hyperbolic" ? m.a_m + std::hypot(m.a_m, m.b_m) : 0.0;
    s.vertex_distance_m =
        focus > 0 ? r.number("vertex_distance_m", focus) : r.number("vertex_distance_m");
    s.focal_px = r.number("focal_px");
  }
  s.cx = r.number("cx");
  s.cy = r.number("cy");
  s.width = r.integer("width");
  s.height = r.integer("height");
  r.finish();
  checkSpec(s, source);
  return s;
}

nlohmann::json toJson(const ProfileCameraSpec& s) {
  const MirrorProfileSpec& m = s.profile;
  nlohmann::json profile = {{"shape", m.shape}};
  if (m.shape == "hyperbolic") {
    profile["a_m"] = m.a_m;
    profile["b_m"] = m.b_m;
  } else if (m.shape == "parabolic") {
    profile["p_m"] = m.p_m;
  } else if (m.shape == "spherical") {
    profile["radius_m"] = m.radius_m;
  } else if (m.shape == "conical") {
    profile["half_angle_deg"] = m.half_angle_rad * kDegPerRad;
  } else if (m.shape == "equiangular") {
    profile["gain"] = m.gain;
  } else if (m.shape == "constant_resolution") {
    profile["metres_per_px"] = m.metres_per_px;
  } else {
    nlohmann::json rows = nlohmann::json::array();
    for (const Eigen::Vector2d& row : m.rows) rows.push_back({row.x(), row.y()});
    profile["rows"] = rows;
  }
  nlohmann::json j = {{"name", s.name},
                      {"profile", profile},
                      {"rim_radius_m", s.rim_radius_m},
                      {"vertex_height_m", s.vertex_height_m},
                      {"projection", s.orthographic ? "orthographic" : "perspective"},
                      {"cx", s.cx},
                      {"cy", s.cy},
                      {"width", s.width},
                      {"height", s.height}};
  if (s.orthographic) {
    j["px_per_m"] = s.px_per_m;
  } else {
    j["vertex_distance_m"] = s.vertex_distance_m;
    j["focal_px"] = s.focal_px;
  }
  return j;
}

MirrorProfile::MirrorProfile(const ProfileCameraSpec& camera) : spec_(camera.profile) {
  const double reach = kTableReach * camera.rim_radius_m;
  std::vector<double> r, h, dh;
  if (spec_.shape == "equiangular") {
    // The polar curve about the pinhole, sampled in its angle out past the rim.
    const double r0 = camera.vertex_distance_m, k = (1.0 + spec_.gain) / 2.0;
    const auto polar = [&](double t) { return r0 * std::pow(std::cos(k * t), -1.0 / k); };
    // The angle that reaches `reach` from the axis: bisection on x(t) = r_p(t) sin t,
    // which grows from 0 while k t < pi / 2.
    double lo = 0.0, hi = (M_PI / 2) / k * (1.0 - 1e-9);
    if (polar(hi) * std::sin(hi) < reach) {
      throw InputError("field 'profile.gain' = " + std::to_string(spec_.gain) +
                       ": this mirror never reaches rim_radius_m");
    }
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (polar(mid) * std::sin(mid) < reach ? lo : hi) = mid;
    }
    for (int i = 0; i < kTableRows; ++i) {
      const double t = hi * i / (kTableRows - 1);
      const double rp = polar(t), drp = rp * std::tan(k * t);
      const double dx = drp * std::sin(t) + rp * std::cos(t);
      const double dz = drp * std::cos(t) - rp * std::sin(t);
      r.push_back(rp * std::sin(t));
      h.push_back(rp * std::cos(t) - r0);
      dh.push_back(dz / dx);
    }
  } else if (spec_.shape == "constant_resolution") {
    // Classical Runge-Kutta on dh/dr from the vertex (slope 0 there, by symmetry).
    const double step = reach / (kTableRows - 1);
    double hv = 0.0;
    for (int i = 0; i < kTableRows; ++i) {
      const double ri = step * i;
      const auto f = [&](double rr, double hh) { return constantResolutionSlope(camera, rr, hh); };
      r.push_back(ri);
      h.push_back(hv);
      dh.push_back(f(ri, hv));
      const double k1 = f(ri, hv), k2 = f(ri + step / 2, hv + step / 2 * k1),
                   k3 = f(ri + step / 2, hv + step / 2 * k2), k4 = f(ri + step, hv + step * k3);
      hv += step / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
  } else if (spec_.shape == "table") {
    // Slopes: 0 at the vertex (a mirror of revolution is flat on its axis), the
    // three-point derivative of unevenly spaced rows inside, one-sided at the end.
    const auto& rows = spec_.rows;
    const std::size_t n = rows.size();
    for (std::size_t i = 0; i < n; ++i) {
      r.push_back(rows[i].x());
      h.push_back(rows[i].y());
      double s = 0.0;
      if (i + 1 == n) {
        s = (rows[i].y() - rows[i - 1].y()) / (rows[i].x() - rows[i - 1].x());
      } else if (i > 0) {
        const double h0 = rows[i].x() - rows[i - 1].x(), h1 = rows[i + 1].x() - rows[i].x();
        const double s0 = (rows[i].y() - rows[i - 1].y()) / h0,
                     s1 = (rows[i + 1].y() - rows[i].y()) / h1;
        s = (h1 * s0 + h0 * s1) / (h0 + h1);
      }
      dh.push_back(s);
    }
  }
  r_ = std::move(r);
  h_ = std::move(h);
  dh_ = std::move(dh);
}

namespace {

// Cubic Hermite interpolation of (r, h, dh) rows at x; `derivative` gives dh/dr instead.
// Past the last row the profile goes on along its last tangent.
double hermite(const std::vector<double>& r, const std::vector<double>& h,
               const std::vector<double>& dh, double x, bool derivative) {
  if (x >= r.back()) return derivative ? dh.back() : h.back() + dh.back() * (x - r.back());
  const std::size_t i =
      x <= r[0] ? 0
                : static_cast<std::size_t>(std::upper_bound(r.begin(), r.end(), x) - r.begin()) - 1;
  const double w = r[i + 1] - r[i], t = (x - r[i]) / w;
  const double t2 = t * t, t3 = t2 * t;
  if (derivative) {
    return ((6 * t2 - 6 * t) * h[i] + (3 * t2 - 4 * t + 1) * w * dh[i] +
            (-6 * t2 + 6 * t) * h[i + 1] + (3 * t2 - 2 * t) * w * dh[i + 1]) /
           w;
  }
  return (2 * t3 - 3 * t2 + 1) * h[i] + (t3 - 2 * t2 + t) * w * dh[i] +
         (-2 * t3 + 3 * t2) * h[i + 1] + (t3 - t2) * w * dh[i + 1];
}

}  // namespace

double MirrorProfile::height(double r) const {
  const MirrorProfileSpec& p = spec_;
  if (!r_.empty()) return hermite(r_, h_, dh_, r, false);
  if (p.shape == "hyperbolic") return p.a_m * std::sqrt(1.0 + r * r / (p.b_m * p.b_m)) - p.a_m;
  if (p.shape == "parabolic") return r * r / (2.0 * p.p_m);
  if (p.shape == "spherical")
    return p.radius_m - std::sqrt(std::max(0.0, p.radius_m * p.radius_m - r * r));
  return r / std::tan(p.half_angle_rad);  // conical
}

double MirrorProfile::slope(double r) const {
  const MirrorProfileSpec& p = spec_;
  if (!r_.empty()) return hermite(r_, h_, dh_, r, true);
  if (p.shape == "hyperbolic")
    return p.a_m * r / (p.b_m * p.b_m * std::sqrt(1.0 + r * r / (p.b_m * p.b_m)));
  if (p.shape == "parabolic") return r / p.p_m;
  if (p.shape == "spherical")
    return r / std::sqrt(std::max(1e-300, p.radius_m * p.radius_m - r * r));
  return 1.0 / std::tan(p.half_angle_rad);  // conical
}

ProfileCamera::ProfileCamera(const ProfileCameraSpec& spec)
    : spec_((spec.check(), spec)), profile_(spec_) {
  const double rim = spec_.rim_radius_m;
  if (spec_.orthographic) {
    rim_radius_px_ = spec_.px_per_m * rim;
  } else {
    rim_radius_px_ = spec_.focal_px * rim / (spec_.vertex_distance_m + profile_.height(rim));
  }
  const std::optional<Trace> at_rim = trace(rim_radius_px_ * (1.0 - 1e-9));
  if (!at_rim)
    throw InputError("field 'profile': the camera's rays do not meet this mirror out to its rim");
  if (!std::isfinite(rim_radius_px_) || !std::isfinite(at_rim->z) ||
      !std::isfinite(at_rim->dir_z) || !std::isfinite(profile_.height(spec_.rim_radius_m)))
    throw InputError("field 'profile': the mirror's surface is not finite out to its rim");
  // The point on the axis nearest to the rays (least squares, each ray weighted by the
  // pixels of its ring): z = sum A.B / sum A.A, A = e_z - d_z d, B = o - (o.d) d.
  double num = 0.0, den = 0.0;
  const double seen = std::min(rim_radius_px_, std::hypot(spec_.width, spec_.height));
  for (double rho = 0.5; rho < seen; rho += 0.5) {
    const std::optional<Trace> t = trace(rho);
    if (!t) continue;
    const Eigen::Vector3d o(t->r, 0.0, t->z), d(t->dir_r, 0.0, t->dir_z);
    const Eigen::Vector3d a = Eigen::Vector3d::UnitZ() - d.z() * d, b = o - o.dot(d) * d;
    num += rho * a.dot(b);
    den += rho * a.dot(a);
  }
  viewpoint_ = {0.0, 0.0, den > 0 ? num / den : spec_.vertex_height_m};
  if (!std::isfinite(viewpoint_.z()))
    throw InputError("field 'profile': the mirror's rays have no finite viewpoint");
}

std::optional<ProfileCamera::Trace> ProfileCamera::trace(double radius_px) const {
  const double rim = spec_.rim_radius_m;
  double r = 0.0;
  Eigen::Vector2d u(0.0, 1.0);
  if (spec_.orthographic) {
    r = radius_px / spec_.px_per_m;
    if (r > rim * (1.0 + kRimSlack)) return std::nullopt;
  } else {
    // r = T (d + h(r)), T = tan of the ray's angle from the axis: F(r) = r - T (d + h(r))
    // is negative on the axis and, for a ray that meets the mirror inside its rim,
    // non-negative at the rim.
    const double t = radius_px / spec_.focal_px, d = spec_.vertex_distance_m;
    const auto f = [&](double x) { return x - t * (d + profile_.height(x)); };
    double lo = 0.0, hi = rim * (1.0 + kRimSlack);
    if (f(hi) < 0.0) return std::nullopt;
    r = std::min(hi, t * d);
    for (int it = 0; it < kMaxSolveSteps && hi - lo > kSolveToleranceM; ++it) {
      const double fr = f(r);
      if (fr == 0.0) break;
      (fr < 0.0 ? lo : hi) = r;
      const double step = fr / (1.0 - t * profile_.slope(r));
      const double next = r - step;
      const bool inside = std::isfinite(next) && next >= lo && next <= hi;
      if (inside && std::abs(step) < kSolveToleranceM) {
        r = next;
        break;
      }
      r = inside ? next : 0.5 * (lo + hi);
    }
    u = Eigen::Vector2d(t, 1.0).normalized();
  }
  const Eigen::Vector2d o = reflect(u, profile_.slope(r));
  return Trace{r, spec_.vertex_height_m + profile_.height(r), o.x(), o.y()};
}

std::optional<Ray> ProfileCamera::backProject(const Eigen::Vector2d& pixel) const {
  if (!inImage(pixel)) return std::nullopt;
  const Eigen::Vector2d offset = pixel - center();
  const double rho = offset.norm();
  if (rho > rim_radius_px_ * (1.0 + kRimSlack)) return std::nullopt;
  const std::optional<Trace> t = trace(rho);
  if (!t) return std::nullopt;
  const Eigen::Vector2d e = rho > 0.0 ? Eigen::Vector2d(offset / rho) : Eigen::Vector2d(1.0, 0.0);
  return Ray{{t->r * e.x(), t->r * e.y(), t->z},
             Eigen::Vector3d(t->dir_r * e.x(), t->dir_r * e.y(), t->dir_z).normalized()};
}

}  // namespace omnipitch

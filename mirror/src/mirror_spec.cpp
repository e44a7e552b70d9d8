#include "omnipitch/mirror/mirror_spec.hpp"

#include <cmath>
#include <sstream>

#include "omnipitch/common/json_reader.hpp"
#include "omnipitch/common/units.hpp"

namespace omnipitch {
namespace {

[[noreturn]] void bad(const char* field, double value, const char* expected) {
  std::ostringstream s;
  s << "field '" << field << "' = " << value << ": expected " << expected;
  throw InputError(s.str());
}

void positive(const char* field, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) bad(field, value, "a finite number > 0");
}

void finite(const char* field, double value) {
  if (!std::isfinite(value)) bad(field, value, "a finite number");
}

}  // namespace

bool Mounting::isIdeal() const {
  return camera_offset_m.isZero(0.0) && tilt_rad == 0.0 && principal_offset_px.isZero(0.0);
}

void MirrorSpec::check() const {
  positive("a_m", a_m);
  positive("b_m", b_m);
  positive("rim_radius_m", rim_radius_m);
  positive("viewpoint_height_m", viewpoint_height_m);
  positive("focal_px", focal_px);
  // Bounded: the renderer's buffers and the localizer's images are width x height; 16384
  // is what OpenGL implementations guarantee at most for a texture's side.
  if (width <= 0 || width > kMaxImageSidePx) bad("width", width, "a pixel count 1 .. 16384");
  if (height <= 0 || height > kMaxImageSidePx) bad("height", height, "a pixel count 1 .. 16384");
  // Pixel centers sit at integer coordinates, so the image spans [-0.5, width - 0.5].
  if (!(cx >= -0.5 && cx <= width - 0.5)) bad("cx", cx, "a column inside the image");
  if (!(cy >= -0.5 && cy <= height - 0.5)) bad("cy", cy, "a row inside the image");
  // The mirror sits above the camera: the outer focus (pinhole) must stay above the floor.
  const double c = std::hypot(a_m, b_m);
  if (!(viewpoint_height_m > 2.0 * c)) {
    bad("viewpoint_height_m", viewpoint_height_m, "more than the focal distance 2 sqrt(a^2 + b^2)");
  }
  for (int i = 0; i < 3; ++i) finite("camera_offset_m", mounting.camera_offset_m[i]);
  if (!(std::abs(mounting.camera_offset_m.z()) < c)) {
    bad("camera_offset_z_m", mounting.camera_offset_m.z(), "|offset| below the focal distance");
  }
  if (!(std::abs(mounting.tilt_rad) < M_PI / 4))
    bad("tilt_deg", mounting.tilt_rad * kDegPerRad, "|tilt| < 45");
  finite("tilt_azimuth_deg", mounting.tilt_azimuth_rad);
  finite("principal_offset_u_px", mounting.principal_offset_px.x());
  finite("principal_offset_v_px", mounting.principal_offset_px.y());
}

MirrorSpec mirrorSpecFromJson(const nlohmann::json& json, const std::string& source) {
  JsonObjectReader r(json, source);
  MirrorSpec s;
  s.name = r.string("name", "");
  s.a_m = r.number("a_m");
  s.b_m = r.number("b_m");
  s.rim_radius_m = r.number("rim_radius_m");
  s.viewpoint_height_m = r.number("viewpoint_height_m");
  s.focal_px = r.number("focal_px");
  s.cx = r.number("cx");
  s.cy = r.number("cy");
  s.width = r.integer("width");
  s.height = r.integer("height");
  Mounting& m = s.mounting;
  m.camera_offset_m = {r.number("camera_offset_x_m", 0.0), r.number("camera_offset_y_m", 0.0),
                       r.number("camera_offset_z_m", 0.0)};
  m.tilt_rad = r.number("tilt_deg", 0.0) / kDegPerRad;
  m.tilt_azimuth_rad = r.number("tilt_azimuth_deg", 0.0) / kDegPerRad;
  m.principal_offset_px = {r.number("principal_offset_u_px", 0.0),
                           r.number("principal_offset_v_px", 0.0)};
  r.finish();
  checkSpec(s, source);
  return s;
}

MirrorSpec loadMirrorSpec(const std::string& path) {
  return mirrorSpecFromJson(readJsonFile(path), path);
}

nlohmann::json toJson(const MirrorSpec& s) {
  const Mounting& m = s.mounting;
  return {{"name", s.name},
          {"a_m", s.a_m},
          {"b_m", s.b_m},
          {"rim_radius_m", s.rim_radius_m},
          {"viewpoint_height_m", s.viewpoint_height_m},
          {"focal_px", s.focal_px},
          {"cx", s.cx},
          {"cy", s.cy},
          {"width", s.width},
          {"height", s.height},
          {"camera_offset_x_m", m.camera_offset_m.x()},
          {"camera_offset_y_m", m.camera_offset_m.y()},
          {"camera_offset_z_m", m.camera_offset_m.z()},
          {"tilt_deg", m.tilt_rad * kDegPerRad},
          {"tilt_azimuth_deg", m.tilt_azimuth_rad * kDegPerRad},
          {"principal_offset_u_px", m.principal_offset_px.x()},
          {"principal_offset_v_px", m.principal_offset_px.y()}};
}

}  // namespace omnipitch

#include "warp_pass.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>

#include "floor_tables.hpp"
#include "omnipitch/common/error.hpp"
#include "omnipitch/sim/mesh.hpp"
#include "shaders.hpp"

namespace omnipitch {
namespace {

gl::Texture floatTexture(int w, int h, const std::vector<float>& rgba) {
  gl::Texture tex = gl::makeTextureStorage(GL_TEXTURE_2D, GL_RGBA32F, w, h, GL_NEAREST);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RGBA, GL_FLOAT, rgba.data());
  return tex;
}

// The texture units of the warp's and the bake's inputs (the shaders' sampler uniforms).
enum Unit : GLint {
  kRaysUnit = 0,
  kFloorUnit = 1,
  kCubeColorUnit = 2,
  kCubeIdsUnit = 3,
  kCubeDepthUnit = 4,
  kGridUnit = 5,
  kBodyUnit = 6,
  kCarpetUnit = 7,
  kPaintDistanceUnit = 8,
  kPaintIdsUnit = 9,
};

// The cube's faces as FACE_TEXEL reads them, into the current program `prog`.
void setFaceUniforms(GLuint prog, const std::array<CubeFaceAxes, 6>& faces_axes,
                     const std::array<FaceUse, 6>& faces) {
  for (std::size_t f = 0; f < 6; ++f) {
    const std::string at = "[" + std::to_string(f) + "]";
    const CubeFaceAxes& axes = faces_axes[f];
    glUniform3f(glGetUniformLocation(prog, ("u_face_right" + at).c_str()), axes.right.x(),
                axes.right.y(), axes.right.z());
    glUniform3f(glGetUniformLocation(prog, ("u_face_up" + at).c_str()), axes.up.x(), axes.up.y(),
                axes.up.z());
    // An unused face is never drawn; one texel keeps its look-ups inside the layer.
    glUniform2f(glGetUniformLocation(prog, ("u_face_size" + at).c_str()),
                float(std::max(1, faces[f].width)), float(std::max(1, faces[f].height)));
  }
}

}  // namespace

WarpPass::WarpPass(const Scene& scene, const FieldModel& field, const SampleTables& tables)
    : sw_(tables.width()),
      sh_(tables.height()),
      face_axes_(tables.faceAxes()),
      faces_(tables.faces()),
      warp_program_(
          gl::buildProgram("warp", shaders::kWarpDiskVertex,
                           shaders::warpFragment(scene.floor_shading == FloorShading::kBaked))),
      bake_program_(gl::buildProgram("bake", shaders::kWarpVertex, shaders::kBakeFragment)) {
  rays_ = floatTexture(sw_, sh_, tables.rays());
  floor_ = floatTexture(sw_, sh_, tables.floor());
  out_color_ = gl::makeTexture();
  glBindTexture(GL_TEXTURE_2D, out_color_.get());
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, sw_, sh_);
  out_ids_ = gl::makeTexture();
  glBindTexture(GL_TEXTURE_2D, out_ids_.get());
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_R16UI, sw_, sh_);
  fbo_ = gl::makeFramebuffer();
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_.get());
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, out_color_.get(), 0);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, out_ids_.get(), 0);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw InternalError("warp framebuffer incomplete");
  // Outside the warp's disk for good: what the warp writes where the mirror is not seen.
  const Eigen::Vector3f outside = scene.colors.outside_mirror.cast<float>();
  const GLfloat outside_rgba[4] = {outside.x(), outside.y(), outside.z(), 1.0f};
  const GLuint no_id[4] = {0, 0, 0, 0};
  glClearBufferfv(GL_COLOR, 0, outside_rgba);
  glClearBufferuiv(GL_COLOR, 1, no_id);
  empty_vao_ = gl::makeVertexArray();
  color_readback_.resize(static_cast<std::size_t>(sw_) * sh_ * 4);
  id_readback_.resize(static_cast<std::size_t>(sw_) * sh_);
  setStaticUniforms(scene, field);
  const GLuint prog = warp_program_.get();
  setFaceUniforms(prog, face_axes_, faces_);
  glUniform3f(glGetUniformLocation(prog, "u_disk"), float(tables.diskCenter().x()),
              float(tables.diskCenter().y()), float(tables.diskRadius()));
  glUniform2f(glGetUniformLocation(prog, "u_viewport"), float(sw_), float(sh_));
  gl::check("warp uniforms");
}

// What does not change between frames: the inputs' units, the field's lines, the
// candidate grid, the carpet texture and the colors.
void WarpPass::setStaticUniforms(const Scene& scene, const FieldModel& field) {
  glUseProgram(warp_program_.get());
  const auto loc = [this](const std::string& name) { return uniform(name); };
  const auto vec3 = [&](const char* name, const Eigen::Vector3d& v) {
    glUniform3f(loc(name), float(v.x()), float(v.y()), float(v.z()));
  };
  glUniform1i(loc("u_rays"), kRaysUnit);
  glUniform1i(loc("u_color"), kCubeColorUnit);
  glUniform1i(loc("u_ids"), kCubeIdsUnit);
  glUniform1i(loc("u_depth"), kCubeDepthUnit);
  glUniform2f(loc("u_near_far"), kCubeNearM, kCubeFarM);
  glUniform1i(loc("u_grid"), kGridUnit);
  glUniform1i(loc("u_samples"), kBodyUnit);
  const FieldSpec& f = scene.field;
  glUniform2f(loc("u_carpet_half"), float(f.length_m / 2 + f.border_m),
              float(f.width_m / 2 + f.border_m));
  // A lab's carpet may end before the border, at a declared run-off edge: the hall's floor
  // beyond it.
  const double carpet_m = f.run_off_edges_m.empty() ? f.border_m
                                                    : *std::min_element(f.run_off_edges_m.begin(),
                                                                        f.run_off_edges_m.end());
  glUniform2f(loc("u_carpet_end"), float(f.length_m / 2 + carpet_m),
              float(f.width_m / 2 + carpet_m));
  glUniform1f(loc("u_half_width"), float(f.line_width_m / 2));

  const FieldLineTable lines(field);
  for (std::size_t k = 0; k < lines.segments.size(); ++k) {
    const std::string at = "[" + std::to_string(k) + "]";
    const FieldLineTable::Segment& e = lines.segments[k];
    glUniform4f(loc("u_segments" + at), e.ends[0], e.ends[1], e.ends[2], e.ends[3]);
    glUniform1ui(loc("u_segment_ids" + at), e.id);
  }
  for (std::size_t k = 0; k < lines.arcs.size(); ++k) {
    const std::string at = "[" + std::to_string(k) + "]";
    const FieldLineTable::Arc& e = lines.arcs[k];
    glUniform4f(loc("u_arcs" + at), e.circle[0], e.circle[1], e.circle[2], e.circle[3]);
    glUniform2f(loc("u_arc_angles" + at), e.angles[0], e.angles[1]);
    glUniform1ui(loc("u_arc_ids" + at), e.id);
  }
  for (std::size_t k = 0; k < lines.disks.size(); ++k) {
    const std::string at = "[" + std::to_string(k) + "]";
    const FieldLineTable::Disk& e = lines.disks[k];
    glUniform3f(loc("u_disks" + at), e.disk[0], e.disk[1], e.disk[2]);
    glUniform1ui(loc("u_disk_ids" + at), e.id);
  }

  uploadGrid(scene, field);
  glUniform1i(loc("u_num_segments"), static_cast<GLint>(lines.segments.size()));
  glUniform1i(loc("u_num_arcs"), static_cast<GLint>(lines.arcs.size()));
  glUniform1i(loc("u_num_disks"), static_cast<GLint>(lines.disks.size()));
  vec3("u_carpet_color", scene.colors.carpet);
  vec3("u_hall_color", {0.35, 0.35, 0.33});
  vec3("u_line_color", scene.colors.lines);
  vec3("u_outside_color", scene.colors.outside_mirror);
  vec3("u_sky_color", scene.colors.sky);

  uploadCarpet(scene);
  glUniform1i(loc("u_carpet_texture"), kCarpetUnit);
  if (scene.floor_shading == FloorShading::kBaked) uploadPaintDistance(field, scene.field);
  glUniform1ui(loc("u_carpet_id"), surface_id::kCarpet);
  loc_field_t_ = loc("u_field_t");
  loc_field_r_ = loc("u_field_r");
  loc_depth_base_ = loc("u_depth_base");
}

GLint WarpPass::uniform(const std::string& name) const {
  return glGetUniformLocation(warp_program_.get(), name.c_str());
}

// The candidate grid (LineGrid), looked up texel by texel.
void WarpPass::uploadGrid(const Scene& scene, const FieldModel& field) {
  const auto loc = [this](const std::string& name) { return uniform(name); };
  const LineGrid cells(field, scene.field);
  grid_ = gl::makeTextureStorage(GL_TEXTURE_2D, GL_RG32UI, cells.nx, cells.ny, GL_NEAREST);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, cells.nx, cells.ny, GL_RG_INTEGER, GL_UNSIGNED_INT,
                  cells.bits.data());
  glUniform2f(loc("u_grid_origin"), float(cells.origin_m.x()), float(cells.origin_m.y()));
  glUniform1f(loc("u_grid_cell"), float(LineGrid::kCellM));
  glUniform1f(loc("u_grid_margin"), float(LineGrid::kMarginM));
}

// The floor's look (CarpetTexture), sampled bilinearly.
void WarpPass::uploadCarpet(const Scene& scene) {
  const auto loc = [this](const std::string& name) { return uniform(name); };
  const CarpetTexture carpet(scene);
  glUniform3f(loc("u_carpet_offset"), carpet.offset[0], carpet.offset[1], carpet.offset[2]);
  glUniform3f(loc("u_carpet_scale"), carpet.scale[0], carpet.scale[1], carpet.scale[2]);
  carpet_ = gl::makeTextureStorage(GL_TEXTURE_2D, GL_RGBA8, carpet.nx, carpet.ny, GL_LINEAR);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, carpet.nx, carpet.ny, GL_RGBA, GL_UNSIGNED_BYTE,
                  carpet.texels.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

// The paint's distance (PaintDistanceTexture), filtered bilinearly, and the nearest
// element's id, fetched from the nearest texel.
void WarpPass::uploadPaintDistance(const FieldModel& field, const FieldSpec& spec) {
  const auto loc = [this](const std::string& name) { return uniform(name); };
  const PaintDistanceTexture paint(field, spec);
  paint_distance_ = gl::makeTextureStorage(GL_TEXTURE_2D, GL_RG32F, paint.nx, paint.ny, GL_LINEAR);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, paint.nx, paint.ny, GL_RG, GL_FLOAT,
                  paint.distance_half.data());
  paint_ids_ = gl::makeTextureStorage(GL_TEXTURE_2D, GL_R16UI, paint.nx, paint.ny, GL_NEAREST);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 2);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, paint.nx, paint.ny, GL_RED_INTEGER, GL_UNSIGNED_SHORT,
                  paint.ids.data());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  for (const GLuint tex : {paint_distance_.get(), paint_ids_.get()}) {
    glBindTexture(GL_TEXTURE_2D, tex);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }
  glUniform1i(loc("u_paint_distance"), kPaintDistanceUnit);
  glUniform1i(loc("u_paint_ids"), kPaintIdsUnit);
  glUniform2f(loc("u_paint_size"), float(paint.widthM()), float(paint.heightM()));
  gl::check("paint distance");
}

void WarpPass::bindInputs(const CubePass& cube) const {
  const std::pair<GLenum, GLuint> inputs[] = {
      {GL_TEXTURE_2D, rays_.get()},           {GL_TEXTURE_2D, floor_.get()},
      {GL_TEXTURE_2D_ARRAY, cube.color()},    {GL_TEXTURE_2D_ARRAY, cube.ids()},
      {GL_TEXTURE_2D_ARRAY, cube.depth()},    {GL_TEXTURE_2D, grid_.get()},
      {GL_TEXTURE_2D, body_.get()},           {GL_TEXTURE_2D, carpet_.get()},
      {GL_TEXTURE_2D, paint_distance_.get()}, {GL_TEXTURE_2D, paint_ids_.get()}};
  static_assert(std::size(inputs) == kPaintIdsUnit + 1, "one input per unit, in unit order");
  for (std::size_t unit = 0; unit < std::size(inputs); ++unit) {
    glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(unit));
    glBindTexture(inputs[unit].first, inputs[unit].second);
  }
}

void WarpPass::bakeBody(CubePass& cube) {
  body_ = gl::makeTextureStorage(GL_TEXTURE_2D, GL_RGBA32UI, sw_, sh_, GL_NEAREST);
  cube.draw(Pose2(), 0, /*camera_body=*/true);
  gl::Framebuffer fbo = gl::makeFramebuffer();
  glBindFramebuffer(GL_FRAMEBUFFER, fbo.get());
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, body_.get(), 0);
  const GLenum buffers[1] = {GL_COLOR_ATTACHMENT0};
  glDrawBuffers(1, buffers);
  glViewport(0, 0, sw_, sh_);
  const GLuint prog = bake_program_.get();
  glUseProgram(prog);
  glUniform1i(glGetUniformLocation(prog, "u_rays"), kRaysUnit);
  glUniform1i(glGetUniformLocation(prog, "u_floor"), kFloorUnit);
  glUniform1i(glGetUniformLocation(prog, "u_color"), kCubeColorUnit);
  glUniform1i(glGetUniformLocation(prog, "u_ids"), kCubeIdsUnit);
  glUniform1i(glGetUniformLocation(prog, "u_depth"), kCubeDepthUnit);
  glUniform2f(glGetUniformLocation(prog, "u_near_far"), kCubeNearM, kCubeFarM);
  setFaceUniforms(prog, face_axes_, faces_);
  bindInputs(cube);
  glBindVertexArray(empty_vao_.get());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glFinish();
  gl::check("baking the camera robot's body");
}

void WarpPass::draw(const Pose2& field_from_robot, const CubePass& cube) {
  const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_.get());
  glDrawBuffers(2, buffers);
  glViewport(0, 0, sw_, sh_);
  glUseProgram(warp_program_.get());
  glUniform2f(loc_field_t_, float(field_from_robot.x()), float(field_from_robot.y()));
  glUniform2f(loc_field_r_, float(std::cos(field_from_robot.theta)),
              float(std::sin(field_from_robot.theta)));
  glUniform1f(loc_depth_base_, cube.depthBase());
  bindInputs(cube);
  glBindVertexArray(empty_vao_.get());
  glDrawArrays(GL_TRIANGLES, 0, 3 * shaders::kDiskSegments);
  gl::check("warp pass");
}

void WarpPass::readBack() {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_.get());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(0, 0, sw_, sh_, GL_RGBA, GL_UNSIGNED_BYTE, color_readback_.data());
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glReadPixels(0, 0, sw_, sh_, GL_RED_INTEGER, GL_UNSIGNED_SHORT, id_readback_.data());
  gl::check("read-back");
}

}  // namespace omnipitch

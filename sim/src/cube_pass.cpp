#include "cube_pass.hpp"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <Eigen/LU>  // Matrix4d::inverse

#include <cmath>
#include <cstring>
#include <utility>

#include "omnipitch/sim/mesh.hpp"
#include "scene_objects.hpp"
#include "shaders.hpp"

namespace omnipitch {
namespace {

Eigen::Matrix4d fromGlm(const glm::mat4& g) {
  Eigen::Matrix4f f;
  std::memcpy(f.data(), glm::value_ptr(g), sizeof(float) * 16);  // both column-major
  return f.cast<double>();
}

}  // namespace

CubePass::CubePass(const Scene& scene, double viewpoint_height_m, const SampleTables& tables)
    : lighting_(scene.lighting),
      viewpoint_height_m_(viewpoint_height_m),
      layer_width_(tables.layerWidth()),
      layer_height_(tables.layerHeight()),
      axes_(tables.faceAxes()),
      faces_(tables.faces()),
      program_(gl::buildProgram("objects", shaders::kObjectVertex, shaders::kObjectFragment)) {
  for (SceneObject& o : sceneObjects(scene)) {
    DrawItem item;
    item.vao = gl::makeVertexArray();
    item.vbo = gl::makeBuffer();
    glBindVertexArray(item.vao.get());
    glBindBuffer(GL_ARRAY_BUFFER, item.vbo.get());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(o.mesh.vertices.size() * sizeof(Vertex)),
                 o.mesh.vertices.data(), GL_STATIC_DRAW);
    for (GLuint a = 0; a < 3; ++a) {  // position, normal, color
      glEnableVertexAttribArray(a);
      glVertexAttribPointer(a, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                            reinterpret_cast<const void*>(a * 3 * sizeof(float)));
    }
    item.count = static_cast<GLsizei>(o.mesh.vertices.size());
    item.id = o.id;
    item.field_from_model = o.field_from_model;
    item.moves_with_camera = o.moves_with_camera;
    item.per_frame = std::move(o.per_frame);
    items_.push_back(std::move(item));
  }
  // Objects are flat-shaded solids: supersampling anti-aliases their edges, so the cube
  // needs no mipmaps (which cost more than drawing it). The color is read at the nearest
  // texel, the one whose depth and id decided that the sample sees an object: a linear
  // look-up at an edge would blend in the texels beside it, which hold no object of this
  // frame (the color is not cleared) but an earlier frame's or nothing, so a frame's
  // bytes would depend on the frames rendered before it, and edges would get a dark rim.
  const auto face = [&](GLenum format) {
    return gl::makeTextureStorage(GL_TEXTURE_2D_ARRAY, format, layer_width_, layer_height_,
                                  GL_NEAREST, 6);
  };
  color_ = face(GL_RGBA8);
  ids_ = face(GL_R16UI);
  depth_ = face(GL_DEPTH_COMPONENT32F);
  fbo_ = gl::makeFramebuffer();
  gl::check("cube targets");
}

// The light's direction, turned into robot axes (the cube's are the robot's).
void CubePass::setLight(const Pose2& field_from_robot) const {
  const GLuint prog = program_.get();
  const Eigen::Vector2d light_xy =
      field_from_robot.inverse().rotation() *
      Eigen::Vector2d(std::cos(lighting_.azimuth_rad), std::sin(lighting_.azimuth_rad)) *
      std::cos(lighting_.elevation_rad);
  const Eigen::Vector3f light =
      Eigen::Vector3d(light_xy.x(), light_xy.y(), std::sin(lighting_.elevation_rad))
          .normalized()
          .cast<float>();
  glUniform3f(glGetUniformLocation(prog, "u_light"), light.x(), light.y(), light.z());
  glUniform1f(glGetUniformLocation(prog, "u_ambient"), static_cast<float>(lighting_.ambient));
}

void CubePass::draw(const Pose2& field_from_robot, int frame_index, bool camera_body,
                    double frame_offset) {
  const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_.get());
  const GLuint prog = program_.get();
  glUseProgram(prog);
  // The body's bake: the usual depth after a clear, and the next frame starts a cycle.
  const bool clear = camera_body || depth_slot_ == 0;
  depth_base_ =
      camera_body ? -1.0f : 1.0f - static_cast<float>(depth_slot_ + 1) / shaders::kDepthSlices;
  depth_slot_ = camera_body ? 0 : (depth_slot_ + 1) % shaders::kDepthSlices;
  glUniform1f(glGetUniformLocation(prog, "u_depth_base"), depth_base_);
  glUniform2f(glGetUniformLocation(prog, "u_near_far"), kCubeNearM, kCubeFarM);
  const GLint loc_clip = glGetUniformLocation(prog, "u_clip_from_model");
  const GLint loc_view = glGetUniformLocation(prog, "u_viewpoint_from_model");
  const GLint loc_id = glGetUniformLocation(prog, "u_id");
  const GLint loc_axis = glGetUniformLocation(prog, "u_face_axis");
  setLight(field_from_robot);

  const Eigen::Matrix4d field_from_robot4 = liftPose(field_from_robot);
  Eigen::Matrix4d viewpoint_from_field = field_from_robot4.inverse();
  viewpoint_from_field(2, 3) -= viewpoint_height_m_;
  const glm::mat4 proj = glm::perspective(glm::radians(90.0f), 1.0f, kCubeNearM, kCubeFarM);
  glEnable(GL_SCISSOR_TEST);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  for (int f = 0; f < 6; ++f) {
    const FaceUse& use = faces_[static_cast<std::size_t>(f)];
    if (!use.used) continue;
    glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, color_.get(), 0, f);
    glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, ids_.get(), 0, f);
    glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, depth_.get(), 0, f);
    glDrawBuffers(2, buffers);
    // The face's texels from the layer's corner: a 90 degree view in each direction over
    // its own columns and rows (SampleTables sizes them; cubeFace maps a ray to them).
    glViewport(0, 0, use.width, use.height);
    // Only the depth is cleared, and only at the start of a cycle of depth slices: the
    // warp reads color and id only where the depth says this frame drew something, and
    // only that texel (nearest, as the depth). The clear is whole-face: a scissored one
    // costs llvmpipe more.
    if (clear) {
      glDisable(GL_SCISSOR_TEST);
      glClear(GL_DEPTH_BUFFER_BIT);
    }
    glEnable(GL_SCISSOR_TEST);
    glScissor(use.x0, use.y0, use.x1 - use.x0, use.y1 - use.y0);
    const CubeFaceAxes& axes = axes_[static_cast<std::size_t>(f)];
    const glm::vec3 dir(axes.axis.x(), axes.axis.y(), axes.axis.z());
    const glm::vec3 up(axes.up.x(), axes.up.y(), axes.up.z());
    glUniform3f(loc_axis, dir.x, dir.y, dir.z);
    const Eigen::Matrix4d clip_from_viewpoint = fromGlm(proj * glm::lookAt(glm::vec3(0), dir, up));
    for (const DrawItem& item : items_) {
      if (item.moves_with_camera != camera_body) continue;
      const Eigen::Matrix4d placed =
          item.per_frame.empty() ? item.field_from_model
                                 : liftPose(poseAt(item.per_frame, frame_index, frame_offset));
      const Eigen::Matrix4d field_from_model =
          item.moves_with_camera ? Eigen::Matrix4d(field_from_robot4 * placed) : placed;
      const Eigen::Matrix4d viewpoint_from_model = viewpoint_from_field * field_from_model;
      const Eigen::Matrix4f clip = (clip_from_viewpoint * viewpoint_from_model).cast<float>();
      const Eigen::Matrix4f view = viewpoint_from_model.cast<float>();
      glUniformMatrix4fv(loc_clip, 1, GL_FALSE, clip.data());
      glUniformMatrix4fv(loc_view, 1, GL_FALSE, view.data());
      glUniform1ui(loc_id, item.id);
      glBindVertexArray(item.vao.get());
      glDrawArrays(GL_TRIANGLES, 0, item.count);
    }
  }
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_DEPTH_TEST);
  gl::check("cube pass");
}

}  // namespace omnipitch

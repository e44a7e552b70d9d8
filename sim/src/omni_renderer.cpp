#include "omnipitch/sim/omni_renderer.hpp"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>

#include "floor_tables.hpp"
#include "gl.hpp"
#include "ground_truth.hpp"
#include "omnipitch/common/error.hpp"
#include "omnipitch/field/field_model.hpp"
#include "omnipitch/mirror/omni_camera.hpp"
#include "omnipitch/sim/gl_context.hpp"
#include "omnipitch/sim/mesh.hpp"
#include "sample_tables.hpp"
#include "scene_objects.hpp"
#include "sensor.hpp"
#include "shaders.hpp"

namespace omnipitch {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Cube faces in GL order (+X, -X, +Y, -Y, +Z, -Z), as seen from the cube's center: the
// view direction and up vector that make a rendered face match cubemap sampling.
const std::array<std::pair<glm::vec3, glm::vec3>, 6> kFaces = {{
    {{1, 0, 0}, {0, -1, 0}},
    {{-1, 0, 0}, {0, -1, 0}},
    {{0, 1, 0}, {0, 0, 1}},
    {{0, -1, 0}, {0, 0, -1}},
    {{0, 0, 1}, {0, -1, 0}},
    {{0, 0, -1}, {0, -1, 0}},
}};

Eigen::Matrix4d fromGlm(const glm::mat4& g) {
  Eigen::Matrix4f f;
  std::memcpy(f.data(), glm::value_ptr(g), sizeof(float) * 16);  // both column-major
  return f.cast<double>();
}

struct DrawItem {
  gl::VertexArray vao;
  gl::Buffer vbo;
  GLsizei count = 0;
  std::uint16_t id = surface_id::kNone;
  bool moves_with_camera = false;  // the camera robot's body: model frame = robot frame
  Eigen::Matrix4d field_from_model = Eigen::Matrix4d::Identity();
  std::vector<Eigen::Matrix4d> per_frame;  // a moving object: field_from_model of each frame
};

// Cube projection planes, metres.
constexpr float kNear = 0.02f;
constexpr float kFar = 400.0f;

}  // namespace

int cubeFaceSizeFor(double xi, double gamma_px) {
  const double n = std::ceil(2.0 * gamma_px / (xi * xi));
  return static_cast<int>(std::min(2048.0, 64.0 * std::ceil(n / 64.0)));
}

struct OmniRenderer::Impl {
  GlContext context;
  Scene scene;
  OmniCamera camera;
  FieldModel field;
  int width, height, ss, face_px;
  std::uint16_t circle_id = 0;

  gl::Program object_program, warp_program, bake_program;
  gl::Texture samples;  // kBakeFragment's table
  std::vector<DrawItem> items;
  gl::Texture cube_color, cube_ids, cube_depth, rays, floor_table_texture, out_color, out_ids;
  gl::Texture grid, carpet_texture;
  GLint loc_field_t = -1, loc_field_r = -1, loc_warp_depth_base = -1;
  Eigen::Vector2d disk_center = Eigen::Vector2d::Zero();  // the warp's disk, window coordinates
  double disk_radius = 0.0;
  // The cube's depth is cleared once every kDepthSlices frames: frame k after a clear
  // draws its depth into slice [1 - (k + 1) / n, 1 - k / n) of the depth range, nearer
  // than every earlier frame's, so those neither hide this frame's objects nor count as
  // objects (DEPTH_TO_DISTANCE). A full clear writes every texel of five 1920 px faces,
  // about 8 ms a frame on llvmpipe.
  int depth_slot = 0;
  float depth_base = 0.0f;
  gl::Framebuffer cube_fbo, warp_fbo;
  gl::VertexArray empty_vao;
  std::array<FaceUse, 6> faces{};
  cv::Mat gain;  // sensorGain(), computed once
  cv::Mat work_bgr_ss, work_bgr8;
  std::vector<std::uint8_t> color_readback;
  std::vector<std::uint16_t> id_readback;
  RenderTiming timing;

  Impl(const Scene& s, std::optional<GlBackend> gl)
      : context(gl),
        scene(s),
        camera(s.mirror),
        field(s.field),
        width(s.mirror.width),
        height(s.mirror.height),
        ss(s.supersample),
        face_px(s.cube_face_px > 0 ? s.cube_face_px
                                   : cubeFaceSizeFor(camera.xi(), camera.gammaPx())) {
    object_program =
        gl::Program(gl::buildProgram("objects", shaders::kObjectVertex, shaders::kObjectFragment));
    warp_program =
        gl::Program(gl::buildProgram("warp", shaders::kWarpDiskVertex, shaders::warpFragment()));
    bake_program =
        gl::Program(gl::buildProgram("bake", shaders::kWarpVertex, shaders::kBakeFragment));
    buildGeometry();
    buildCube();
    buildWarp();
    bakeBody();
    gain = sensorGain(scene.sensor, camera);
    gl::check("renderer setup");
  }

  // The GL objects below are deleted in this context, whichever was current before.
  ~Impl() { context.makeCurrent(); }

  void upload(const Mesh& mesh, DrawItem& item) {
    item.vao = gl::makeVertexArray();
    item.vbo = gl::makeBuffer();
    glBindVertexArray(item.vao.get());
    glBindBuffer(GL_ARRAY_BUFFER, item.vbo.get());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(Vertex)),
                 mesh.vertices.data(), GL_STATIC_DRAW);
    for (GLuint a = 0; a < 3; ++a) {
      glEnableVertexAttribArray(a);
      glVertexAttribPointer(a, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                            reinterpret_cast<const void*>(a * 3 * sizeof(float)));
    }
    item.count = static_cast<GLsizei>(mesh.vertices.size());
  }

  void buildGeometry() {
    for (const LineElement& e : field.elements()) {
      if (e.kind == LineKind::kCenterCircle) {
        circle_id =
            static_cast<std::uint16_t>(surface_id::kFirstLine + (&e - field.elements().data()));
      }
    }
    for (SceneObject& o : sceneObjects(scene)) {
      DrawItem item;
      upload(o.mesh, item);
      item.id = o.id;
      item.field_from_model = o.field_from_model;
      item.moves_with_camera = o.moves_with_camera;
      item.per_frame = std::move(o.per_frame);
      items.push_back(std::move(item));
    }
  }

  void buildCube() {
    glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
    const auto cubeTexture = [&](gl::Texture& tex, GLenum format, GLint filter) {
      tex = gl::makeTexture();
      glBindTexture(GL_TEXTURE_CUBE_MAP, tex.get());
      glTexStorage2D(GL_TEXTURE_CUBE_MAP, 1, format, face_px, face_px);
      glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_FILTER, filter);
      glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAG_FILTER, filter);
    };
    // Objects are flat-shaded solids: supersampling anti-aliases their edges, so the cube
    // needs no mipmaps (which cost more than drawing it). The color is read at the nearest
    // texel, the one whose depth and id decided that the sample sees an object: a linear
    // look-up at an edge would blend in the texels beside it, which hold no object of this
    // frame (the color is not cleared) but an earlier frame's or nothing, so a frame's
    // bytes would depend on the frames rendered before it, and edges would get a dark rim.
    cubeTexture(cube_color, GL_RGBA8, GL_NEAREST);
    cubeTexture(cube_ids, GL_R16UI, GL_NEAREST);
    cubeTexture(cube_depth, GL_DEPTH_COMPONENT32F, GL_NEAREST);
    cube_fbo = gl::makeFramebuffer();
    gl::check("cube targets");
  }

  static gl::Texture floatTexture(int w, int h, const std::vector<float>& rgba) {
    gl::Texture tex = gl::makeTexture();
    glBindTexture(GL_TEXTURE_2D, tex.get());
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, w, h);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RGBA, GL_FLOAT, rgba.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    return tex;
  }

  void buildWarp() {
    const int sw = width * ss, sh = height * ss;
    const SampleTables tables(camera, ss, face_px);
    disk_center = tables.diskCenter();
    disk_radius = tables.diskRadius();
    faces = tables.faces();
    rays = floatTexture(sw, sh, tables.rays());
    floor_table_texture = floatTexture(sw, sh, tables.floor());

    out_color = gl::makeTexture();
    glBindTexture(GL_TEXTURE_2D, out_color.get());
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, sw, sh);
    out_ids = gl::makeTexture();
    glBindTexture(GL_TEXTURE_2D, out_ids.get());
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_R16UI, sw, sh);
    warp_fbo = gl::makeFramebuffer();
    glBindFramebuffer(GL_FRAMEBUFFER, warp_fbo.get());
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, out_color.get(), 0);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, out_ids.get(), 0);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw InternalError("warp framebuffer incomplete");
    }
    // Outside the warp's disk for good: what the warp writes where the mirror is not seen.
    const Eigen::Vector3f outside = scene.colors.outside_mirror.cast<float>();
    const GLfloat outside_rgba[4] = {outside.x(), outside.y(), outside.z(), 1.0f};
    const GLuint no_id[4] = {0, 0, 0, 0};
    glClearBufferfv(GL_COLOR, 0, outside_rgba);
    glClearBufferuiv(GL_COLOR, 1, no_id);
    empty_vao = gl::makeVertexArray();
    color_readback.resize(static_cast<std::size_t>(sw) * sh * 4);
    id_readback.resize(static_cast<std::size_t>(sw) * sh);
    setStaticWarpUniforms();
  }

  // The field's lines and colors do not change between frames.
  void setStaticWarpUniforms() {
    const GLuint prog = warp_program.get();
    glUseProgram(prog);
    const auto loc = [&](const std::string& name) {
      return glGetUniformLocation(prog, name.c_str());
    };
    const auto vec3 = [&](const char* name, const Eigen::Vector3d& v) {
      glUniform3f(loc(name), float(v.x()), float(v.y()), float(v.z()));
    };
    glUniform1i(loc("u_rays"), 0);
    glUniform1i(loc("u_color"), 2);
    glUniform1i(loc("u_ids"), 3);
    glUniform1i(loc("u_depth"), 4);
    glUniform2f(loc("u_near_far"), kNear, kFar);
    glUniform1i(loc("u_grid"), 5);
    glUniform1i(loc("u_samples"), 6);
    const FieldSpec& f = scene.field;
    glUniform2f(loc("u_carpet_half"), float(f.length_m / 2 + f.border_m),
                float(f.width_m / 2 + f.border_m));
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
    buildGrid(loc);
    glUniform1i(loc("u_num_segments"), static_cast<GLint>(lines.segments.size()));
    glUniform1i(loc("u_num_arcs"), static_cast<GLint>(lines.arcs.size()));
    glUniform1i(loc("u_num_disks"), static_cast<GLint>(lines.disks.size()));
    vec3("u_carpet_color", scene.colors.carpet);
    vec3("u_hall_color", {0.35, 0.35, 0.33});
    vec3("u_line_color", scene.colors.lines);
    vec3("u_outside_color", scene.colors.outside_mirror);
    vec3("u_sky_color", scene.colors.sky);
    buildCarpetTexture(loc);
    glUniform1i(loc("u_carpet_texture"), 7);
    glUniform1ui(loc("u_carpet_id"), surface_id::kCarpet);
    loc_field_t = loc("u_field_t");
    loc_field_r = loc("u_field_r");
    loc_warp_depth_base = loc("u_depth_base");
    glUniform3f(loc("u_disk"), float(disk_center.x()), float(disk_center.y()), float(disk_radius));
    glUniform2f(loc("u_viewport"), float(width * ss), float(height * ss));
    gl::check("warp uniforms");
  }

  // The floor's look (CarpetTexture), sampled bilinearly.
  template <typename Loc>
  void buildCarpetTexture(const Loc& loc) {
    const CarpetTexture carpet(scene);
    glUniform3f(loc("u_carpet_offset"), carpet.offset[0], carpet.offset[1], carpet.offset[2]);
    glUniform3f(loc("u_carpet_scale"), carpet.scale[0], carpet.scale[1], carpet.scale[2]);
    carpet_texture = gl::makeTexture();
    glBindTexture(GL_TEXTURE_2D, carpet_texture.get());
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, carpet.nx, carpet.ny);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, carpet.nx, carpet.ny, GL_RGBA, GL_UNSIGNED_BYTE,
                    carpet.texels.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }

  // The warp shader's candidate grid (LineGrid), looked up texel by texel.
  template <typename Loc>
  void buildGrid(const Loc& loc) {
    const LineGrid cells(field, scene.field);
    grid = gl::makeTexture();
    glBindTexture(GL_TEXTURE_2D, grid.get());
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RG32UI, cells.nx, cells.ny);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, cells.nx, cells.ny, GL_RG_INTEGER, GL_UNSIGNED_INT,
                    cells.bits.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glUniform2f(loc("u_grid_origin"), float(cells.origin_m.x()), float(cells.origin_m.y()));
    glUniform1f(loc("u_grid_cell"), float(LineGrid::kCellM));
    glUniform1f(loc("u_grid_margin"), float(LineGrid::kMarginM));
  }

  static gl::Texture sampleTexture(int w, int h, GLenum format) {
    gl::Texture tex = gl::makeTexture();
    glBindTexture(GL_TEXTURE_2D, tex.get());
    glTexStorage2D(GL_TEXTURE_2D, 1, format, w, h);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    return tex;
  }

  // Draws the camera robot's body alone into the cube (it does not move in the robot
  // frame, so any pose will do) and keeps what each sample sees of it.
  void bakeBody() {
    const int sw = width * ss, sh = height * ss;
    samples = sampleTexture(sw, sh, GL_RGBA32UI);
    drawCube(Pose2(), 0, /*camera_body=*/true);
    gl::Framebuffer fbo = gl::makeFramebuffer();
    glBindFramebuffer(GL_FRAMEBUFFER, fbo.get());
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, samples.get(), 0);
    const GLenum buffers[1] = {GL_COLOR_ATTACHMENT0};
    glDrawBuffers(1, buffers);
    glViewport(0, 0, sw, sh);
    const GLuint prog = bake_program.get();
    glUseProgram(prog);
    glUniform1i(glGetUniformLocation(prog, "u_rays"), 0);
    glUniform1i(glGetUniformLocation(prog, "u_floor"), 1);
    glUniform1i(glGetUniformLocation(prog, "u_color"), 2);
    glUniform1i(glGetUniformLocation(prog, "u_ids"), 3);
    glUniform1i(glGetUniformLocation(prog, "u_depth"), 4);
    glUniform2f(glGetUniformLocation(prog, "u_near_far"), kNear, kFar);
    bindWarpInputs();
    glBindVertexArray(empty_vao.get());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glFinish();
    gl::check("baking the camera robot's body");
  }

  void bindWarpInputs() {
    const std::pair<GLenum, GLuint> inputs[] = {{GL_TEXTURE_2D, rays.get()},
                                                {GL_TEXTURE_2D, floor_table_texture.get()},
                                                {GL_TEXTURE_CUBE_MAP, cube_color.get()},
                                                {GL_TEXTURE_CUBE_MAP, cube_ids.get()},
                                                {GL_TEXTURE_CUBE_MAP, cube_depth.get()},
                                                {GL_TEXTURE_2D, grid.get()},
                                                {GL_TEXTURE_2D, samples.get()},
                                                {GL_TEXTURE_2D, carpet_texture.get()}};
    for (std::size_t unit = 0; unit < std::size(inputs); ++unit) {
      glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(unit));
      glBindTexture(inputs[unit].first, inputs[unit].second);
    }
  }

  /// Draws the objects into the cube: those that move with the camera robot when
  /// `camera_body`, the others otherwise.
  void drawCube(const Pose2& field_from_robot, int frame_index, bool camera_body = false) {
    const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glBindFramebuffer(GL_FRAMEBUFFER, cube_fbo.get());
    glViewport(0, 0, face_px, face_px);
    const GLuint prog = object_program.get();
    glUseProgram(prog);
    // The body's bake: the usual depth after a clear, and the next frame starts a cycle.
    const bool clear = camera_body || depth_slot == 0;
    depth_base =
        camera_body ? -1.0f : 1.0f - static_cast<float>(depth_slot + 1) / shaders::kDepthSlices;
    depth_slot = camera_body ? 0 : (depth_slot + 1) % shaders::kDepthSlices;
    glUniform1f(glGetUniformLocation(prog, "u_depth_base"), depth_base);
    glUniform2f(glGetUniformLocation(prog, "u_near_far"), kNear, kFar);
    const GLint loc_clip = glGetUniformLocation(prog, "u_clip_from_model");
    const GLint loc_view = glGetUniformLocation(prog, "u_viewpoint_from_model");
    const GLint loc_id = glGetUniformLocation(prog, "u_id");
    const GLint loc_axis = glGetUniformLocation(prog, "u_face_axis");
    // The light's direction, turned into robot axes.
    const Lighting& lit = scene.lighting;
    const Eigen::Vector2d light_xy =
        field_from_robot.inverse().rotation() *
        Eigen::Vector2d(std::cos(lit.azimuth_rad), std::sin(lit.azimuth_rad)) *
        std::cos(lit.elevation_rad);
    const Eigen::Vector3f light =
        Eigen::Vector3d(light_xy.x(), light_xy.y(), std::sin(lit.elevation_rad))
            .normalized()
            .cast<float>();
    glUniform3f(glGetUniformLocation(prog, "u_light"), light.x(), light.y(), light.z());
    glUniform1f(glGetUniformLocation(prog, "u_ambient"), static_cast<float>(lit.ambient));

    const Eigen::Matrix4d field_from_robot4 = liftPose(field_from_robot);
    Eigen::Matrix4d viewpoint_from_field = field_from_robot4.inverse();
    viewpoint_from_field(2, 3) -= scene.mirror.viewpoint_height_m;
    const glm::mat4 proj = glm::perspective(glm::radians(90.0f), 1.0f, kNear, kFar);
    glEnable(GL_SCISSOR_TEST);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    for (int f = 0; f < 6; ++f) {
      const FaceUse& use = faces[static_cast<std::size_t>(f)];
      if (!use.used) continue;
      const GLenum face = GL_TEXTURE_CUBE_MAP_POSITIVE_X + static_cast<GLenum>(f);
      glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, face, cube_color.get(), 0);
      glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, face, cube_ids.get(), 0);
      glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, face, cube_depth.get(), 0);
      glDrawBuffers(2, buffers);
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
      const auto& [dir, up] = kFaces[static_cast<std::size_t>(f)];
      glUniform3f(loc_axis, dir.x, dir.y, dir.z);
      const Eigen::Matrix4d clip_from_viewpoint =
          fromGlm(proj * glm::lookAt(glm::vec3(0), dir, up));
      for (const DrawItem& item : items) {
        if (item.moves_with_camera != camera_body) continue;
        const Eigen::Matrix4d& placed =
            item.per_frame.empty()
                ? item.field_from_model
                : item.per_frame[static_cast<std::size_t>(frame_index) % item.per_frame.size()];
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

  void drawWarp(const Pose2& field_from_robot) {
    const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glBindFramebuffer(GL_FRAMEBUFFER, warp_fbo.get());
    glDrawBuffers(2, buffers);
    glViewport(0, 0, width * ss, height * ss);
    glUseProgram(warp_program.get());
    glUniform2f(loc_field_t, float(field_from_robot.x()), float(field_from_robot.y()));
    glUniform2f(loc_field_r, float(std::cos(field_from_robot.theta)),
                float(std::sin(field_from_robot.theta)));
    glUniform1f(loc_warp_depth_base, depth_base);
    bindWarpInputs();
    glBindVertexArray(empty_vao.get());
    glDrawArrays(GL_TRIANGLES, 0, 3 * shaders::kDiskSegments);
    gl::check("warp pass");
  }

  void readBack() {
    const int sw = width * ss, sh = height * ss;
    glBindFramebuffer(GL_READ_FRAMEBUFFER, warp_fbo.get());
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, sw, sh, GL_RGBA, GL_UNSIGNED_BYTE, color_readback.data());
    glReadBuffer(GL_COLOR_ATTACHMENT1);
    glReadPixels(0, 0, sw, sh, GL_RED_INTEGER, GL_UNSIGNED_SHORT, id_readback.data());
    gl::check("read-back");
  }

  void drawStruts() {
    const MirrorStruts& st = scene.struts;
    if (st.azimuths_rad.empty()) return;
    const int sw = width * ss, sh = height * ss;
    cv::Mat color(sh, sw, CV_8UC4, color_readback.data());
    cv::Mat ids(sh, sw, CV_16U, id_readback.data());
    // Image point x is sample (x + 0.5) ss - 0.5; 4 fractional bits for cv::line.
    constexpr int kShift = 4;
    const auto sample = [&](const Eigen::Vector2d& x) {
      const Eigen::Vector2d q = ((x.array() + 0.5) * ss - 0.5) * (1 << kShift);
      return cv::Point(static_cast<int>(std::lround(q.x())), static_cast<int>(std::lround(q.y())));
    };
    const double beyond = std::hypot(width, height);  // past every border
    const int thickness = std::max(1, static_cast<int>(std::lround(st.width_px * ss)));
    const cv::Scalar rgba(255 * st.color.x(), 255 * st.color.y(), 255 * st.color.z(), 255);
    for (const double a : st.azimuths_rad) {
      const Eigen::Vector2d dir(std::cos(a), std::sin(a));
      const cv::Point from = sample(camera.center() + st.from_px * dir),
                      to = sample(camera.center() + beyond * dir);
      cv::line(color, from, to, rgba, thickness, cv::LINE_8, kShift);
      cv::line(ids, from, to, cv::Scalar(0), thickness, cv::LINE_8, kShift);
    }
  }

  RenderedFrame finish(const Pose2& field_from_robot, int frame_index, bool keep_sample_ids) {
    const int sw = width * ss, sh = height * ss;
    drawStruts();
    RenderedFrame out;
    out.field_from_robot = field_from_robot;

    // Ground truth from the samples' surface ids: the line mask, the circle's visibility.
    const cv::Mat ids(sh, sw, CV_16U, id_readback.data());
    out.line_mask =
        lineMask(ids, ss, surface_id::kFirstLine,
                 static_cast<std::uint16_t>(surface_id::kFirstLine + field.elements().size()));
    out.circle_visible = circleVisibility(ids, ss, camera, field_from_robot,
                                          scene.field.center_circle_radius_m, circle_id);
    if (keep_sample_ids) out.sample_ids = ids.clone();

    // Color: average the samples (in 8 bits, exact to rounding), then the sensor.
    // The work images are members: reusing them saves the page faults of fresh buffers
    // every frame, which cost more than the arithmetic.
    const cv::Mat rgba(sh, sw, CV_8UC4, color_readback.data());
    cv::cvtColor(rgba, work_bgr_ss, cv::COLOR_RGBA2BGR);
    if (ss > 1) cv::resize(work_bgr_ss, work_bgr8, cv::Size(width, height), 0, 0, cv::INTER_AREA);
    const SensorEffects& sensor = scene.sensor;
    applySensor(ss > 1 ? work_bgr8 : work_bgr_ss,
                {gain, sensor.blur_sigma_px, sensor.noise_sigma / 255.0},
                scene.seed * 1000003ull + static_cast<std::uint64_t>(frame_index), &out.image);
    return out;
  }

  // Exposure times vignetting, per pixel: brightness falls with the squared radius
  // towards the mirror rim.
};

OmniRenderer::OmniRenderer(const Scene& scene, std::optional<GlBackend> gl)
    : impl_(std::make_unique<Impl>(scene, gl)) {}
OmniRenderer::~OmniRenderer() = default;

RenderedFrame OmniRenderer::render(const Pose2& field_from_robot, int frame_index,
                                   bool keep_sample_ids) {
  Impl& r = *impl_;
  r.context.makeCurrent();
  auto t0 = Clock::now();
  r.drawCube(field_from_robot, frame_index);
  glFinish();
  r.timing.cube_ms = msSince(t0);
  t0 = Clock::now();
  r.drawWarp(field_from_robot);
  glFinish();
  r.timing.warp_ms = msSince(t0);
  t0 = Clock::now();
  r.readBack();
  r.timing.readback_ms = msSince(t0);
  t0 = Clock::now();
  RenderedFrame frame = r.finish(field_from_robot, frame_index, keep_sample_ids);
  r.timing.post_ms = msSince(t0);
  return frame;
}

const RenderTiming& OmniRenderer::lastTiming() const { return impl_->timing; }
int OmniRenderer::cubeFacePx() const { return impl_->face_px; }
std::string OmniRenderer::glDescription() const { return impl_->context.description(); }
GlBackend OmniRenderer::glBackend() const { return impl_->context.backend(); }

}  // namespace omnipitch

#include "omnipitch/sim/omni_renderer.hpp"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "gl.hpp"
#include "omnipitch/field/field_model.hpp"
#include "omnipitch/mirror/omni_camera.hpp"
#include "omnipitch/sim/gl_context.hpp"
#include "omnipitch/sim/mesh.hpp"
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

// Which face a direction samples and where on it, in [0, 1]^2 (OpenGL 4.5, table 8.19).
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

Eigen::Matrix4d liftPose(const Pose2& p) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<2, 2>() = p.rotation();
  m.block<2, 1>(0, 3) = p.t;
  return m;
}

Eigen::Matrix4d fromGlm(const glm::mat4& g) {
  Eigen::Matrix4f f;
  std::memcpy(f.data(), glm::value_ptr(g), sizeof(float) * 16);  // both column-major
  return f.cast<double>();
}

enum Shading { kFlatPaint = 0, kCarpet = 1, kLitSolid = 2 };

struct DrawItem {
  gl::VertexArray vao;
  gl::Buffer vbo;
  GLsizei count = 0;
  std::uint16_t id = surface_id::kNone;
  Shading shading = kLitSolid;
  bool floor = false;              // drawn flat, before everything, without depth
  bool moves_with_camera = false;  // the camera robot's body: model frame = robot frame
  GLenum primitive = GL_TRIANGLES;
  bool ids_only = false;  // writes the id attachment, not the color
  Eigen::Matrix4d field_from_model = Eigen::Matrix4d::Identity();
};

// Face rectangle actually sampled by the warp, in texels, and whether at all.
struct FaceUse {
  bool used = false;
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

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

  gl::Program scene_program, warp_program;
  std::vector<DrawItem> items;
  gl::Texture cube_color, cube_ids, rays, out_color, out_ids;
  gl::Renderbuffer cube_depth;
  gl::Framebuffer cube_fbo, warp_fbo;
  gl::VertexArray empty_vao;
  std::array<FaceUse, 6> faces{};
  cv::Mat gain;  // sensorGain(), computed once
  cv::Mat work_bgr_ss, work_bgr8, work_bgr, work_noise;
  std::vector<std::uint8_t> color_readback;
  std::vector<std::uint16_t> id_readback;
  RenderTiming timing;

  explicit Impl(const Scene& s)
      : scene(s),
        camera(s.mirror),
        field(s.field),
        width(s.mirror.width),
        height(s.mirror.height),
        ss(s.supersample),
        face_px(s.cube_face_px > 0 ? s.cube_face_px
                                   : cubeFaceSizeFor(camera.xi(), camera.gammaPx())) {
    scene_program =
        gl::Program(gl::buildProgram("scene", shaders::kSceneVertex, shaders::kSceneFragment));
    warp_program =
        gl::Program(gl::buildProgram("warp", shaders::kWarpVertex, shaders::kWarpFragment));
    buildGeometry();
    buildCube();
    buildWarp();
    gain = sensorGain();
    gl::check("renderer setup");
  }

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

  void add(const Mesh& mesh, std::uint16_t id, Shading shading, bool floor,
           const Eigen::Matrix4d& field_from_model, bool moves_with_camera = false) {
    DrawItem item;
    upload(mesh, item);
    item.id = id;
    item.shading = shading;
    item.floor = floor;
    item.field_from_model = field_from_model;
    item.moves_with_camera = moves_with_camera;
    items.push_back(std::move(item));
  }

  void buildGeometry() {
    const FieldSpec& f = scene.field;
    // The carpet (field plus border) and the hall floor around it, as a ring so that
    // no floor texel is drawn twice.
    Mesh hall, carpet;
    const double cx = f.length_m / 2 + f.border_m, cy = f.width_m / 2 + f.border_m;
    constexpr double kHall = 150.0;
    const Eigen::Vector3d concrete(0.35, 0.35, 0.33);
    appendBox(hall, {-kHall, cy, -0.01}, {kHall, kHall, 0}, concrete);
    appendBox(hall, {-kHall, -kHall, -0.01}, {kHall, -cy, 0}, concrete);
    appendBox(hall, {cx, -cy, -0.01}, {kHall, cy, 0}, concrete);
    appendBox(hall, {-kHall, -cy, -0.01}, {-cx, cy, 0}, concrete);
    appendBox(carpet, {-cx, -cy, -0.01}, {cx, cy, 0}, scene.colors.carpet);
    add(hall, surface_id::kNone, kFlatPaint, true, Eigen::Matrix4d::Identity());
    add(carpet, surface_id::kCarpet, kCarpet, true, Eigen::Matrix4d::Identity());
    const std::vector<Mesh> lines = fieldLineMeshes(field, scene.colors.lines);
    const std::vector<Mesh> centerlines = fieldCenterlineSegments(field);
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const auto id = static_cast<std::uint16_t>(surface_id::kFirstLine + i);
      if (field.elements()[i].kind == LineKind::kCenterCircle) circle_id = id;
      add(lines[i], id, kFlatPaint, true, Eigen::Matrix4d::Identity());
    }
    // Far away a line is narrower than a cube texel and its triangles cover no texel
    // center; its centerline drawn as 1-texel GL lines keeps it in the id image (not in
    // the color, which shows what the triangles cover).
    for (std::size_t i = 0; i < centerlines.size(); ++i) {
      add(centerlines[i], static_cast<std::uint16_t>(surface_id::kFirstLine + i), kFlatPaint, true,
          Eigen::Matrix4d::Identity());
      items.back().primitive = GL_LINES;
      items.back().ids_only = true;
    }

    add(loadGltfMesh(scene.body_asset), surface_id::kOwnBody, kLitSolid, false,
        Eigen::Matrix4d::Identity(), true);
    for (std::size_t i = 0; i < scene.robots.size(); ++i) {
      add(loadGltfMesh(scene.robots[i].asset_path),
          static_cast<std::uint16_t>(surface_id::kFirstRobot + i), kLitSolid, false,
          liftPose(scene.robots[i].field_from_asset));
    }
    if (!scene.goal_asset.empty()) {
      const Mesh goal = loadGltfMesh(scene.goal_asset);
      for (const double side : {1.0, -1.0}) {
        // The asset's goal mouth faces +x from its origin on the goal line; the far goal is turned.
        const Pose2 pose(side * f.length_m / 2, 0.0, side > 0 ? M_PI : 0.0);
        add(goal, surface_id::kGoal, kLitSolid, false, liftPose(pose));
      }
    }
    if (scene.ball_m) {
      Mesh ball;
      const double r = scene.ball_radius_m;
      appendSphere(ball, r, {0.95, 0.75, 0.10});
      Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
      m.block<3, 1>(0, 3) = Eigen::Vector3d(scene.ball_m->x(), scene.ball_m->y(), r);
      add(ball, surface_id::kBall, kLitSolid, false, m);
    }
    for (std::size_t i = 0; i < scene.clutter.size(); ++i) {
      const ClutterBox& c = scene.clutter[i];
      Mesh box;
      appendBox(box, {-c.size_m.x() / 2, -c.size_m.y() / 2, 0},
                {c.size_m.x() / 2, c.size_m.y() / 2, c.size_m.z()}, c.color);
      add(box, static_cast<std::uint16_t>(surface_id::kFirstClutter + i), kLitSolid, false,
          liftPose(Pose2(c.center_m.x(), c.center_m.y(), c.yaw_rad)));
    }
  }

  static void appendSphere(Mesh& mesh, double r, const Eigen::Vector3d& color) {
    constexpr int kRings = 12, kSegments = 24;
    const auto at = [&](int ring, int seg) {
      const double th = M_PI * ring / kRings, ph = 2 * M_PI * seg / kSegments;
      return Eigen::Vector3d(r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph),
                             r * std::cos(th));
    };
    for (int i = 0; i < kRings; ++i) {
      for (int j = 0; j < kSegments; ++j) {
        const Eigen::Vector3d a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1),
                              d = at(i, j + 1);
        for (const auto& tri :
             {std::array<Eigen::Vector3d, 3>{a, b, c}, std::array<Eigen::Vector3d, 3>{a, c, d}}) {
          for (const Eigen::Vector3d& p : tri) {
            const Eigen::Vector3f n = p.normalized().cast<float>();
            mesh.vertices.push_back({{float(p.x()), float(p.y()), float(p.z())},
                                     {n.x(), n.y(), n.z()},
                                     {float(color.x()), float(color.y()), float(color.z())}});
          }
        }
      }
    }
  }

  void buildCube() {
    glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
    cube_color = gl::makeTexture();
    glBindTexture(GL_TEXTURE_CUBE_MAP, cube_color.get());
    const int levels = 1 + static_cast<int>(std::floor(std::log2(face_px)));
    glTexStorage2D(GL_TEXTURE_CUBE_MAP, levels, GL_RGBA8, face_px, face_px);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    cube_ids = gl::makeTexture();
    glBindTexture(GL_TEXTURE_CUBE_MAP, cube_ids.get());
    glTexStorage2D(GL_TEXTURE_CUBE_MAP, 1, GL_R16UI, face_px, face_px);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    cube_depth = gl::makeRenderbuffer();
    glBindRenderbuffer(GL_RENDERBUFFER, cube_depth.get());
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, face_px, face_px);
    cube_fbo = gl::makeFramebuffer();
    glBindFramebuffer(GL_FRAMEBUFFER, cube_fbo.get());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                              cube_depth.get());
    gl::check("cube targets");
  }

  void buildWarp() {
    const int sw = width * ss, sh = height * ss;
    // The ray of every sample, rows in OpenCV order; the faces and face areas they use.
    std::vector<float> table(static_cast<std::size_t>(sw) * sh * 4, 0.0f);
    constexpr int kMarginTexels = 16;  // mip filtering and seams reach past the sampled area
    std::array<std::array<float, 4>, 6> box;
    for (auto& b : box) b = {1e9f, 1e9f, -1e9f, -1e9f};
    for (int j = 0; j < sh; ++j) {
      for (int i = 0; i < sw; ++i) {
        const Eigen::Vector2d px((i + 0.5) / ss - 0.5, (j + 0.5) / ss - 0.5);
        const std::optional<Ray> ray = camera.backProject(px);
        if (!ray) continue;
        const Eigen::Vector3f d = ray->direction.cast<float>();
        float* t = &table[(static_cast<std::size_t>(j) * sw + i) * 4];
        t[0] = d.x();
        t[1] = d.y();
        t[2] = d.z();
        t[3] = 1.0f;
        float s = 0, tt = 0;
        auto& b = box[static_cast<std::size_t>(cubeFace(d, &s, &tt))];
        b = {std::min(b[0], s), std::min(b[1], tt), std::max(b[2], s), std::max(b[3], tt)};
      }
    }
    for (int f = 0; f < 6; ++f) {
      const auto& b = box[static_cast<std::size_t>(f)];
      FaceUse& u = faces[static_cast<std::size_t>(f)];
      u.used = b[0] <= b[2];
      if (!u.used) continue;
      u.x0 = std::max(0, static_cast<int>(std::floor(b[0] * face_px)) - kMarginTexels);
      u.y0 = std::max(0, static_cast<int>(std::floor(b[1] * face_px)) - kMarginTexels);
      u.x1 = std::min(face_px, static_cast<int>(std::ceil(b[2] * face_px)) + kMarginTexels);
      u.y1 = std::min(face_px, static_cast<int>(std::ceil(b[3] * face_px)) + kMarginTexels);
    }

    rays = gl::makeTexture();
    glBindTexture(GL_TEXTURE_2D, rays.get());
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, sw, sh);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, sw, sh, GL_RGBA, GL_FLOAT, table.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);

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
      throw std::runtime_error("warp framebuffer incomplete");
    }
    empty_vao = gl::makeVertexArray();
    color_readback.resize(static_cast<std::size_t>(sw) * sh * 4);
    id_readback.resize(static_cast<std::size_t>(sw) * sh);
  }

  void drawCube(const Pose2& field_from_robot) {
    const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glBindFramebuffer(GL_FRAMEBUFFER, cube_fbo.get());
    glViewport(0, 0, face_px, face_px);
    glUseProgram(scene_program.get());
    const GLuint prog = scene_program.get();
    const GLint loc_clip = glGetUniformLocation(prog, "u_clip_from_model");
    const GLint loc_field = glGetUniformLocation(prog, "u_field_from_model");
    const GLint loc_id = glGetUniformLocation(prog, "u_id");
    const GLint loc_shading = glGetUniformLocation(prog, "u_shading");
    glUniform1f(glGetUniformLocation(prog, "u_texture_amount"),
                static_cast<float>(scene.colors.carpet_texture));
    glUniform1ui(glGetUniformLocation(prog, "u_seed"), static_cast<GLuint>(scene.seed));

    const Eigen::Matrix4d field_from_robot4 = liftPose(field_from_robot);
    Eigen::Matrix4d viewpoint_from_field = field_from_robot4.inverse();
    viewpoint_from_field(2, 3) -= scene.mirror.viewpoint_height_m;
    const glm::mat4 proj = glm::perspective(glm::radians(90.0f), 1.0f, 0.02f, 400.0f);
    glEnable(GL_SCISSOR_TEST);
    for (int f = 0; f < 6; ++f) {
      const FaceUse& use = faces[static_cast<std::size_t>(f)];
      if (!use.used) continue;
      glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0,
                             GL_TEXTURE_CUBE_MAP_POSITIVE_X + f, cube_color.get(), 0);
      glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1,
                             GL_TEXTURE_CUBE_MAP_POSITIVE_X + f, cube_ids.get(), 0);
      glDrawBuffers(2, buffers);
      glScissor(use.x0, use.y0, use.x1 - use.x0, use.y1 - use.y0);
      const float sky[4] = {float(scene.colors.sky.x()), float(scene.colors.sky.y()),
                            float(scene.colors.sky.z()), 1};
      const GLuint none[4] = {0, 0, 0, 0};
      glClearBufferfv(GL_COLOR, 0, sky);
      glClearBufferuiv(GL_COLOR, 1, none);
      glClear(GL_DEPTH_BUFFER_BIT);
      const auto& [dir, up] = kFaces[static_cast<std::size_t>(f)];
      const Eigen::Matrix4d clip_from_viewpoint =
          fromGlm(proj * glm::lookAt(glm::vec3(0), dir, up));
      for (const bool floor_pass : {true, false}) {
        if (floor_pass) {
          glDisable(GL_DEPTH_TEST);
        } else {
          glEnable(GL_DEPTH_TEST);
          glDepthFunc(GL_LESS);
        }
        for (const DrawItem& item : items) {
          if (item.floor != floor_pass) continue;
          const Eigen::Matrix4d field_from_model =
              item.moves_with_camera ? Eigen::Matrix4d(field_from_robot4 * item.field_from_model)
                                     : item.field_from_model;
          const Eigen::Matrix4f clip =
              (clip_from_viewpoint * viewpoint_from_field * field_from_model).cast<float>();
          const Eigen::Matrix4f model = field_from_model.cast<float>();
          glUniformMatrix4fv(loc_clip, 1, GL_FALSE, clip.data());
          glUniformMatrix4fv(loc_field, 1, GL_FALSE, model.data());
          glUniform1ui(loc_id, item.id);
          glUniform1i(loc_shading, item.shading);
          glColorMaski(0, !item.ids_only, !item.ids_only, !item.ids_only, !item.ids_only);
          glBindVertexArray(item.vao.get());
          glDrawArrays(item.primitive, 0, item.count);
        }
      }
    }
    glColorMaski(0, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDisable(GL_SCISSOR_TEST);
    glBindTexture(GL_TEXTURE_CUBE_MAP, cube_color.get());
    glGenerateMipmap(GL_TEXTURE_CUBE_MAP);
    gl::check("cube pass");
  }

  void drawWarp() {
    const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glBindFramebuffer(GL_FRAMEBUFFER, warp_fbo.get());
    glDrawBuffers(2, buffers);
    glViewport(0, 0, width * ss, height * ss);
    glDisable(GL_DEPTH_TEST);
    const GLuint prog = warp_program.get();
    glUseProgram(prog);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, rays.get());
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_CUBE_MAP, cube_color.get());
    glActiveTexture(GL_TEXTURE2);
    glBindTexture(GL_TEXTURE_CUBE_MAP, cube_ids.get());
    glUniform1i(glGetUniformLocation(prog, "u_rays"), 0);
    glUniform1i(glGetUniformLocation(prog, "u_color"), 1);
    glUniform1i(glGetUniformLocation(prog, "u_ids"), 2);
    const Eigen::Vector3f outside = scene.colors.outside_mirror.cast<float>();
    glUniform3f(glGetUniformLocation(prog, "u_outside_color"), outside.x(), outside.y(),
                outside.z());
    glBindVertexArray(empty_vao.get());
    glDrawArrays(GL_TRIANGLES, 0, 3);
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

  bool sampleBlockHas(int u, int v, std::uint16_t id) const {
    const int sw = width * ss;
    for (int j = v * ss; j < (v + 1) * ss; ++j) {
      for (int i = u * ss; i < (u + 1) * ss; ++i) {
        if (id_readback[static_cast<std::size_t>(j) * sw + i] == id) return true;
      }
    }
    return false;
  }

  RenderedFrame finish(const Pose2& field_from_robot, int frame_index, bool keep_sample_ids) {
    const int sw = width * ss, sh = height * ss;
    RenderedFrame out;
    out.field_from_robot = field_from_robot;

    // Line mask: a pixel shows a line when any of its samples does.
    const auto first = surface_id::kFirstLine;
    const auto last = static_cast<std::uint16_t>(surface_id::kFirstLine + field.elements().size());
    out.line_mask = cv::Mat::zeros(height, width, CV_8U);
    for (int j = 0; j < sh; ++j) {
      const std::uint16_t* row = &id_readback[static_cast<std::size_t>(j) * sw];
      std::uint8_t* mask = out.line_mask.ptr<std::uint8_t>(j / ss);
      for (int i = 0; i < sw; ++i) {
        if (row[i] >= first && row[i] < last) mask[i / ss] = 255;
      }
    }

    // Circle visibility: points along the circle's centerline whose pixel shows it.
    constexpr int kCirclePoints = 720;
    const Pose2 robot_from_field = field_from_robot.inverse();
    int seen = 0;
    for (int k = 0; k < kCirclePoints; ++k) {
      const double phi = 2 * M_PI * (k + 0.5) / kCirclePoints;
      const Eigen::Vector2d p =
          scene.field.center_circle_radius_m * Eigen::Vector2d(std::cos(phi), std::sin(phi));
      const std::optional<Eigen::Vector2d> px = camera.floorToPixel(robot_from_field * p);
      if (!px) continue;
      const int u = static_cast<int>(std::lround(px->x())),
                v = static_cast<int>(std::lround(px->y()));
      if (u < 0 || v < 0 || u >= width || v >= height) continue;
      if (sampleBlockHas(u, v, circle_id)) ++seen;
    }
    out.circle_visible = static_cast<double>(seen) / kCirclePoints;
    if (keep_sample_ids) out.sample_ids = cv::Mat(sh, sw, CV_16U, id_readback.data()).clone();

    // Color: average the samples (in 8 bits, exact to rounding), then the sensor.
    // The work images are members: reusing them saves the page faults of ~30 MB of fresh
    // buffers per frame, which cost more than the arithmetic.
    const cv::Mat rgba(sh, sw, CV_8UC4, color_readback.data());
    cv::cvtColor(rgba, work_bgr_ss, cv::COLOR_RGBA2BGR);
    cv::resize(work_bgr_ss, work_bgr8, cv::Size(width, height), 0, 0, cv::INTER_AREA);
    work_bgr8.convertTo(work_bgr, CV_32FC3, 1.0 / 255.0);
    applySensor(work_bgr, frame_index);
    work_bgr.convertTo(out.image, CV_8UC3, 255.0);
    return out;
  }

  // Exposure times vignetting, per pixel: brightness falls with the squared radius
  // towards the mirror rim.
  cv::Mat sensorGain() const {
    const SensorEffects& s = scene.sensor;
    const double rim = camera.rimRadiusPx();
    cv::Mat gain(height, width, CV_32FC3);
    for (int v = 0; v < height; ++v) {
      cv::Vec3f* row = gain.ptr<cv::Vec3f>(v);
      for (int u = 0; u < width; ++u) {
        const double r2 = (Eigen::Vector2d(u, v) - camera.center()).squaredNorm() / (rim * rim);
        const auto g = static_cast<float>(s.exposure * (1.0 - s.vignetting * std::min(1.0, r2)));
        row[u] = cv::Vec3f(g, g, g);
      }
    }
    return gain;
  }

  void applySensor(cv::Mat& bgr, int frame_index) {
    const SensorEffects& s = scene.sensor;
    cv::multiply(bgr, gain, bgr);
    if (s.blur_sigma_px > 0) cv::GaussianBlur(bgr, bgr, cv::Size(0, 0), s.blur_sigma_px);
    if (s.noise_sigma > 0) {
      cv::RNG rng(scene.seed * 1000003ull + static_cast<std::uint64_t>(frame_index));
      work_noise.create(bgr.size(), CV_32FC3);
      rng.fill(work_noise, cv::RNG::NORMAL, 0.0, s.noise_sigma / 255.0);
      bgr += work_noise;
    }
  }
};

OmniRenderer::OmniRenderer(const Scene& scene) : impl_(std::make_unique<Impl>(scene)) {}
OmniRenderer::~OmniRenderer() = default;

RenderedFrame OmniRenderer::render(const Pose2& field_from_robot, int frame_index,
                                   bool keep_sample_ids) {
  Impl& r = *impl_;
  r.context.makeCurrent();
  auto t0 = Clock::now();
  r.drawCube(field_from_robot);
  glFinish();
  r.timing.cube_ms = msSince(t0);
  t0 = Clock::now();
  r.drawWarp();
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

}  // namespace omnipitch

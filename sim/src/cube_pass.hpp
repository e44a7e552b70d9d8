#pragma once
// The renderer's cube pass: the scene's objects (scene_objects.hpp) drawn into a cube of
// six faces at the viewpoint (cubeFaceAxes: each a layer of 2D array textures, square or
// as many texels along each axis as its samples need), as color, surface id and depth, only inside
// the rectangle of each face that the warp samples (SampleTables::faces). The warp reads
// the three at each sample's ray; docs/renderer.md says how the passes fit together.

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

#include "gl.hpp"
#include "omnipitch/field/pose2.hpp"
#include "omnipitch/sim/scene.hpp"
#include "sample_tables.hpp"

namespace omnipitch {

// The cube's projection planes, metres: the near one inside the camera robot's body
// (nothing nearer is seen), the far one past any hall a scene draws.
inline constexpr float kCubeNearM = 0.02f;
inline constexpr float kCubeFarM = 400.0f;

class CubePass {
 public:
  /// Needs a current GL context; uploads the scene's meshes.
  /// The cube is drawn around (0, 0, viewpoint_height_m) in the robot frame.
  CubePass(const Scene& scene, double viewpoint_height_m, const SampleTables& tables);

  /// Draws the objects at the pose: those that move with the camera robot when
  /// `camera_body` (the warp's bake of the body), the others otherwise.
  /// `frame_offset`: an instant this many frames from frame_index's (an exposure's): moving
  /// objects stand where their poses of the neighbouring frames put them, linearly between.
  void draw(const Pose2& field_from_robot, int frame_index, bool camera_body = false,
            double frame_offset = 0.0);

  /// The slice of the depth range the last draw wrote (shaders.hpp, kDepthSlices).
  float depthBase() const { return depth_base_; }
  GLuint color() const { return color_.get(); }
  GLuint ids() const { return ids_.get(); }
  GLuint depth() const { return depth_.get(); }

 private:
  struct DrawItem {
    gl::VertexArray vao;
    gl::Buffer vbo;
    GLsizei count = 0;
    std::uint16_t id = 0;
    bool moves_with_camera = false;  // the camera robot's body: model frame = robot frame
    Eigen::Matrix4d field_from_model = Eigen::Matrix4d::Identity();
    std::vector<Pose2> per_frame;  // a moving object: where it stands in each frame (poseAt)
  };

  void setLight(const Pose2& field_from_robot) const;

  Lighting lighting_;
  double viewpoint_height_m_;
  int layer_width_, layer_height_;
  std::array<CubeFaceAxes, 6> axes_;
  std::array<FaceUse, 6> faces_;
  gl::Program program_;
  std::vector<DrawItem> items_;
  gl::Texture color_, ids_, depth_;
  gl::Framebuffer fbo_;
  // The cube's depth is cleared once every kDepthSlices frames: frame k after a clear
  // draws its depth into slice [1 - (k + 1) / n, 1 - k / n) of the depth range, nearer
  // than every earlier frame's, so those neither hide this frame's objects nor count as
  // objects (DEPTH_TO_DISTANCE). A full clear writes every texel of the used layers,
  // about 8 ms a frame on llvmpipe with five square 1920 px faces.
  int depth_slot_ = 0;
  float depth_base_ = 0.0f;
};

}  // namespace omnipitch

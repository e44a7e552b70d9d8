#pragma once
// The renderer's warp pass: every sample of the image (SampleTables) is shaded in one draw,
// the floor at its floor point (the field's lines, the carpet texture, the light) unless
// the cube (CubePass) holds an object of this frame nearer along its ray, the sky above
// the horizon, the camera robot's body from a bake made once. It writes each sample's
// color and surface id, which readBack() brings to the CPU.

#include <opencv2/core.hpp>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cube_pass.hpp"
#include "gl.hpp"
#include "omnipitch/field/field_model.hpp"
#include "omnipitch/field/pose2.hpp"
#include "omnipitch/sim/scene.hpp"
#include "sample_tables.hpp"

namespace omnipitch {

class WarpPass {
 public:
  /// Needs a current GL context; uploads the tables, the field's lines, the candidate
  /// grid and the carpet texture (floor_tables.hpp).
  WarpPass(const Scene& scene, const FieldModel& field, const SampleTables& tables);

  /// Draws the camera robot's body alone into `cube` (it does not move in the robot
  /// frame, so any pose will do) and keeps what each sample sees of it.
  void bakeBody(CubePass& cube);
  /// The frame at the pose, from the cube's last draw.
  void draw(const Pose2& field_from_robot, const CubePass& cube);
  /// The samples' RGBA and surface ids into colorSamples() and idSamples().
  void readBack();

  /// The last read-back, one element per sample (CV_8UC4 and CV_16U, over buffers the
  /// pass keeps: overwritten by the next readBack()).
  cv::Mat colorSamples() { return cv::Mat(sh_, sw_, CV_8UC4, color_readback_.data()); }
  cv::Mat idSamples() { return cv::Mat(sh_, sw_, CV_16U, id_readback_.data()); }

 private:
  void setStaticUniforms(const Scene& scene, const FieldModel& field);
  void uploadGrid(const Scene& scene, const FieldModel& field);
  void uploadCarpet(const Scene& scene);
  void uploadPaintDistance(const FieldModel& field, const FieldSpec& spec);  // "baked"
  GLint uniform(const std::string& name) const;                              // the warp program's
  void bindInputs(const CubePass& cube) const;

  int sw_, sh_;
  std::array<CubeFaceAxes, 6> face_axes_;  // the cube's (SampleTables::faceAxes)
  std::array<FaceUse, 6> faces_;           // and their sizes (SampleTables::faces)
  gl::Program warp_program_, bake_program_;
  gl::Texture rays_, floor_, body_, grid_, carpet_, paint_distance_, paint_ids_;
  gl::Texture out_color_, out_ids_;
  gl::Framebuffer fbo_;
  gl::VertexArray empty_vao_;
  GLint loc_field_t_ = -1, loc_field_r_ = -1, loc_depth_base_ = -1;
  std::vector<std::uint8_t> color_readback_;
  std::vector<std::uint16_t> id_readback_;
};

}  // namespace omnipitch

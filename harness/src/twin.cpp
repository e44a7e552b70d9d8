#include "omnipitch/harness/twin.hpp"

#include <opencv2/imgproc.hpp>

#include <memory>

#include "omnipitch/common/error.hpp"
#include "omnipitch/mirror/calibration_camera.hpp"
#include "omnipitch/sim/omni_renderer.hpp"

namespace omnipitch {
namespace {

// Distance (px) from each pixel to the nearest non-zero pixel of `mask`.
cv::Mat distanceTo(const cv::Mat& mask) {
  cv::Mat inverse = mask == 0, distance;
  cv::distanceTransform(inverse, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  return distance;
}

// The band of a pixel's floor distance; -1 outside every band or off the calibration.
int bandOf(const RadialCalibration& c, const std::vector<double>& edges,
           const Eigen::Vector2d& px) {
  const std::optional<Eigen::Vector2d> floor = c.pixelToFloor(px);
  if (!floor) return -1;
  const double d = floor->norm();
  for (std::size_t b = 0; b + 1 < edges.size(); ++b)
    if (d >= edges[b] && d < edges[b + 1]) return static_cast<int>(b);
  return -1;
}

nlohmann::json bandJson(const TwinBand& b) {
  const auto share = [](int part, int whole) {
    return whole > 0 ? nlohmann::json(static_cast<double>(part) / whole) : nlohmann::json(nullptr);
  };
  return {{"from_m", b.from_m},
          {"to_m", b.to_m},
          {"twin_edges", b.twin_edges},
          {"twin_matched", b.twin_matched},
          {"frame_edges", b.frame_edges},
          {"frame_explained", b.frame_explained},
          {"twin_matched_share", share(b.twin_matched, b.twin_edges)},
          {"frame_explained_share", share(b.frame_explained, b.frame_edges)}};
}

}  // namespace

TwinResult makeTwin(const cv::Mat& frame, const Localization& localization,
                    const cv::Mat& search_mask, const RadialCalibration& calibration,
                    const FieldSpec& field, const TwinOptions& options) {
  if (!localization.estimate.ok)
    throw InputError("twin: the frame has no pose (" +
                     std::string(poseFailureText(localization.estimate.failure)) + ")");
  TwinResult out;
  out.pose = localization.estimate.field_from_robot;

  // The scene: the field, seen through the calibration from the viewpoint's height; no
  // robots, no body (a real robot's body is not the rendered one), no noise.
  Scene scene;
  scene.source = "twin";
  scene.field = field;
  scene.camera =
      SceneCameraSpec{{},
                      "the frame's calibration",
                      std::make_shared<CalibrationCamera>(calibration, options.viewpoint_height_m,
                                                          frame.cols, frame.rows)};
  scene.trajectory = {out.pose};
  scene.goal_asset = options.goal_asset;
  scene.sensor.noise_sigma = 0;
  OmniRenderer renderer(scene);
  const RenderedFrame twin = renderer.render(out.pose, 0);
  out.twin = twin.image;
  out.twin_line_mask = twin.line_mask;

  // The twin's line edges: mask pixels with a 4-neighbour off the mask, where the frame
  // was searched.
  cv::Mat eroded;
  cv::erode(twin.line_mask, eroded, cv::getStructuringElement(cv::MORPH_CROSS, {3, 3}));
  cv::Mat twin_edges = (twin.line_mask > 0) & (eroded == 0);
  if (!search_mask.empty()) twin_edges &= search_mask != 0;
  const cv::Mat to_frame_edge = distanceTo(localization.edges.edges);
  const cv::Mat to_twin_edge = distanceTo(twin_edges);

  const std::vector<double>& edges = options.band_edges_m;
  for (std::size_t b = 0; b + 1 < edges.size(); ++b) out.bands.push_back({edges[b], edges[b + 1]});
  out.all = {edges.front(), edges.back()};
  for (int v = 0; v < twin_edges.rows; ++v) {
    for (int u = 0; u < twin_edges.cols; ++u) {
      if (!twin_edges.at<std::uint8_t>(v, u)) continue;
      const int b = bandOf(calibration, edges, Eigen::Vector2d(u, v));
      if (b < 0) continue;
      const bool matched = to_frame_edge.at<float>(v, u) <= options.match_px;
      for (TwinBand* t : {&out.bands[static_cast<std::size_t>(b)], &out.all}) {
        ++t->twin_edges;
        t->twin_matched += matched ? 1 : 0;
      }
    }
  }
  const std::vector<Eigen::Vector2d> kept = keptEdgePixels(localization);
  for (const Eigen::Vector2d& p : kept) {
    const int b = bandOf(calibration, edges, p);
    const int u = static_cast<int>(std::lround(p.x())), v = static_cast<int>(std::lround(p.y()));
    if (b < 0 || u < 0 || v < 0 || u >= frame.cols || v >= frame.rows) continue;
    const bool explained = to_twin_edge.at<float>(v, u) <= options.match_px;
    for (TwinBand* t : {&out.bands[static_cast<std::size_t>(b)], &out.all}) {
      ++t->frame_edges;
      t->frame_explained += explained ? 1 : 0;
    }
  }

  // The frame with the twin's line edges (magenta) and its own kept edges (green), beside
  // the twin.
  cv::Mat left = frame.clone();
  left.setTo(cv::Scalar(255, 0, 255), twin_edges);
  for (const Eigen::Vector2d& p : kept) {
    const cv::Point q(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())));
    if (q.x >= 0 && q.y >= 0 && q.x < left.cols && q.y < left.rows)
      left.at<cv::Vec3b>(q) = {0, 255, 0};
  }
  cv::hconcat(left, out.twin, out.side_by_side);
  return out;
}

nlohmann::json toJson(const TwinResult& twin) {
  nlohmann::json bands = nlohmann::json::array();
  for (const TwinBand& b : twin.bands) bands.push_back(bandJson(b));
  return {{"pose", {twin.pose.x(), twin.pose.y(), twin.pose.theta}},
          {"bands", bands},
          {"all", bandJson(twin.all)}};
}

}  // namespace omnipitch

#include "frame_source.hpp"

#include <fmt/format.h>

#include <utility>

#include "commands.hpp"
#include "omnipitch/calib/center_check.hpp"
#include "omnipitch/common/error.hpp"
#include "omnipitch/localizer/image_file.hpp"

namespace omnipitch {

void addFrameSourceOptions(CLI::App* cmd, FrameSourceOptions& o) {
  CLI::Option_group* camera =
      cmd->add_option_group("camera", "how pixels map to the floor: exactly one of");
  camera->add_option("--mirror", o.mirror_path,
                     "mirror spec: rectify through its degree-8 radial calibration");
  camera->add_option(
      "--calib", o.calib_path,
      "radial calibration (omnipitch mirror calibrate, calib fit) instead of --mirror");
  camera->require_option(1);
  cmd->add_option("--field", o.field_path, "field spec (JSON, see scenes/fields/)")->required();
  cmd->add_option("--canny", o.canny, "Canny backend: cpu or opencl")
      ->check(CLI::IsMember({"cpu", "opencl"}));
  addCannyThresholdsOption(cmd, o.canny_thresholds);
  cmd->add_option("--mask", o.mask_path,
                  "PNG, 0 where pixels are never searched (struts, the robot's body); "
                  "`calib mask` derives one from frames; and-ed with the calibration's own");
  cmd->add_option("--body-radius", o.body_radius_m,
                  "metres: the floor the robot's own body hides around it, not searched "
                  "(default 0.7, the rendered robot's 0.64 and a margin; with a calibration "
                  "that carries its mask: 0, the mask holds the body)")
      ->check(finiteIn(0, 100));
}

FrameSource::FrameSource(const FrameSourceOptions& options)
    : options_(options), field_(loadFieldSpec(options.field_path)), field_model_(field_) {
  if (!options.mirror_path.empty()) {
    const OmniCamera camera(loadMirrorSpec(options.mirror_path));
    calibration_ = calibrateCamera(camera).calibration;
    rim_px_ = camera.rimRadiusPx();
    size_ = {camera.spec().width, camera.spec().height};
  } else {
    calibration_ = RadialCalibration::load(options.calib_path);
  }
  localizer_options_.canny.backend = parseCannyBackend(options.canny);
  parseCannyThresholds(options.canny_thresholds, localizer_options_.canny);
}

cv::Mat FrameSource::read(const std::string& path) {
  cv::Mat frame = readImageFile(path, ImageColor::kBgr);
  if (options_.mirror_path.empty())
    calibration_->checkFrame(path, frame.cols, frame.rows, options_.calib_path);
  if (!localizer_) {
    if (!size_.empty() && frame.size() != size_) {
      throw InputError(path + ": image is " + std::to_string(frame.cols) + "x" +
                       std::to_string(frame.rows) + ", the mirror spec says " +
                       std::to_string(size_.width) + "x" + std::to_string(size_.height));
    }
    size_ = frame.size();
    localizer_ = makeLocalizer();
  } else if (frame.size() != size_) {
    throw InputError(path + ": image size differs from the first image's");
  }
  return frame;
}

void FrameSource::useCalibration(RadialCalibration calibration) {
  calibration_ = std::move(calibration);
  if (localizer_) localizer_ = makeLocalizer();
}

LocalizerSetup FrameSource::localizerSetup() const {
  LocalizerSetup setup;
  setup.image_size = size_;
  setup.rim_px = rim_px_;
  setup.body_radius_m = options_.body_radius_m;
  setup.mask_path = options_.mask_path;
  setup.options = localizer_options_;
  return setup;
}

std::unique_ptr<Localizer> FrameSource::makeLocalizer() const {
  return std::make_unique<Localizer>(
      omnipitch::makeLocalizer(*calibration_, field_, localizerSetup()));
}

void warnIfCalibrationOff(const FrameSource& source, const std::vector<RefineFrame>& frames,
                          std::ostream& err) {
  const std::optional<CenterCheck> check =
      checkCenter(source.calibration(), NearestLineGrid(source.fieldModel()), frames);
  if (check) err << centerCheckWarning(*check);
}

}  // namespace omnipitch

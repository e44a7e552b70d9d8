// consumer CALIB.json FIELD.json FRAME.png: the pose of one frame, as robot code gets it
// from the installed libraries. Exit 0 with a pose whose line points fit the field, and
// the tracker, started on it, holding it on the same frame again.
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <exception>

#include "omnipitch/calib/center_fit.hpp"
#include "omnipitch/localizer/localizer.hpp"
#include "omnipitch/localizer/localizer_setup.hpp"
#include "omnipitch/tracker/tracker.hpp"

int main(int argc, char** argv) {
  using namespace omnipitch;
  if (argc != 4) {
    std::fprintf(stderr, "usage: consumer CALIB.json FIELD.json FRAME.png\n");
    return 2;
  }
  try {
    const RadialCalibration calibration = RadialCalibration::load(argv[1]);
    const cv::Mat frame = cv::imread(argv[3], cv::IMREAD_COLOR);
    if (frame.empty()) throw std::runtime_error(std::string(argv[3]) + ": cannot read");
    LocalizerSetup setup;
    setup.image_size = frame.size();
    const Localizer localizer = makeLocalizer(calibration, loadFieldSpec(argv[2]), setup);
    const Localization r = localizer.localize(frame);
    // A symbol of the calibration library, so the link of both components is exercised.
    const std::vector<RadialSample> radii = radialSamples({{{3.0, 4.0}, 1.0}}, {0.0, 0.0});
    std::printf("pose %s: (%.3f, %.3f, %.2f deg), fit median %.3f m; sample radius %.1f px\n",
                r.estimate.ok ? "found" : "NOT found", r.estimate.field_from_robot.x(),
                r.estimate.field_from_robot.y(), r.estimate.field_from_robot.theta * 180 / M_PI,
                r.fit.median_distance_m, radii.front().radius_px);
    // The tracker on the same frame twice, standing still: it starts at the localizer's
    // pose and holds it.
    Tracker tracker(localizer, TrackerOptions{}, StartHalf::kAny);
    tracker.track(frame, std::nullopt);
    const TrackResult t = tracker.track(frame, Pose2());
    const double moved_m = (t.field_from_robot.t - r.estimate.field_from_robot.t).norm();
    std::printf("tracker: %s, %.3f m from the localizer's pose\n", trackStatusText(t.status),
                moved_m);
    // 10 cm: the real-frames test's bar for these frames (Canny finds both line borders).
    return r.estimate.ok && r.fit.median_distance_m <= 0.10 && radii.front().radius_px == 5.0 &&
                   t.status == TrackStatus::kTracking && moved_m <= 0.05
               ? 0
               : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}

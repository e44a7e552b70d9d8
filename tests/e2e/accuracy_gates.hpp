#pragma once
// The accuracy gates of CI, in one place. Each is a physical threshold with the reason it
// sits where it does; a change that breaks one has made the localizer worse.

namespace omnipitch::gates {

// With at least 70 % of the center circle in view (the reference paper's working case).
// The target: at least 95 % of frames get the right pose.
constexpr double kMinSuccessRate = 0.95;
// Folded position error: the median pixel at 4 m covers about 4.6 cm of floor radially
// (default mirror). Since the model fit's refinement is judged by its MSAC cost (not by
// its inlier count, which kept poses of the 5 cm hypothesis grid), every gated scene
// measures a median of 0.9-2.4 cm and a p95 of 2.8-4.3 cm (standard, the 118 spread
// poses, the ring stress scene, lab-like); the gates sit a centimetre or two above.
constexpr double kMaxPositionMedianM = 0.03;
// The 95th percentile includes far views where a pixel covers 10 cm and more.
constexpr double kMaxPositionP95M = 0.06;
// Heading: lines several metres long fix it to a tenth of a degree (measured: medians
// 0.07-0.14 degrees, p95 0.18-0.43); 1 degree moves a line 10 m away by 17 cm.
constexpr double kMaxHeadingMedianDeg = 0.3;
constexpr double kMaxHeadingP95Deg = 0.75;

// The paper's pipeline alone where the circle is mostly hidden (under 30 % in view): it
// must be seen to fail there, or the stress scene no longer stresses it. Measured 38 %
// success on the full ring scene; anything at 80 % or more means the occlusion is gone.
constexpr double kPaperMaxSuccessHidden = 0.8;
// The two Canny backends give the same edges up to a few pixels: poses from them agree
// to a centimetre and a tenth of a degree.
constexpr double kBackendAgreementM = 0.01;
constexpr double kBackendAgreementDeg = 0.1;

// A pose that gets past the confidence bar with a field spec or a calibration that does not
// match the frames (issue 14): within 0.3 m, or refused. Wrong poses were metres off.
constexpr double kMisfitMaxPositionM = 0.3;
// A calibration center 5-20 px off: the bar decided for it (the issues "Real frames from
// any robot" and "Speed by design"), no accepted pose more than 0.5 m off. Measured over
// whole trajectories by the studies misfit_center_whole_u and _v (docs/localizer.md); the
// gate holds it on 30 frames. The 0.3 m above stopped images 99.8 % alike: through the
// fitted cube faces one of the 30 frames at 15 px off in u is posed 0.42 m off (0.28 m
// through the square faces); over the whole trajectory 0.42 m gets through there with the
// fitted faces and the baked floor, 0.40 m with the square faces and the analytic floor.
constexpr double kMisfitCenterMaxPositionM = 0.5;

// Over time (the tracker, `eval --track`), errors unfolded: the pose itself must be right,
// on the robot's half. Issue 13's gates: on the standard path with odometry the absolute
// position p95 within 5 cm (the single-frame localizer's folded p95 on the demo is 7.1 cm:
// the odometry and the fit at the prediction must beat it, not merely match it) and the
// heading p95 within half a degree.
constexpr double kTrackMaxPositionP95M = 0.05;
constexpr double kTrackMaxHeadingP95Deg = 0.5;
// With the circle hidden for seconds the lines left in view must hold the track: issue
// 13's 10 cm (a tenth of the single-frame success bar), no frame lost.
constexpr double kTrackMaxPositionP95OccludedM = 0.10;
// After the first second, on the right half in 99 % of the frames (alone, the single-frame
// localizer names it in 65 %: it cannot tell).
constexpr double kTrackMinRightHalf = 0.99;
// The worst frame of a track through slipping wheels (the tracking issue's goal: 12 cm).
constexpr double kTrackMaxPositionSlipM = 0.12;
// A kidnapped robot is right again within a second (30 frames at 30 fps), also after the
// mirrored kidnap when it has a heading sensor.
constexpr int kTrackMaxFramesToRecovery = 30;

}  // namespace omnipitch::gates

# Evaluation on rendered scenes and recorded poses, its reports, sweeps; mirror info and
# the localizer's debug pictures.
omnipitch_library(harness INSTALL
  SOURCES src/mirror_info.cpp src/pose_csv.cpp src/evaluation.cpp
          src/eval_report.cpp src/eval_output.cpp src/localize_debug.cpp src/sweep_grid.cpp src/sweep_result.cpp src/sweep_report.cpp
          src/sweep_folder.cpp src/sweep_run.cpp src/track_csv.cpp
          src/score_estimates.cpp src/twin.cpp src/odometry_noise.cpp
  PUBLIC_DEPS omnipitch::scoring omnipitch::sim omnipitch::localizer omnipitch::tracker
              omnipitch::calib omnipitch::report
              nlohmann_json::nlohmann_json
  PRIVATE_DEPS fmt::fmt opencv_imgcodecs opencv_imgproc)

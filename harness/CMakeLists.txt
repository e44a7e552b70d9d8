omnipitch_library(harness
  SOURCES src/cli.cpp src/mirror_commands.cpp src/mirror_info.cpp src/pose_csv.cpp src/render_command.cpp
          src/localize_command.cpp src/localize_debug.cpp src/scoring.cpp src/stress_scene.cpp src/evaluation.cpp src/plot.cpp src/eval_report.cpp src/eval_command.cpp src/sweep.cpp src/sweep_command.cpp src/calibration_sources.cpp src/calib_command.cpp
  PUBLIC_DEPS omnipitch::field omnipitch::mirror omnipitch::sim omnipitch::localizer
              nlohmann_json::nlohmann_json
  PRIVATE_DEPS CLI11::CLI11 opencv_imgcodecs opencv_imgproc)

add_executable(omnipitch app/main.cpp)
target_link_libraries(omnipitch PRIVATE omnipitch::harness)
omnipitch_configure_target(omnipitch)

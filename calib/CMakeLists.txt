# Calibration from what a team records: samples, distance tables, carpet images, OCamCalib
# files, the mirror center; a calibration refined on frames of a known field, which the
# localizer observes (so calib uses the localizer). No renderer. The nonlinear fits run on
# Ceres Solver.
omnipitch_library(calib INSTALL
  SOURCES src/distance_table.cpp src/carpet.cpp src/ocam.cpp src/center_fit.cpp src/calibrate.cpp
          src/refine.cpp src/localizing_observer.cpp src/mirror_image.cpp
          src/center_check.cpp src/radial_law.cpp src/bootstrap.cpp
  PUBLIC_DEPS omnipitch::localizer omnipitch::mirror omnipitch::field opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_imgcodecs Ceres::ceres)

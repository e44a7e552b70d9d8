# Calibration from what a team records: samples, distance tables, carpet images, OCamCalib
# files, the mirror center; a calibration refined on frames of a known field. Below the
# localizer's users, beside it: no renderer.
omnipitch_library(calib INSTALL
  SOURCES src/distance_table.cpp src/carpet.cpp src/ocam.cpp src/center_fit.cpp src/calibrate.cpp
          src/refine.cpp
  PUBLIC_DEPS omnipitch::mirror omnipitch::field opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_imgcodecs)

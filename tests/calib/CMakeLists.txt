omnipitch_test(calib SOURCES sources_test.cpp center_fit_test.cpp calibrate_test.cpp refine_test.cpp
  DEPS omnipitch::calib opencv_imgproc)

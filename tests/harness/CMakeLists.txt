omnipitch_test(harness LONG_CASES SOURCES sweep_test.cpp score_test.cpp track_mode_test.cpp
  odometry_noise_test.cpp
  error_contract_test.cpp DEPS omnipitch::harness omnipitch::cli
  opencv_imgcodecs opencv_imgproc)

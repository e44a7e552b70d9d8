# cv::omnidir (OpenCV contrib) is the independent reference implementation of the unified
# model; only the tests link OpenCV, the mirror library itself does not.
omnipitch_test(mirror
  SOURCES mirror_spec_test.cpp omni_camera_test.cpp reflection_test.cpp radial_calibration_test.cpp
          radial_model_test.cpp profile_camera_test.cpp
  DEPS omnipitch::mirror opencv_core opencv_ccalib)

# The rendered frames of the backend test come from sim: the tests may link it, the
# localizer library may not.
omnipitch_test(localizer SOURCES edge_detector_test.cpp edge_chains_test.cpp line_segments_test.cpp
  rectification_test.cpp hough_filter_test.cpp principal_angles_test.cpp center_circle_test.cpp model_fit_test.cpp
  DEPS omnipitch::localizer omnipitch::sim opencv_imgproc)

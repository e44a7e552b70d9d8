# No renderer here: synthetic images drawn with OpenCV, and the real frames of data/.
omnipitch_test(localizer SOURCES edge_detector_test.cpp edge_chains_test.cpp line_segments_test.cpp
  rectification_test.cpp hough_filter_test.cpp principal_angles_test.cpp center_circle_test.cpp
  model_fit_test.cpp pose_from_circle_test.cpp line_hypotheses_test.cpp localizer_test.cpp
  search_mask_test.cpp real_frames_test.cpp localizer_options_test.cpp image_file_test.cpp
  DEPS omnipitch::localizer omnipitch::scoring opencv_imgproc opencv_imgcodecs ZLIB::ZLIB)

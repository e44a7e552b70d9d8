# The localizer depends on field and mirror only, never on sim: it must run on real frames
# in a team's robot code, which links it without OpenGL.
omnipitch_library(localizer INSTALL
  SOURCES src/edge_detector.cpp src/edge_chains.cpp src/line_segments.cpp src/rectification.cpp
          src/hough_filter.cpp src/principal_angles.cpp src/center_circle.cpp
          src/pose_from_circle.cpp src/model_fit.cpp src/line_hypotheses.cpp src/localizer.cpp
          src/search_mask.cpp src/localizer_setup.cpp src/image_file.cpp
  PUBLIC_DEPS omnipitch::field omnipitch::mirror opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_imgcodecs ZLIB::ZLIB PNG::PNG JPEG::JPEG)

omnipitch_test(harness SOURCES cli_test.cpp scoring_test.cpp sweep_test.cpp calibration_sources_test.cpp DEPS omnipitch::harness opencv_imgcodecs opencv_imgproc)

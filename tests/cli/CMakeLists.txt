omnipitch_test(cli SOURCES cli_test.cpp DEPS omnipitch::cli opencv_imgcodecs opencv_imgproc)

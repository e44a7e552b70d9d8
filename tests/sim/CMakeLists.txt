omnipitch_test(sim SOURCES scene_test.cpp renderer_test.cpp motion_sensors_test.cpp DEPS omnipitch::sim opencv_imgcodecs opencv_imgproc)

omnipitch_test(sim SOURCES scene_test.cpp renderer_test.cpp gl_backend_test.cpp
               motion_sensors_test.cpp sensor_test.cpp sample_tables_test.cpp
               floor_tables_test.cpp ground_truth_test.cpp camera_render_test.cpp
               DEPS omnipitch::sim opencv_imgcodecs opencv_imgproc)
# sensor_test.cpp and sample_tables_test.cpp check the renderer's private sensor stage and
# CPU tables (sim/src/sensor.hpp, sample_tables.hpp).
target_include_directories(omnipitch_sim_tests PRIVATE ${PROJECT_SOURCE_DIR}/sim/src)
# The renderer's tests once more on the other backend: surfaceless EGL, where the default
# run takes OSMesa (GlContext's default). Tag [gl]: the tests that draw. Label long: the
# sanitizer run leaves them to the Release run; it still draws on EGL in
# "sim/OSMesa and EGL render the same bytes...".
catch_discover_tests(omnipitch_sim_tests TEST_SPEC "[gl]" TEST_PREFIX "sim-egl/"
                     PROPERTIES ENVIRONMENT "OMNIPITCH_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp-egl"
                                ENVIRONMENT_MODIFICATION "OMNIPITCH_GL=set:egl"
                                LABELS long)

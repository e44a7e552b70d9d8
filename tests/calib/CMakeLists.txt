omnipitch_test(calib SOURCES sources_test.cpp center_fit_test.cpp calibrate_test.cpp refine_test.cpp
  refine_jacobian_test.cpp mirror_image_test.cpp bootstrap_options_test.cpp
  DEPS omnipitch::calib opencv_imgproc opencv_imgcodecs)
# refine_jacobian_test checks the fit's private Jacobians (calib/src/refine_problem.hpp)
# with Ceres, whose glog defines a CHECK of its own: on its own, outside the unity batches.
set_source_files_properties(refine_jacobian_test.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON
                                                                SKIP_PRECOMPILE_HEADERS ON)
target_include_directories(omnipitch_calib_tests PRIVATE ${PROJECT_SOURCE_DIR}/calib/src)
target_link_libraries(omnipitch_calib_tests PRIVATE Ceres::ceres)

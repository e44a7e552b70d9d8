find_package(benchmark REQUIRED)

add_executable(mirror_bench mirror_bench.cpp)
target_link_libraries(mirror_bench PRIVATE omnipitch::mirror benchmark::benchmark)
target_compile_definitions(mirror_bench PRIVATE OMNIPITCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
omnipitch_configure_target(mirror_bench)

add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE omnipitch::sim)
target_compile_definitions(render_bench PRIVATE OMNIPITCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
omnipitch_configure_target(render_bench)

add_executable(localizer_bench localizer_bench.cpp)
target_link_libraries(localizer_bench PRIVATE omnipitch::harness opencv_imgproc)
target_compile_definitions(localizer_bench PRIVATE OMNIPITCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
omnipitch_configure_target(localizer_bench)

add_executable(eval_bench eval_bench.cpp)
target_link_libraries(eval_bench PRIVATE omnipitch::harness)
target_compile_definitions(eval_bench PRIVATE OMNIPITCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
omnipitch_configure_target(eval_bench)

add_executable(tracker_bench tracker_bench.cpp)
target_link_libraries(tracker_bench PRIVATE omnipitch::harness opencv_imgproc)
target_compile_definitions(tracker_bench PRIVATE OMNIPITCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
omnipitch_configure_target(tracker_bench)

add_executable(soak_bench soak_bench.cpp)
target_link_libraries(soak_bench PRIVATE omnipitch::harness)
target_compile_definitions(soak_bench PRIVATE OMNIPITCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
omnipitch_configure_target(soak_bench)

# The command line: parse, call the libraries, print. The only user of CLI11. A library
# (not installed) so that the tests run the commands in process.
omnipitch_library(cli
  SOURCES src/cli.cpp src/frame_source.cpp src/mirror_commands.cpp src/render_command.cpp
          src/localize_command.cpp src/track_command.cpp src/eval_command.cpp
          src/sweep_command.cpp src/calib_command.cpp src/refine_command.cpp
  PUBLIC_DEPS omnipitch::harness
  PRIVATE_DEPS CLI11::CLI11 fmt::fmt opencv_imgcodecs opencv_imgproc)
# CLI11 is header-only: each file that includes it compiled all of it (20-36 s a file).
# Two batches of 5 compile it twice, on CI's two cores at once.
set_target_properties(omnipitch_cli PROPERTIES UNITY_BUILD_BATCH_SIZE 5)

add_executable(omnipitch src/main.cpp)
target_link_libraries(omnipitch PRIVATE omnipitch::cli)
omnipitch_configure_target(omnipitch)
install(TARGETS omnipitch RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

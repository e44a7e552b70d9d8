omnipitch_test(cli LONG_CASES SOURCES cli_test.cpp DEPS omnipitch::cli opencv_imgcodecs opencv_imgproc)
# The real binary, each run in a process of its own (a crash or a hang is then a failed
# case, not a failed test run): bad input, under the sanitizers too; the same bytes from
# two processes and a sweep killed and resumed, Release properties (minutes of rendering
# under the sanitizers, which see the same code in the renderer's, the CLI's and the
# sweep's tests).
omnipitch_test(cli_process PREFIX cli LONG_CASES SOURCES bad_input_test.cpp
               DEPS nlohmann_json::nlohmann_json opencv_imgcodecs ZLIB::ZLIB)
set(process_tests omnipitch_cli_process_tests)
if(NOT OMNIPITCH_SANITIZE)
  omnipitch_test(cli_long PREFIX cli LABELS long SOURCES determinism_test.cpp sweep_resume_test.cpp
                 DEPS omnipitch::harness)
  list(APPEND process_tests omnipitch_cli_long_tests)
endif()
foreach(target ${process_tests})
  target_compile_definitions(${target} PRIVATE OMNIPITCH_CLI_BINARY="$<TARGET_FILE:omnipitch>")
  add_dependencies(${target} omnipitch)
endforeach()

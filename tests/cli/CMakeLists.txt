omnipitch_test(cli SOURCES cli_test.cpp DEPS omnipitch::cli opencv_imgcodecs opencv_imgproc)
# The real binary, each run in a process of its own (a crash or a hang is then a failed
# case, not a failed test run): bad input, and the same bytes from two processes.
omnipitch_test(cli_process PREFIX cli SOURCES bad_input_test.cpp determinism_test.cpp
               DEPS nlohmann_json::nlohmann_json opencv_imgcodecs)
target_compile_definitions(omnipitch_cli_process_tests
                           PRIVATE OMNIPITCH_CLI_BINARY="$<TARGET_FILE:omnipitch>")
add_dependencies(omnipitch_cli_process_tests omnipitch)

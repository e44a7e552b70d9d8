find_package(Catch2 2.13 REQUIRED)
include(Catch)

# omnipitch_test(MODULE SOURCES... DEPS...): one Catch2 executable per module folder; its
# test cases show up in ctest as "MODULE/<test case>".
function(omnipitch_test module)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  set(target omnipitch_${module}_tests)
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE Catch2::Catch2WithMain ${ARG_DEPS})
  target_compile_definitions(${target} PRIVATE OMNIPITCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support)
  omnipitch_configure_target(${target})
  catch_discover_tests(${target} TEST_PREFIX "${module}/"
                       PROPERTIES ENVIRONMENT "OMNIPITCH_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")
endfunction()

add_subdirectory(common)
add_subdirectory(field)
add_subdirectory(mirror)
add_subdirectory(sim)
add_subdirectory(localizer)
add_subdirectory(harness)
add_subdirectory(e2e)

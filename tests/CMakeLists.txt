find_package(Catch2 2.13 REQUIRED)
include(Catch)
# cv::omnidir (OpenCV contrib) is the mirror tests' independent reference; only they use it.
find_package(OpenCV 4 REQUIRED COMPONENTS ccalib)

# omnipitch_test(NAME [PREFIX P] [LABELS L...] [LONG_CASES] SOURCES... DEPS...): one Catch2
# executable; its test cases show up in ctest as "P/<test case>" (P: NAME, the module
# folder), with the ctest labels L. Label `long`: accuracy runs of hundreds of rendered frames, which the
# sanitizer run leaves to the Release run (scripts/test --sanitize). LONG_CASES: the
# executable's test cases tagged [long] get the label too, each a run of many frames
# whose code a shorter test case puts under the sanitizers as well (a comment at each
# names the shorter one).
function(omnipitch_test module)
  cmake_parse_arguments(ARG "LONG_CASES" "PREFIX" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT ARG_PREFIX)
    set(ARG_PREFIX ${module})
  endif()
  set(target omnipitch_${module}_tests)
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE Catch2::Catch2WithMain ${ARG_DEPS})
  target_compile_definitions(${target} PRIVATE OMNIPITCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support)
  omnipitch_configure_target(${target})
  omnipitch_precompiled_headers(${target} test)
  set(spec "")
  if(ARG_LONG_CASES)
    set(spec "~[long]")
    catch_discover_tests(${target} TEST_SPEC "[long]" TEST_PREFIX "${ARG_PREFIX}/"
                         PROPERTIES ENVIRONMENT "OMNIPITCH_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp"
                                    LABELS long ${ARG_LABELS})
  endif()
  catch_discover_tests(${target} TEST_SPEC "${spec}" TEST_PREFIX "${ARG_PREFIX}/"
                       PROPERTIES ENVIRONMENT "OMNIPITCH_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp"
                                  LABELS "${ARG_LABELS}")
endfunction()

# Without the renderer: the modules a team's robot code links.
add_subdirectory(common)
add_subdirectory(field)
add_subdirectory(mirror)
add_subdirectory(localizer)
add_subdirectory(calib)
add_subdirectory(scoring)
add_subdirectory(install)
if(OMNIPITCH_BUILD_SIM)
  add_subdirectory(sim)
  add_subdirectory(report)
  add_subdirectory(harness)
  add_subdirectory(tracker)
  add_subdirectory(e2e)
endif()
if(OMNIPITCH_BUILD_CLI)
  add_subdirectory(cli)
  add_subdirectory(slurm)
endif()

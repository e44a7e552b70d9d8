# The install tree as a team's project sees it (tests/install/consumer_test.sh). It builds
# a core tree of its own (a minute or two), so the sanitizer run leaves it out. Release:
# Debug's -g makes g++ slower than -O3 (localizer.cpp 8.2 s against 6.3 s).
if(NOT OMNIPITCH_SANITIZE)
  add_test(NAME "install/a project links the installed localizer, tracker and calib without OSMesa"
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/work Release)
  set_tests_properties("install/a project links the installed localizer, tracker and calib without OSMesa"
                       PROPERTIES TIMEOUT 900)
endif()

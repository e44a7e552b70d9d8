# The install tree as a team's project sees it (tests/install/consumer_test.sh). It builds
# a core tree of its own (a minute or two), so the sanitizer run leaves it out; a Debug
# one, which compiles in about half the time of Release and installs and links the same.
if(NOT OMNIPITCH_SANITIZE)
  add_test(NAME "install/a project links the installed localizer, tracker and calib without OSMesa"
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/work Debug)
  set_tests_properties("install/a project links the installed localizer, tracker and calib without OSMesa"
                       PROPERTIES TIMEOUT 900)
endif()

# The Slurm recipe of docs/sweeps.md on a one-node cluster of this machine (recipe_test.sh). A
# Release property: under the sanitizers it would test Slurm, not the project.
if(NOT OMNIPITCH_SANITIZE)
  set(name "slurm/the documented recipe: a 4-task job array and its afterok merge equal an unsharded run")
  add_test(NAME "${name}"
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/recipe_test.sh ${PROJECT_SOURCE_DIR}
                   $<TARGET_FILE:omnipitch> ${CMAKE_CURRENT_BINARY_DIR}/work)
  set_tests_properties("${name}" PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS long)
endif()

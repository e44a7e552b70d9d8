# Run at every build (cmake -P, from common/CMakeLists.txt): writes OUT with the project's
# version and the commit it is built from, "0.1.0 (git 0123456789ab)", "-dirty" when the
# tracked files differ from the commit, "(no git)" outside a checkout. The file is replaced
# only when the text changes, so an unchanged tree rebuilds nothing.
execute_process(COMMAND git describe --always --dirty --abbrev=12
                WORKING_DIRECTORY "${SOURCE_DIR}" OUTPUT_VARIABLE commit
                RESULT_VARIABLE status OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(status EQUAL 0 AND commit)
  set(text "${VERSION} (git ${commit})")
else()
  set(text "${VERSION} (no git)")
endif()
file(WRITE "${OUT}.new" "#define OMNIPITCH_VERSION_TEXT \"${text}\"\n")
execute_process(COMMAND ${CMAKE_COMMAND} -E copy_if_different "${OUT}.new" "${OUT}")
file(REMOVE "${OUT}.new")

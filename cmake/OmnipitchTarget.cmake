# Compile settings shared by every target of the project (and only by them: third-party
# headers are not built with our warning flags).
function(omnipitch_configure_target target)
  target_compile_features(${target} PUBLIC cxx_std_17)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(OMNIPITCH_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(OMNIPITCH_SANITIZE)
    target_compile_options(${target} PUBLIC -fsanitize=address,undefined -fno-omit-frame-pointer
                                            -fno-sanitize-recover=undefined)
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  endif()
endfunction()

# omnipitch_library(NAME SOURCES... DEPS...): the library target omnipitch_NAME, aliased
# omnipitch::NAME, with public headers under NAME/include.
function(omnipitch_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(omnipitch_${name} ${ARG_SOURCES})
  add_library(omnipitch::${name} ALIAS omnipitch_${name})
  target_include_directories(omnipitch_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                               PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(omnipitch_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  omnipitch_configure_target(omnipitch_${name})
endfunction()

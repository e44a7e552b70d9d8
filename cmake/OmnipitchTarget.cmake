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
    # -g1 (line tables) after the build type's -g: a sanitizer report needs files and lines,
    # not variables, and full debug information doubles the compile time under the sanitizers.
    # Assertions on, whatever the build type's NDEBUG: the sanitizers then also see the
    # checks of libstdc++ (_GLIBCXX_ASSERTIONS: bounds of operator[], front() of an empty
    # vector), of nlohmann::json (a const operator[] on a missing key) and of Eigen.
    target_compile_options(${target} PUBLIC -fsanitize=address,undefined -fno-omit-frame-pointer
                                            -fno-sanitize-recover=undefined -g1 -UNDEBUG
                                            -D_GLIBCXX_ASSERTIONS)
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  endif()
  if(OMNIPITCH_FUZZ)
    # Coverage for libFuzzer in every target the fuzz targets link (fuzz/CMakeLists.txt).
    target_compile_options(${target} PUBLIC -fsanitize=fuzzer-no-link)
  endif()
endfunction()

# Precompiled headers. The third-party headers nearly every file includes took 5 to 9 s of
# each file's compile (clang -ftime-trace; nlohmann/json.hpp 3.2 s, Eigen 2.5 s, OpenCV
# 1.9 s, Catch2 1.6 s), in both of CI's builds. They are parsed once per build instead:
# once for the libraries (standard library, Eigen and nlohmann::json, which every library
# has through field/ or common/; not OpenCV, which the mirror and field libraries do not
# link) and once for the tests (those and OpenCV and Catch2). Each is a small library
# that only compiles the header; the other targets reuse its result, so they must be built
# with the same flags (omnipitch_configure_target). OMNIPITCH_PCH=OFF builds without them,
# as a team's own project builds the installed headers.
set(OMNIPITCH_PCH_LIBRARY_HEADERS
    <algorithm> <cmath> <cstdint> <functional> <memory> <optional> <sstream> <stdexcept>
    <string> <utility> <variant> <vector> <Eigen/Core> <nlohmann/json.hpp>)
set(OMNIPITCH_PCH_TEST_HEADERS ${OMNIPITCH_PCH_LIBRARY_HEADERS} <filesystem> <fstream>
    <opencv2/core.hpp> <opencv2/imgproc.hpp> <catch2/catch.hpp>)

# omnipitch_precompiled_headers(TARGET library|test): TARGET reuses that precompiled header.
function(omnipitch_precompiled_headers target kind)
  if(NOT OMNIPITCH_PCH)
    return()
  endif()
  set(host omnipitch_pch_${kind})
  if(NOT TARGET ${host})
    add_library(${host} STATIC ${PROJECT_SOURCE_DIR}/cmake/pch_host.cpp)
    omnipitch_configure_target(${host})
    if(kind STREQUAL "library")
      target_link_libraries(${host} PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json)
      target_precompile_headers(${host} PRIVATE ${OMNIPITCH_PCH_LIBRARY_HEADERS})
    else()
      target_link_libraries(${host} PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json opencv_core
                                            opencv_imgproc Catch2::Catch2)
      target_precompile_headers(${host} PRIVATE ${OMNIPITCH_PCH_TEST_HEADERS})
    endif()
  endif()
  target_precompile_headers(${target} REUSE_FROM ${host})
endfunction()

# The installed components, in dependency order; filled by omnipitch_library(... INSTALL).
set_property(GLOBAL PROPERTY OMNIPITCH_COMPONENTS "")

# omnipitch_library(NAME SOURCES... PUBLIC_DEPS... PRIVATE_DEPS... [INSTALL]): the library
# target omnipitch_NAME, aliased omnipitch::NAME (the name it is exported under too), with
# public headers under NAME/include. INSTALL: installed as the component NAME.
function(omnipitch_library name)
  cmake_parse_arguments(ARG "INSTALL" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(omnipitch_${name} ${ARG_SOURCES})
  add_library(omnipitch::${name} ALIAS omnipitch_${name})
  set_target_properties(omnipitch_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(omnipitch_${name}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(omnipitch_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  omnipitch_configure_target(omnipitch_${name})
  omnipitch_precompiled_headers(omnipitch_${name} library)
  if(ARG_INSTALL)
    set_property(GLOBAL APPEND PROPERTY OMNIPITCH_COMPONENTS ${name})
    install(TARGETS omnipitch_${name} EXPORT omnipitch_${name}Targets
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
            LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
    install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
    install(EXPORT omnipitch_${name}Targets NAMESPACE omnipitch::
            DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/omnipitch)
  endif()
endfunction()

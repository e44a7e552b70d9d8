cmake_minimum_required(VERSION 3.25)
project(omnipitch VERSION 0.1.0 LANGUAGES CXX)

option(OMNIPITCH_BUILD_SIM "Build the renderer (OSMesa or EGL, GLM, tinygltf) and the harness on it" ON)
option(OMNIPITCH_BUILD_CLI "Build the omnipitch command line (needs OMNIPITCH_BUILD_SIM)" ON)
option(OMNIPITCH_BUILD_TESTS "Build the Catch2 test executables" ON)
option(OMNIPITCH_BUILD_BENCH "Build the Google Benchmark executables" ON)
option(OMNIPITCH_WERROR "Treat compiler warnings as errors" OFF)
option(OMNIPITCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(OMNIPITCH_PCH "Precompile the third-party headers most files include (build time)" ON)
option(OMNIPITCH_FUZZ "Build the libFuzzer targets of fuzz/ (clang, with OMNIPITCH_SANITIZE)" OFF)
option(OMNIPITCH_UNITY "Compile each target's sources in unity batches of 8 files (build time)" ON)

if(OMNIPITCH_BUILD_CLI AND NOT OMNIPITCH_BUILD_SIM)
  message(FATAL_ERROR "OMNIPITCH_BUILD_CLI needs OMNIPITCH_BUILD_SIM (render, eval and sweep "
                      "are commands); give -DOMNIPITCH_BUILD_CLI=OFF with -DOMNIPITCH_BUILD_SIM=OFF")
endif()

if(OMNIPITCH_FUZZ AND NOT (CMAKE_CXX_COMPILER_ID STREQUAL "Clang" AND OMNIPITCH_SANITIZE
                            AND OMNIPITCH_BUILD_SIM))
  message(FATAL_ERROR "OMNIPITCH_FUZZ needs clang (libFuzzer), OMNIPITCH_SANITIZE and "
                      "OMNIPITCH_BUILD_SIM; give -DCMAKE_CXX_COMPILER=clang++-14 -DOMNIPITCH_SANITIZE=ON")
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# Unity batches: the same Eigen, nlohmann::json and CLI11 code, instantiated and optimized
# in nearly every file, is compiled once per batch: a fresh Release build 24 % faster, the
# sanitizer build 12 % (docs/building.md). Files of a batch share one translation unit, so
# names with internal linkage must differ between the files of a target.
# OMNIPITCH_UNITY=OFF compiles every file on its own (an edit then rebuilds one file, not
# its batch).
set(CMAKE_UNITY_BUILD ${OMNIPITCH_UNITY})

# What the installable core needs (field, mirror, localizer, calib, scoring): Eigen,
# nlohmann-json, OpenCV's core modules, zlib (localizer) and Ceres (calib). Everything else only where it is built.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Ceres 2.1 REQUIRED)  # calib's nonlinear fits
find_package(ZLIB REQUIRED)  # the CRCs of PNG files (readImageFile)
# readImageFile decodes PNG and JPEG itself, to keep the decoders' messages its own.
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
if(OMNIPITCH_BUILD_SIM)
  find_package(fmt 9 REQUIRED)  # text output of the renderer, the harness and the CLI
  find_package(glm REQUIRED)
  find_package(TinyGLTF REQUIRED)
  # OSMesa and EGL are opened at run time (sim/src/gl_context.cpp); the build needs only
  # their headers, and GL's for the types of the functions it loads.
  find_path(OMNIPITCH_OSMESA_INCLUDE GL/osmesa.h REQUIRED)
  find_path(OMNIPITCH_EGL_INCLUDE EGL/egl.h REQUIRED)
  find_path(OMNIPITCH_GLCOREARB_INCLUDE GL/glcorearb.h REQUIRED)
endif()
if(OMNIPITCH_BUILD_CLI)
  find_package(CLI11 REQUIRED)
endif()

include(GNUInstallDirs)
include(cmake/OmnipitchTarget.cmake)

add_subdirectory(common)
add_subdirectory(field)
add_subdirectory(mirror)
add_subdirectory(localizer)
add_subdirectory(tracker)
add_subdirectory(calib)
add_subdirectory(scoring)
if(OMNIPITCH_BUILD_SIM)
  add_subdirectory(sim)
  add_subdirectory(report)
  add_subdirectory(harness)
  add_subdirectory(tools)
endif()
if(OMNIPITCH_BUILD_CLI)
  add_subdirectory(cli)
endif()

include(cmake/OmnipitchInstall.cmake)

if(OMNIPITCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(OMNIPITCH_FUZZ)
  add_subdirectory(fuzz)
endif()
if(OMNIPITCH_BUILD_BENCH AND OMNIPITCH_BUILD_SIM)
  add_subdirectory(bench)
endif()

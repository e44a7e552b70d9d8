cmake_minimum_required(VERSION 3.25)
project(omnipitch VERSION 0.1.0 LANGUAGES CXX)

option(OMNIPITCH_BUILD_TESTS "Build the Catch2 test executables" ON)
option(OMNIPITCH_BUILD_BENCH "Build the Google Benchmark executables" ON)
option(OMNIPITCH_WERROR "Treat compiler warnings as errors" OFF)
option(OMNIPITCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs ccalib)
find_package(glm REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

include(cmake/OmnipitchTarget.cmake)

add_subdirectory(common)
add_subdirectory(field)
add_subdirectory(mirror)
add_subdirectory(sim)
add_subdirectory(harness)
add_subdirectory(tools)

if(OMNIPITCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(OMNIPITCH_BUILD_BENCH)
  add_subdirectory(bench)
endif()

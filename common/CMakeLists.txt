omnipitch_library(common INSTALL
  SOURCES src/csv.cpp src/error.cpp src/json_reader.cpp src/file_io.cpp src/statistics.cpp src/text.cpp
          src/version.cpp
  PUBLIC_DEPS nlohmann_json::nlohmann_json)

# The version text, checked against git at every build (cmake/WriteVersion.cmake).
set(version_header ${CMAKE_CURRENT_BINARY_DIR}/generated/omnipitch_version.h)
add_custom_target(omnipitch_version_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUT=${version_header} -P ${PROJECT_SOURCE_DIR}/cmake/WriteVersion.cmake
  BYPRODUCTS ${version_header}
  COMMENT "" VERBATIM)
add_dependencies(omnipitch_common omnipitch_version_header)
target_include_directories(omnipitch_common PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

omnipitch_library(common INSTALL
  SOURCES src/json_reader.cpp src/file_io.cpp src/statistics.cpp
  PUBLIC_DEPS nlohmann_json::nlohmann_json)

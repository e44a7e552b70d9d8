omnipitch_library(common
  SOURCES src/json_reader.cpp src/file_io.cpp
  PUBLIC_DEPS nlohmann_json::nlohmann_json)

omnipitch_library(harness
  SOURCES src/cli.cpp src/mirror_commands.cpp src/mirror_info.cpp
  PUBLIC_DEPS omnipitch::field omnipitch::mirror nlohmann_json::nlohmann_json
  PRIVATE_DEPS CLI11::CLI11)

add_executable(omnipitch app/main.cpp)
target_link_libraries(omnipitch PRIVATE omnipitch::harness)
omnipitch_configure_target(omnipitch)

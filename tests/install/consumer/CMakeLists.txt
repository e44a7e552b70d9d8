# A team's robot code in miniature: it links the installed localizer, tracker and calibration,
# nothing of the renderer.
cmake_minimum_required(VERSION 3.25)
project(omnipitch_consumer LANGUAGES CXX)
find_package(omnipitch 0.1 REQUIRED COMPONENTS localizer tracker calib)
find_package(OpenCV 4 REQUIRED COMPONENTS imgcodecs)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE omnipitch::localizer omnipitch::tracker omnipitch::calib
                      opencv_imgcodecs)

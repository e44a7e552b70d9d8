omnipitch_library(mirror INSTALL
  SOURCES src/calibration_camera.cpp src/camera_model.cpp src/camera_spec.cpp src/mirror_spec.cpp src/omni_camera.cpp src/profile_camera.cpp src/radial_calibration.cpp src/radial_model.cpp
  PUBLIC_DEPS Eigen3::Eigen omnipitch::common)

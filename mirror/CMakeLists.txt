omnipitch_library(mirror INSTALL
  SOURCES src/mirror_spec.cpp src/omni_camera.cpp src/radial_calibration.cpp src/radial_model.cpp
  PUBLIC_DEPS Eigen3::Eigen omnipitch::common)

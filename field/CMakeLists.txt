omnipitch_library(field INSTALL
  SOURCES src/pose2.cpp src/field_spec.cpp src/field_model.cpp src/field_polylines.cpp
          src/nearest_line_grid.cpp
  PUBLIC_DEPS Eigen3::Eigen omnipitch::common)

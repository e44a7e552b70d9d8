# Poses scored against ground truth: light (field only), for any localizer's poses.
omnipitch_library(scoring INSTALL
  SOURCES src/scoring.cpp
  PUBLIC_DEPS omnipitch::field)

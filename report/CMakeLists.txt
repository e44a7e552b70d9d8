# What reports are made of: a table's columns declared once and written as CSV, Markdown
# and JSON (table.hpp), and plots, heat maps and the one PNG writer (plot.hpp). The
# harness and the command line write their reports with it.
omnipitch_library(report INSTALL
  SOURCES src/table.cpp src/plot.cpp
  PUBLIC_DEPS omnipitch::field nlohmann_json::nlohmann_json opencv_core
  PRIVATE_DEPS fmt::fmt opencv_imgcodecs opencv_imgproc)

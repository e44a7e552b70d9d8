# Localization over time. Like the localizer below it, it never depends on sim: a team's
# robot code links it without OpenGL.
omnipitch_library(tracker INSTALL
  SOURCES src/tracker.cpp
  PUBLIC_DEPS omnipitch::localizer)

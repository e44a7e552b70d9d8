# Rendered sequences: the tracker itself links no renderer, its tests do.
omnipitch_test(tracker LONG_CASES SOURCES tracker_test.cpp
  DEPS omnipitch::tracker omnipitch::scoring omnipitch::sim omnipitch::harness)

omnipitch_test(e2e SOURCES localizer_accuracy_test.cpp eval_gates_test.cpp real_frames_test.cpp
  DEPS omnipitch::localizer omnipitch::sim omnipitch::harness)

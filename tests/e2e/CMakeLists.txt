omnipitch_test(e2e SOURCES localizer_accuracy_test.cpp eval_gates_test.cpp canny_backends_test.cpp
  tracking_gates_test.cpp
  DEPS omnipitch::localizer omnipitch::sim omnipitch::harness)

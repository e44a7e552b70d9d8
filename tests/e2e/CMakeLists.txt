omnipitch_test(e2e SOURCES localizer_accuracy_test.cpp eval_gates_test.cpp canny_backends_test.cpp
  DEPS omnipitch::localizer omnipitch::sim omnipitch::harness)
# The tracker's gates: 150 to 300 consecutive frames each, minutes under the sanitizers,
# which see the same code in tests/tracker/ and the short track-mode run of tests/harness/.
omnipitch_test(e2e_tracking PREFIX e2e LABELS long SOURCES tracking_gates_test.cpp
  DEPS omnipitch::harness)

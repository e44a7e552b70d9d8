omnipitch_test(e2e SOURCES localizer_accuracy_test.cpp eval_gates_test.cpp canny_backends_test.cpp
                          calib_refine_test.cpp
  DEPS omnipitch::localizer omnipitch::calib omnipitch::sim omnipitch::harness)
# The tracker's gates (150 to 300 consecutive frames each) and the confidence bar's misfit
# gate (510 frames): minutes under the sanitizers, which see the same code in tests/tracker/,
# the short track-mode run of tests/harness/ and the localizer's tests; the sanitizer build
# does not build them at all (CI's time).
if(NOT OMNIPITCH_SANITIZE)
  omnipitch_test(e2e_tracking PREFIX e2e LABELS long
    SOURCES tracking_gates_test.cpp misfit_gates_test.cpp DEPS omnipitch::harness)
endif()

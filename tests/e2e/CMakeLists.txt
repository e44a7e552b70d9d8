omnipitch_test(e2e LONG_CASES SOURCES localizer_accuracy_test.cpp eval_gates_test.cpp canny_backends_test.cpp
  DEPS omnipitch::localizer omnipitch::sim omnipitch::harness)
# The tracker's gates (150 to 300 consecutive frames each), the confidence bar's misfit
# gate (510 frames) and the self-calibration's rendered cases (48 localizations and three
# refits): minutes under the sanitizers, which see the same code in tests/tracker/, the
# short track-mode run of tests/harness/, the localizer's tests, tests/calib/refine_test.cpp
# and the CLI's `calib refine` test; the sanitizer build does not build them (CI's time).
if(NOT OMNIPITCH_SANITIZE)
  omnipitch_test(e2e_tracking PREFIX e2e LABELS long
    SOURCES tracking_gates_test.cpp misfit_gates_test.cpp calib_refine_test.cpp
            mirror_image_render_test.cpp center_check_test.cpp run_off_edge_test.cpp
            bootstrap_test.cpp rendered_labs_test.cpp camera_gates_test.cpp
    DEPS omnipitch::harness omnipitch::calib)
endif()

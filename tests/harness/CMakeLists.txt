omnipitch_test(harness SOURCES sweep_test.cpp table_test.cpp score_test.cpp track_mode_test.cpp DEPS omnipitch::harness omnipitch::cli)
